// slat-perception as a process: it follows the camera board and the motion
// board and writes the perception board.
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>

#include <nlohmann/json.hpp>

#include "slat/eval/run_eval.hpp"
#include "slat/perception/board.hpp"
#include "slat/shm/camera_image.hpp"
#include "slat/testing/child_process.hpp"
#include "slat/testing/unique_ns.hpp"
#include "slat/testing/wait.hpp"

using namespace slat;
namespace fs = std::filesystem;
using test::wait_until;

namespace {

const std::string kSource = SLAT_SOURCE_DIR;

/// A copy of a scenario (at `copy`) whose cameras err by nothing: the sim
/// renders with the camera that the robot's body reports, which perception
/// computes too.
std::string without_camera_error(const std::string& scenario, const fs::path& copy) {
  std::ifstream in(scenario);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string block = "\nerror_model:\n";
  const auto at = text.find(block);
  if (at == std::string::npos) throw std::runtime_error(scenario + " has no error_model block");
  text.insert(at + block.size(), "  camera_tilt_sigma_rad: 0\n  camera_yaw_sigma_rad: 0\n");
  fs::create_directories(copy.parent_path());
  std::ofstream(copy) << text;
  return copy.string();
}

}  // namespace

TEST(PerceptionProcess, CameraModelAtFrameTimeMatchesTheRenderingCamera) {
  test::ScopedNamespace ns;
  const auto out = fs::temp_directory_path() / ("slat-test-perception-" + std::to_string(getpid()));
  test::ChildProcess team({test::program("slat-team"), "--scenario",
                           kSource + "/config/scenarios/fig51a-still-watcher.yaml", "--config-dir",
                           kSource + "/config", "--ns", ns.name(), "--out", out.string(), "--duration", "60",
                           "--log-level", "warn"});
  shm::Reader<perception::Board> board(ns.board("perception"));
  ASSERT_TRUE(wait_until([&] {
    const auto frame = board.read<"frame">();
    return frame && frame->value.processed >= 10;
  }, 90)) << "perception processed no frames";
  const auto frame = board.read<"frame">();
  EXPECT_EQ(frame->value.camera_valid, 1);
  EXPECT_EQ(frame->value.width, 640);
  EXPECT_EQ(frame->value.height, 480);
  // The first frame is a keyframe; a still view passes few more (the gate).
  EXPECT_GE(frame->value.keyframes, 1u);
  EXPECT_LT(frame->value.keyframes, frame->value.processed);

  // The watcher stands still with a fixed head: the camera perception
  // computes from the motion board is the one the sim rendered with (a
  // standing robot's camera error stays at its start, none).
  const auto matrix = board.read<"camera_matrix">();
  ASSERT_TRUE(matrix);
  shm::Reader<shm::CameraBoard> camera(ns.board("camera"));
  ASSERT_TRUE(camera.open());
  shm::CameraImage image;
  ASSERT_TRUE(camera.entry<"upper">().copy_latest(image));
  EXPECT_TRUE(matrix->value.extrinsics.is_approx(image.extrinsics, 1e-3, 1e-6));
  EXPECT_NEAR(matrix->value.fx, image.fx, 1e-9);
  EXPECT_GT(matrix->value.horizon_v_left, 0);  // pitched down 12 degrees: the horizon is in the image
  EXPECT_LT(matrix->value.horizon_v_left, 240);

  // Image preprocessing runs on every frame: the watcher sees field lines
  // (the centre circle, the halfway line) below a field boundary.
  const auto lines = board.read<"lines">();
  ASSERT_TRUE(lines);
  EXPECT_GT(lines->value.count, 20u);
  const auto boundary = board.read<"boundary">();
  ASSERT_TRUE(boundary);
  EXPECT_EQ(boundary->value.valid, 1);

  // Every frame is a keyframe until the gate lands: detection runs and finds
  // the halfway line and centre circle the watcher looks at.
  const auto detections = board.read<"detections">();
  ASSERT_TRUE(detections);
  EXPECT_GT(detections->value.line_count, 0u);
  EXPECT_TRUE(wait_until([&] {
    const auto d = board.read<"detections">();
    for (std::uint32_t i = 0; d && i < d->value.landmark_count; ++i) {
      if (d->value.landmarks[i].kind == perception::LandmarkKind::centre_circle) return true;
    }
    return false;
  }, 30)) << "the centre circle 2.5 m ahead was never detected";

  const auto timing = board.read<"timing">();
  ASSERT_TRUE(timing);
  EXPECT_GE(timing->value.total_ms, timing->value.camera_ms + timing->value.preprocessing_ms - 1e-3f);
  EXPECT_GT(timing->value.preprocessing_ms, 0);
  team.kill(SIGTERM);
  EXPECT_EQ(team.wait(), 0) << team.err();
  fs::remove_all(out);
}

