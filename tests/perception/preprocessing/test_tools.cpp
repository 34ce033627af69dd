// slat-colortable and slat-perception-debug: usage errors exit 2 with a
// message naming the option; other failures exit 1.
#include "slat/core/config.hpp"
#include "slat/perception/preprocessing/real_data.hpp"
#include "slat/testing/child_process.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <unistd.h>

namespace {

using slat::test::run_program;

/// The tool with the source tree's config (tests run in the build tree).
std::vector<std::string> tool(const std::string& name, std::vector<std::string> args) {
  std::vector<std::string> argv{slat::test::program(name), "--config-dir", std::string(SLAT_SOURCE_DIR) + "/config"};
  argv.insert(argv.end(), args.begin(), args.end());
  return argv;
}

TEST(PerceptionTools, BadOptionsExitTwoWithAMessage) {
  struct Case {
    std::vector<std::string> argv;
    std::string mentions;
  };
  const std::vector<Case> cases{
      {tool("slat-colortable", {"--bogus"}), "--bogus"},
      {tool("slat-colortable", {"--real", "7"}), "--real"},
      {tool("slat-colortable", {}), "no images"},
      {tool("slat-perception-debug", {"--camera", "middle"}), "--camera"},
      {tool("slat-perception-debug", {"--real", "0"}), "--real"},
      {tool("slat-perception-debug", {"--pose", "1,x,3"}), "--pose"},
      {tool("slat-perception-debug", {"--frame", "many"}), "--frame"},
  };
  for (const Case& c : cases) {
    const auto r = run_program(c.argv);
    EXPECT_EQ(r.status, 2) << c.argv.back() << ": " << r.err;
    EXPECT_NE(r.err.find(c.mentions), std::string::npos) << r.err;
  }
}

TEST(PerceptionTools, HelpExitsZeroAndAMissingImageOne) {
  EXPECT_EQ(run_program(tool("slat-colortable", {"--help"})).status, 0);
  const auto r = run_program(tool("slat-perception-debug", {"--image", "/nonexistent/frame.png", "-o", "/tmp"}));
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_NE(r.err.find("/nonexistent/frame.png"), std::string::npos) << r.err;
}

/// The real dataset's camera calibration: the tool's estimate is what
/// config/real_data.yaml holds, and every pose's centre circle comes out
/// within 10 % of the distance the motion capture gives with the correction
/// fitted to the other four poses (without it: 25-41 % too far, pose 3
/// none; measured: 1.4-5.1 %).
TEST(PerceptionTools, CalibratedPitchPutsEveryPosesCircleRightWhenFittedToTheOthers) {
  const auto dir = slat::perception::preprocessing::real_data_dir(std::string(SLAT_SOURCE_DIR) +
                                                                  "/../shared/datasets/nao-v6-field-poses");
  if (!dir) GTEST_SKIP() << "real NAO v6 images not found (set SLAT_REAL_DATA to nao-v6-field-poses)";
  const auto r = run_program(tool("slat-perception-debug", {"--calibrate-pitch", "--json", "--real-dir", dir->string()}));
  ASSERT_EQ(r.status, 0) << r.err;
  const auto c = nlohmann::json::parse(r.out);
  const auto config = slat::core::load_config(std::string(SLAT_SOURCE_DIR) + "/config", "real_data.yaml");
  EXPECT_DOUBLE_EQ(c["upper_pitch_correction_deg"].get<double>(), config.require<double>("upper_pitch_correction_deg"))
      << "config/real_data.yaml is not what the calibration gives";
  ASSERT_EQ(c["poses"].size(), 5u);
  for (const auto& p : c["poses"]) {
    ASSERT_FALSE(p["held_out_mm"].is_null()) << "pose " << p["pose"] << ": no circle";
    const double expected = p["expected_mm"].get<double>();
    EXPECT_LT(std::abs(p["held_out_mm"].get<double>() - expected), 0.1 * expected) << "pose " << p["pose"];
  }
}

/// Issue 7's real-image check: each pose found from one upper-camera frame,
/// with no prior beyond the field half, lies within 500 mm of the dataset's
/// (measured: 307, 233, 303, 369, 50 mm). Pose 4 came out mirrored across
/// the long axis (2698 mm) while window frames beyond the carpet passed as
/// goal posts.
TEST(PerceptionTools, EachRealPoseIsFoundFromItsFrameAlone) {
  const auto dir = slat::perception::preprocessing::real_data_dir(std::string(SLAT_SOURCE_DIR) +
                                                                  "/../shared/datasets/nao-v6-field-poses");
  if (!dir) GTEST_SKIP() << "real NAO v6 images not found (set SLAT_REAL_DATA to nao-v6-field-poses)";
  const auto out = std::filesystem::temp_directory_path() / ("slat-real-localize-" + std::to_string(::getpid()));
  for (int n = 1; n <= 5; ++n) {
    const auto r = run_program(tool("slat-perception-debug", {"--real", std::to_string(n), "--localize", "--json",
                                                              "--real-dir", dir->string(), "-o", out.string()}));
    ASSERT_EQ(r.status, 0) << r.err;
    const auto found = nlohmann::json::parse(r.out).at("real" + std::to_string(n) + "_upper").at("localized");
    ASSERT_TRUE(found.at("found").get<bool>()) << "pose " << n;
    EXPECT_LT(found.at("error_mm").get<double>(), 500.0) << "pose " << n << ": " << found.dump();
  }
  std::filesystem::remove_all(out);
}

}  // namespace
