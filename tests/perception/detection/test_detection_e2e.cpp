// End to end: rendered frame -> preprocessing (colour table, boundary,
// candidates) -> detection, against the renderer's ground truth. Prints the
// numbers; asserts only what the preprocessing's candidates can carry (the
// detection-only targets are in test_detection.cpp).
#include "harness.hpp"

#include "slat/perception/preprocessing/preprocessing.hpp"

#include <gtest/gtest.h>

#include <iostream>

namespace slat::perception::detection {
namespace {

TEST(DetectionEndToEnd, PreprocessingCandidatesOnRenderedFrames) {
  const auto config = std::filesystem::path(SLAT_SOURCE_DIR) / "config";
  // Detection finds the feet in the image itself (and adds its own foot
  // offset), so the preprocessing's foot shift does not add up.
  const auto params = DetectionParams::load(config);
  preprocessing::Preprocessor pre(preprocessing::ColorTable::load(config));
  test::Scores scores;
  constexpr std::uint32_t kFrames = 100;
  for (std::uint32_t seed = 1; seed <= kFrames; ++seed) {
    const test::Frame frame = test::random_frame(seed);
    preprocessing::PreprocessingOutput candidates;
    pre.run({frame.yuyv, frame.camera.width(), frame.camera.height()}, frame.camera, candidates);
    Detections det;
    detect(candidates.lines, candidates.objects, frame.camera, frame.view(), params, det);
    scores.add(frame, det);
  }
  std::cout << "[detection accuracy end to end, " << kFrames << " rendered frames, preprocessing candidates]\n"
            << scores.report();
  EXPECT_GE(scores.line_share_within(2.0), 0.8);
  EXPECT_GE(scores.robot_true_detections * 100, scores.robot_detections * 80);
}

}  // namespace
}  // namespace slat::perception::detection