// A scanning head turns up to 47 degrees a second: perception, reading the
// motion board's history at a frame's stamp, must get the head the sim
// rendered that frame with, not the next tick's. (The walking robots'
// cameras err by what their bodies do not report, ErrorModel's camera
// terms: off here, so that the cameras compare exactly.)
TEST(PerceptionProcess, CameraModelFollowsAScanningHeadFrameByFrame) {
  test::ScopedNamespace ns;
  const auto out = fs::temp_directory_path() / ("slat-test-perception-scan-" + std::to_string(getpid()));
  const auto scenario = without_camera_error(kSource + "/config/scenarios/three-robot-localization.yaml",
                                             out.string() + "-scenario/three-robot.yaml");
  test::ChildProcess team({test::program("slat-team"), "--scenario", scenario,
                           "--config-dir", kSource + "/config", "--ns", ns.name(), "--out", out.string(),
                           "--duration", "60", "--log-level", "warn"});
  shm::Reader<perception::Board> board(ns.board("perception"));
  shm::Reader<shm::CameraBoard> camera(ns.board("camera"));
  ASSERT_TRUE(wait_until([&] { return board.open() && camera.open(); }, 90)) << "no perception or camera board";
  const auto& matrices = board.entry<"camera_matrix">();
  const auto& images = camera.entry<"upper">();
  shm::CameraImage image;
  int compared = 0;
  double worst_rad = 0.0, worst_mm = 0.0;
  ASSERT_TRUE(wait_until([&] {
    const auto matrix = matrices.read();
    const auto sample = images.copy_latest(image);
    if (matrix && sample && matrix->info.stamp_ns == image.stamp_ns) {
      const auto& e = matrix->value.extrinsics;
      worst_rad = std::max(worst_rad, e.rotation().angularDistance(image.extrinsics.rotation()));
      worst_mm = std::max(worst_mm, (e.position() - image.extrinsics.position()).norm());
      ++compared;
    }
    return compared >= 30;
  }, 60)) << "only " << compared << " frames compared";
  EXPECT_LT(worst_rad, 1e-4);
  EXPECT_LT(worst_mm, 0.1);
  team.kill(SIGTERM);
  EXPECT_EQ(team.wait(), 0) << team.err();
  fs::remove_all(out);
  fs::remove_all(out.string() + "-scenario");
}

TEST(PerceptionProcess, ImageFolderWithoutImagesIsAClearError) {
  const auto dir = fs::temp_directory_path() / ("slat-test-empty-" + std::to_string(getpid()));
  fs::create_directories(dir);
  test::ScopedNamespace ns;
  const auto result = test::run_program({test::program("slat-perception"), "--source", "folder", "--folder",
                                         dir.string(), "--ns", ns.name(), "--config-dir", kSource + "/config"});
  EXPECT_EQ(result.status, 1);
  EXPECT_NE(result.err.find("has no JPEG or PNG files"), std::string::npos) << result.err;
  fs::remove_all(dir);
}

TEST(PerceptionProcess, MissingV4l2DeviceIsAClearError) {
  test::ScopedNamespace ns;
  const auto result = test::run_program({test::program("slat-perception"), "--source", "v4l2", "--device",
                                         "/dev/video-none", "--ns", ns.name(), "--config-dir", kSource + "/config"});
  EXPECT_EQ(result.status, 1);
  EXPECT_NE(result.err.find("camera /dev/video-none: cannot open"), std::string::npos) << result.err;
}

using eval::read_jsonl;

// Thesis Figure 5.1(a): a still robot watches; another walks into its view.
// The gate passes the first frame, then hardly any while nothing changes,
// and a keyframe soon after the walker enters the view (events from the
// sim's ground truth). The whole team runs in lockstep.
TEST(PerceptionProcess, ARobotEnteringTheViewOfAStillRobotMakesAKeyframe) {
  test::ScopedNamespace ns;
  const auto out = std::filesystem::temp_directory_path() / ("slat-test-keyframe-" + std::to_string(getpid()));
  std::filesystem::remove_all(out);
  const auto result = test::run_program({test::program("slat-team"), "--scenario",
                                         kSource + "/config/scenarios/fig51a-still-watcher.yaml", "--config-dir",
                                         kSource + "/config", "--ns", ns.name(), "--out", out.string(), "--lockstep",
                                         "--duration", "10", "--log-level", "warn"});
  ASSERT_EQ(result.status, 0) << result.err;
  std::ifstream events_file(out / "events.json");
  const auto events = nlohmann::json::parse(events_file);
  std::optional<std::uint64_t> enters;
  for (const auto& e : events) {
    if (e["type"] == "robot_enters" && e["team"] == 1 && e["player"] == 1 && e["camera"] == "upper") {
      enters = e["frame"].get<std::uint64_t>();
      break;
    }
  }
  ASSERT_TRUE(enters) << "the walker never entered the watcher's view in 10 s";
  const auto records = read_jsonl(out / "keyframes" / "robot_1_1.jsonl");
  ASSERT_GT(records.size(), 100u);
  int before = 0, scored_before = 0;
  std::optional<nlohmann::json> entering_keyframe;
  for (const auto& r : records) {
    const auto frame = r["frame"].get<std::uint64_t>();
    if (!r.contains("gate")) continue;
    // The truth calls the walker visible once enough of it is in the image;
    // perception sees its first part a little earlier.
    if (frame + 10 < *enters) {
      ++scored_before;
      before += r["keyframe"].get<int>();
    } else if (frame < *enters + 60 && r["keyframe"] == 1 && !entering_keyframe) {
      entering_keyframe = r;
    }
  }
  EXPECT_LE(before, std::max(3, scored_before / 10)) << "a still view should pass few frames";
  ASSERT_TRUE(entering_keyframe) << "no keyframe within 2 s of the walker entering (frame " << *enters << ")";
  const auto& gate = (*entering_keyframe)["gate"];
  EXPECT_GT(gate["e"].get<double>(), gate["threshold"].get<double>());
  EXPECT_GT(gate["h_mo"].get<double>(), 0.5);
  EXPECT_EQ(gate["lambda"].get<double>(), 0.0);  // the watcher does not move
  std::filesystem::remove_all(out);
}
