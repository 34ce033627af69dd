// End to end: rendered frame -> preprocessing (colour table, boundary,
// candidates) -> detection, against the renderer's ground truth. Prints the
// numbers; asserts only what the preprocessing's candidates can carry (the
// detection-only targets are in test_detection.cpp).
#include "harness.hpp"

#include "slat/core/yuyv.hpp"
#include "slat/perception/preprocessing/preprocessing.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <iostream>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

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
    const int missed_before = scores.robots_truth - scores.robots_found;
    scores.add(frame, det);
    if (std::getenv("DETDBG") && scores.robots_truth - scores.robots_found > missed_before) {
      // Candidates blue, detected robots red: a look at what was missed.
      cv::Mat bgr = core::yuyv_to_bgr(frame.yuyv, frame.camera.width(), frame.camera.height());
      for (std::uint32_t i = 0; i < candidates.objects.count; ++i) {
        const auto& c = candidates.objects.candidates[i];
        cv::rectangle(bgr, {c.u0, c.v0}, {c.u1, c.v1}, {255, 0, 0}, 1);
      }
      for (std::uint32_t i = 0; i < det.robot_count; ++i) {
        const auto& r = det.robots[i];
        cv::rectangle(bgr, {r.u0, r.v0}, {r.u1, r.v1}, {0, 0, 255}, 2);
      }
      cv::imwrite("/tmp/det_e2e_" + std::to_string(seed) + ".png", bgr);
    }
  }
  std::cout << "[detection accuracy end to end, " << kFrames << " rendered frames, preprocessing candidates]\n"
            << scores.report();
  EXPECT_GE(scores.line_share_within(2.0), 0.8);
  EXPECT_GE(scores.robot_true_detections * 100, scores.robot_detections * 80);
}

}  // namespace
}  // namespace slat::perception::detection
