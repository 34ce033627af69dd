// slat-keyframe score: the gate checked from outside the process, on the
// issue's JSON format.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>

#include "slat/testing/child_process.hpp"

using nlohmann::json;
using slat::test::program;
using slat::test::run_program;

namespace {

std::string write_input(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() / (name + "-" + std::to_string(::getpid()) + ".json");
  std::ofstream(path) << text;
  return path.string();
}

slat::test::RunResult score(const std::string& text, const std::string& name) {
  return run_program({program("slat-keyframe"), "--config-dir", std::string(SLAT_SOURCE_DIR) + "/config", "score",
                      "--json", write_input(name, text)});
}

}  // namespace

// The thesis's example: own speed 200 mm/s forward, a still object seen
// 300 mm further back (similarity 0.8 with the relative velocity model); a
// second, new candidate.
TEST(KeyframeTool, PrintsEveryIntermediateValue) {
  const auto r = score(R"({"params": {"pr_mm": 900, "v_max_mm_s": 300, "epsilon": 0.05, "c": 0.02, "tau": 0.6},
    "self_velocity_mm_s": [200, 0], "odometry_since_keyframe": [600, 0, 0],
    "keyframe": {"moving": [[1000, 0]], "lines": [[2000, -500], [2000, 0], [2000, 500], [2000, 1000]]},
    "current": {"moving": [[700, 0], [1500, 800]], "lines": [[1400, -500], [1400, 0], [1400, 500], [1400, 1000]]}})",
                       "example");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto out = json::parse(r.out);
  ASSERT_EQ(out["matches"].size(), 1u);
  EXPECT_EQ(out["matches"][0]["current"], 0);
  EXPECT_NEAR(out["matches"][0]["similarity"].get<double>(), 0.8, 1e-9);
  // |X| = 3: (1 - 0.8)/3 for the matched one, 1/3 for the new one.
  EXPECT_NEAR(out["probabilities"]["candidates"][0].get<double>(), 0.2 / 3, 1e-9);
  EXPECT_NEAR(out["probabilities"]["candidates"][1].get<double>(), 1.0 / 3, 1e-9);
  EXPECT_NEAR(out["probabilities"]["background"].get<double>(), 0.6, 1e-9);
  EXPECT_EQ(out["lambda"], 0.5);
  EXPECT_NEAR(out["icp_error_mm"].get<double>(), 0.0, 1e-6);  // the lines, seen 600 mm closer
  EXPECT_NEAR(out["e"].get<double>(), 0.5 * out["H_MO"].get<double>() + 0.5 * out["H_SO"].get<double>(), 1e-12);
  EXPECT_EQ(out["threshold"], 0.6);
  EXPECT_EQ(out["keyframe"], out["e"].get<double>() > 0.6);
}

TEST(KeyframeTool, AdaptiveThresholdAndMissingLines) {
  const auto r = score(R"({"params": {"tau": "adaptive"},
    "keyframe": {"moving": [], "lines": [[2000, 0], [2000, 100], [2000, 200]]},
    "current": {"moving": [], "lines": []}, "odometry_since_keyframe": [0, 0, 0.3]})",
                       "adaptive");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto out = json::parse(r.out);
  EXPECT_EQ(out["threshold"], 0.6);  // no moving-object candidates
  EXPECT_TRUE(out["icp_error_mm"].is_null());
  EXPECT_EQ(out["similarity_SO"], 0.0);
  EXPECT_EQ(out["lambda"], 1.0);
  EXPECT_EQ(out["e"], 1.0);
  EXPECT_EQ(out["keyframe"], true);
}

TEST(KeyframeTool, BadInputNamesWhatAndWhere) {
  struct Case {
    std::string input, message;
  };
  const std::vector<Case> cases{
      {R"({"keyframe": {}, "current": {"moving": [[1, "a"]]}})", "current.moving[0][1]: expected a number"},
      {R"({"keyframe": {}, "current": {}, "params": {"pr": 3}})", "params.pr: unknown parameter"},
      {R"({"keyframe": {}, "current": {}, "params": {"tau": 2}})", "params.tau"},
      {R"({"current": {}})", "keyframe: missing"},
      {R"({"keyframe": {}, "current": {}, "odometry_since_keyframe": [1, 2]})", "odometry_since_keyframe"},
      {R"({"keyframe": {}, "current": {)", "not valid JSON"},
  };
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const auto r = score(cases[i].input, "bad" + std::to_string(i));
    EXPECT_EQ(r.status, 2) << cases[i].input;
    EXPECT_NE(r.err.find(cases[i].message), std::string::npos) << r.err;
  }
  const auto usage = run_program({program("slat-keyframe"), "score"});
  EXPECT_EQ(usage.status, 2);
  EXPECT_EQ(run_program({program("slat-keyframe"), "score", "--json", "/nonexistent.json"}).status, 2);
}
