// slat-eval's trajectory metrics against values computed by hand and the TUM
// tools' definitions, and the program on files this test writes.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "slat/testing/child_process.hpp"
#include "slat/eval/trajectory.hpp"

using namespace slat;
namespace fs = std::filesystem;

namespace {

/// A TUM line of a planar pose (metres, yaw as a quaternion about z).
std::string tum_line(double t, double x_m, double y_m, double yaw) {
  char line[160];
  std::snprintf(line, sizeof line, "%.4f %.5f %.5f 0 0 0 %.9f %.9f\n", t, x_m, y_m, std::sin(yaw / 2),
                std::cos(yaw / 2));
  return line;
}

eval::Trajectory trajectory(const std::vector<std::array<double, 4>>& poses_mm) {
  eval::Trajectory t;
  for (const auto& p : poses_mm) t.push_back({p[0], p[1], p[2], p[3]});
  return t;
}

fs::path write(const fs::path& file, const std::string& text) {
  fs::create_directories(file.parent_path());
  std::ofstream(file) << text;
  return file;
}

}  // namespace

TEST(Tum, ReadsMetresAsMillimetresAndTheYawOfTheQuaternion) {
  const auto t = eval::parse_tum("# t x y z qx qy qz qw\n" + tum_line(1.5, 0.25, -1.0, 0.5) + "\n", "a.tum");
  ASSERT_EQ(t.size(), 1u);
  EXPECT_DOUBLE_EQ(t[0].t_s, 1.5);
  EXPECT_NEAR(t[0].x_mm, 250, 1e-9);
  EXPECT_NEAR(t[0].y_mm, -1000, 1e-9);
  EXPECT_NEAR(t[0].theta_rad, 0.5, 1e-7);
}

TEST(Tum, MalformedLinesNameFileAndLine) {
  try {
    eval::parse_tum(tum_line(0, 0, 0, 0) + "1.0 2.0 3.0\n", "run/estimate.tum");
    FAIL() << "accepted a short line";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("run/estimate.tum:2"), std::string::npos) << e.what();
  }
  EXPECT_THROW(eval::parse_tum("0 0 0 0 0 0 0 2\n", "q.tum"), std::runtime_error);  // not a unit quaternion
  EXPECT_THROW(eval::parse_tum(tum_line(2, 0, 0, 0) + tum_line(1, 0, 0, 0), "back.tum"), std::runtime_error);
}

TEST(Associate, PairsStampsWithinTheToleranceOneToOneClosestFirst) {
  const auto truth = trajectory({{0.00, 0, 0, 0}, {0.01, 0, 0, 0}, {0.10, 0, 0, 0}, {0.20, 0, 0, 0}});
  const auto estimate = trajectory({{0.004, 0, 0, 0}, {0.012, 0, 0, 0}, {0.15, 0, 0, 0}, {0.215, 0, 0, 0}});
  const auto pairs = eval::associate(truth, estimate, 0.02);
  ASSERT_EQ(pairs.size(), 3u);  // 0.15 is 0.05 from everything
  EXPECT_EQ(pairs[0], (std::pair<std::size_t, std::size_t>{0, 0}));
  EXPECT_EQ(pairs[1], (std::pair<std::size_t, std::size_t>{1, 1}));  // 0.012 takes 0.01, so 0.004 keeps 0.00
  EXPECT_EQ(pairs[2], (std::pair<std::size_t, std::size_t>{3, 3}));
}

TEST(Ate, WithoutAlignmentIsThePositionErrorAsComputedByHand) {
  const auto truth = trajectory({{0, 0, 0, 0}, {1, 1000, 0, 0}, {2, 2000, 0, 0}});
  const auto estimate = trajectory({{0, 0, 30, 0.1}, {1, 1000, 40, 0.0}, {2, 2000, 0, -0.2}});
  const auto a = eval::ate(truth, estimate);
  EXPECT_EQ(a.position_mm.count, 3u);
  EXPECT_NEAR(a.position_mm.rmse, std::sqrt((900.0 + 1600.0) / 3.0), 1e-9);
  EXPECT_NEAR(a.position_mm.mean, 70.0 / 3.0, 1e-9);
  EXPECT_NEAR(a.position_mm.median, 30, 1e-9);
  EXPECT_NEAR(a.position_mm.max, 40, 1e-9);
  EXPECT_NEAR(a.heading_rad.rmse, std::sqrt((0.01 + 0.04) / 3.0), 1e-9);
}

TEST(Ate, Se2AndSe3AlignmentRemoveARigidOffsetOfTheWholeEstimate) {
  eval::Trajectory truth, estimate;
  const Eigen::Rotation2Dd turn(0.4);
  const Eigen::Vector2d shift(500, -300);
  for (int i = 0; i < 50; ++i) {
    const double t = 0.1 * i;
    const Eigen::Vector2d p(1000 * std::cos(t), 700 * std::sin(2 * t));
    truth.push_back({t, p.x(), p.y(), t});
    const Eigen::Vector2d q = turn.inverse() * (p - shift);  // the estimate in a frame turned and shifted
    estimate.push_back({t, q.x(), q.y(), t - 0.4});
  }
  EXPECT_GT(eval::ate(truth, estimate).position_mm.rmse, 300);
  for (const auto alignment : {eval::Alignment::se2, eval::Alignment::se3}) {
    const auto a = eval::ate(truth, estimate, alignment);
    EXPECT_NEAR(a.position_mm.rmse, 0, 1e-6);
    EXPECT_NEAR(a.heading_rad.rmse, 0, 1e-9);
  }
  EXPECT_THROW(eval::ate(truth, eval::Trajectory{}), std::invalid_argument);
  EXPECT_THROW(eval::parse_alignment("sim3"), std::invalid_argument);
}

// A straight walk has a reflection about its line that fits as well as the
// true rotation; on planar data se3 must not take it (the headings would be
// turned by pi).
TEST(Ate, Se3OnAStraightPlanarWalkIsNotAReflection) {
  eval::Trajectory truth, estimate;
  const Eigen::Rotation2Dd turn(0.4);
  for (int i = 0; i < 40; ++i) {
    const double t = 0.1 * i;
    truth.push_back({t, 0.0, 150.0 * i, M_PI / 2});
    const Eigen::Vector2d q = turn.inverse() * (Eigen::Vector2d(0.0, 150.0 * i) - Eigen::Vector2d(200, 100));
    estimate.push_back({t, q.x(), q.y(), M_PI / 2 - 0.4});
  }
  const auto a = eval::ate(truth, estimate, eval::Alignment::se3);
  EXPECT_NEAR(a.position_mm.rmse, 0, 1e-6);
  EXPECT_NEAR(a.heading_rad.rmse, 0, 1e-9);
}

TEST(Rpe, AConstantOffsetHasNoRelativeErrorAndAScaleErrorShowsPerDelta) {
  eval::Trajectory truth, offset, scaled;
  for (int i = 0; i <= 100; ++i) {
    const double t = 0.1 * i;
    truth.push_back({t, 1000 * t, 0, 0});         // 1 m/s along x
    offset.push_back({t, 1000 * t + 250, 80, 0});  // the same motion, elsewhere
    scaled.push_back({t, 1100 * t, 0, 0});        // 10 % too far
  }
  const auto r0 = eval::rpe(truth, offset, 1.0);
  EXPECT_NEAR(r0.translation_mm.rmse, 0, 1e-6);
  const auto r1 = eval::rpe(truth, scaled, 1.0);
  EXPECT_EQ(r1.translation_mm.count, 91u);  // pairs i, i + 10 of 101 poses
  EXPECT_NEAR(r1.translation_mm.rmse, 100, 1e-6);
  EXPECT_NEAR(r1.rotation_rad.max, 0, 1e-12);
}

TEST(PoseAt, InterpolatesAlongTheShorterArc) {
  const auto t = trajectory({{0, 0, 0, 3.0}, {1, 100, 0, -3.0}});
  const auto p = eval::pose_at(t, 0.5, 2.0);
  ASSERT_TRUE(p);
  EXPECT_NEAR(p->x_mm, 50, 1e-9);
  EXPECT_NEAR(std::abs(p->theta_rad), M_PI, 1e-9);
  EXPECT_FALSE(eval::pose_at(t, 1.5, 2.0));
  EXPECT_FALSE(eval::pose_at(t, 0.5));  // across a gap longer than the default 0.1 s
}

class EvalProgram : public ::testing::Test {
 protected:
  fs::path dir = fs::temp_directory_path() / ("slat-eval-test-" + std::to_string(::getpid()));
  void TearDown() override { fs::remove_all(dir); }
  std::string program() const { return test::program("slat-eval"); }
};

TEST_F(EvalProgram, AteJsonMatchesTheLibrary) {
  std::string truth, estimate;
  for (int i = 0; i < 20; ++i) {
    truth += tum_line(0.1 * i, 0.1 * i, 0, 0);
    estimate += tum_line(0.1 * i + 0.005, 0.1 * i, 0.05, 0);  // 50 mm to the left, 5 ms late
  }
  const auto t = write(dir / "truth.tum", truth), e = write(dir / "estimate.tum", estimate);
  const auto result = test::run_program({program(), "ate", "--truth", t.string(), "--estimate", e.string(), "--json"});
  ASSERT_EQ(result.status, 0) << result.err;
  const auto out = nlohmann::json::parse(result.out);
  EXPECT_EQ(out["position_mm"]["count"], 20);
  EXPECT_NEAR(out["position_mm"]["rmse"].get<double>(), 50, 1e-6);
  EXPECT_EQ(out["alignment"], "none");
  const auto text = test::run_program({program(), "ate", "--truth", t.string(), "--estimate", e.string()});
  ASSERT_EQ(text.status, 0);
  EXPECT_NE(text.out.find("rmse"), std::string::npos) << text.out;
}

TEST_F(EvalProgram, BadInputAndUsageExitWithStatus2AndSayWhere) {
  const auto t = write(dir / "truth.tum", tum_line(0, 0, 0, 0) + "garbage\n");
  const auto bad = test::run_program({program(), "ate", "--truth", t.string(), "--estimate", t.string()});
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("truth.tum:2"), std::string::npos) << bad.err;
  EXPECT_EQ(test::run_program({program(), "ate", "--truth", t.string()}).status, 2);
  EXPECT_EQ(test::run_program({program(), "ate", "--truth", t.string(), "--estimate", t.string(), "--align", "sim3"})
                .status,
            2);
  EXPECT_EQ(test::run_program({program(), "run", (dir / "no-such-run").string()}).status, 2);
  // The report's settings: Table 5.2's, or a fixed rate "fixed-N".
  const auto page = (dir / "page.md").string();
  for (const std::string setting : {"fixed-", "fixed-x", "tau0.65"}) {
    const auto unknown = test::run_program({program(), "report", "--run", setting + "/4=" + dir.string(), "--out", page});
    EXPECT_EQ(unknown.status, 2) << setting;
    EXPECT_NE(unknown.err.find("unknown setting " + setting), std::string::npos) << unknown.err;
  }
  const auto fixed = test::run_program({program(), "report", "--run", "fixed-7/4=" + dir.string(), "--out", page});
  EXPECT_EQ(fixed.err.find("unknown setting"), std::string::npos) << fixed.err;
}

// slat-eval run on a run folder written here: one robot, a teammate and an
// opponent standing still; the robot's world model holds a track 100 mm off
// the teammate and one 30 mm off the opponent; its slat-net sent 10 messages
// of 3000 bytes in all.
TEST_F(EvalProgram, RunTellsOpponentsTracksApartAndCountsTheTeamBytes) {
  const fs::path run = dir / "run";
  std::string own, mate, opponent, keyframes, world;
  for (int i = 0; i < 40; ++i) {
    const double t = std::round(0.05 * i * 1e4) / 1e4;  // as the TUM lines write it, within pose_at's 0.1 s gap
    own += tum_line(t, 0, 0, 0);
    mate += tum_line(t, 1.0, 0, 0);
    opponent += tum_line(t, 3.0, 1.0, 0);
    keyframes += nlohmann::json{{"t", t}, {"keyframe", i % 2}}.dump() + "\n";
    world += nlohmann::json{{"t", t},
                            {"teammates", nlohmann::json::array()},
                            {"tracks",
                             {{{"id", 1}, {"position", {1100.0, 0.0}}}, {{"id", 2}, {"position", {3030.0, 1000.0}}}}}}
                 .dump() +
             "\n";
  }
  write(run / "truth" / "robot_1_1.tum", own);
  write(run / "truth" / "robot_1_2.tum", mate);
  write(run / "truth" / "robot_2_1.tum", opponent);
  write(run / "truth" / "ball.tum", "");
  write(run / "estimate" / "robot_1_1.tum", own);
  write(run / "odometry" / "robot_1_1.tum", own);
  write(run / "keyframes" / "robot_1_1.jsonl", keyframes);
  write(run / "estimate" / "world_1_1.jsonl", world);
  write(run / "sim-summary.json",
        R"({"stack_robots": [{"team": 1, "player": 1, "team_sent": {"messages": 10, "bytes": 3000}}]})");
  const auto result = test::run_program({program(), "run", run.string(), "--json"});
  ASSERT_EQ(result.status, 0) << result.err;
  const auto robot = nlohmann::json::parse(result.out)["robots"][0];
  EXPECT_EQ(robot["tracks_mm"]["count"], 80);
  EXPECT_EQ(robot["keyframes_after_keyframe"], 0);
  EXPECT_EQ(robot["opponent_tracks_mm"]["count"], 40);
  EXPECT_NEAR(robot["opponent_tracks_mm"]["rmse"].get<double>(), 30, 1e-9);
  EXPECT_NEAR(robot["team_messages_per_minute"].get<double>(), 60.0 * 10 / 1.95, 1e-6);  // over the 1.95 s recorded
  EXPECT_NEAR(robot["team_bytes_per_minute"].get<double>(), 60.0 * 3000 / 1.95, 1e-6);
  // Without slat-net (no team_sent) there is nothing to count.
  write(run / "sim-summary.json", R"({"stack_robots": [{"team": 1, "player": 1}]})");
  const auto alone = test::run_program({program(), "run", run.string(), "--json"});
  ASSERT_EQ(alone.status, 0) << alone.err;
  EXPECT_TRUE(nlohmann::json::parse(alone.out)["robots"][0]["team_bytes_per_minute"].is_null());
}

// The robot stands for 1 s, then walks at 0.5 m/s; its estimate is 10 mm
// off at rest and 20 mm while it walks, and its keyframes all come while it
// walks, every other frame and one burst of three. slat-eval run splits the
// frames, keyframes and errors so, and counts the burst.
TEST_F(EvalProgram, RunSplitsFramesAndErrorsIntoAtRestAndMoving) {
  const fs::path run = dir / "stop-and-go";
  std::string own, estimate, keyframes;
  for (int i = 0; i < 40; ++i) {
    const double t = std::round(0.05 * i * 1e4) / 1e4;
    const bool walking = i >= 20;
    const double x = walking ? 0.5 * (t - 1.0) : 0.0;
    own += tum_line(t, x, 0, 0);
    estimate += tum_line(t, x, walking ? 0.020 : 0.010, 0);
    keyframes += nlohmann::json{{"t", t}, {"keyframe", walking && (i % 2 == 0 || i == 21)}}.dump() + "\n";
  }
  write(run / "truth" / "robot_1_1.tum", own);
  write(run / "truth" / "ball.tum", "");
  write(run / "estimate" / "robot_1_1.tum", estimate);
  write(run / "odometry" / "robot_1_1.tum", own);
  write(run / "keyframes" / "robot_1_1.jsonl", keyframes);
  write(run / "estimate" / "world_1_1.jsonl", "");
  write(run / "sim-summary.json", R"({"stack_robots": [{"team": 1, "player": 1}]})");
  const auto result = test::run_program({program(), "run", run.string(), "--json"});
  ASSERT_EQ(result.status, 0) << result.err;
  const auto robot = nlohmann::json::parse(result.out)["robots"][0];
  // The frame at 0.95 s looks 0.05 s ahead, where the robot has not moved yet.
  EXPECT_EQ(robot["at_rest"]["frames"], 20);
  EXPECT_EQ(robot["at_rest"]["keyframes"], 0);
  EXPECT_NEAR(robot["at_rest"]["position_mm"]["rmse"].get<double>(), 10, 1e-6);
  EXPECT_EQ(robot["moving"]["frames"], 20);
  EXPECT_EQ(robot["moving"]["keyframes"], 11);
  EXPECT_EQ(robot["keyframes_after_keyframe"], 2);  // every other frame, and a burst of 20, 21, 22
  EXPECT_NEAR(robot["moving"]["position_mm"]["rmse"].get<double>(), 20, 1e-6);
  const auto text = test::run_program({program(), "run", run.string()});
  EXPECT_NE(text.out.find("at rest                20 frames, 0 keyframes (0.0 %), own pose rmse 10.0 mm"),
            std::string::npos)
      << text.out;
}

// The referee puts the ball back at 1.0 s, 2 m away; the robot last saw it
// at 0.95 s and sees it again at 1.5 s, each time 10 mm off. Until then it
// cannot know where the ball is, so those frames are not its error.
TEST_F(EvalProgram, RunLeavesTheBallOutUntilItIsSeenAfterTheRefereeMovedIt) {
  const fs::path run = dir / "placed";
  std::string own, ball, world;
  for (int i = 0; i < 40; ++i) {
    const double t = std::round(0.05 * i * 1e4) / 1e4;
    const bool placed = t >= 1.0 - 1e-9, seen_again = t >= 1.5 - 1e-9;
    own += tum_line(t, 0, 0, 0);
    ball += tum_line(t, placed ? 2.0 : 0.0, 0, 0);
    const double seen_at = seen_again ? t : std::min(t, 0.95);
    world += nlohmann::json{{"t", t},
                            {"ball", {{"age_s", t - seen_at}, {"position", {(seen_again ? 2000.0 : 0.0) + 10.0, 0.0}}}}}
                 .dump() +
             "\n";
  }
  write(run / "truth" / "robot_1_1.tum", own);
  write(run / "truth" / "ball.tum", ball);
  write(run / "estimate" / "robot_1_1.tum", own);
  write(run / "odometry" / "robot_1_1.tum", own);
  write(run / "keyframes" / "robot_1_1.jsonl", "");
  write(run / "estimate" / "world_1_1.jsonl", world);
  const auto ball_error = [&] {
    const auto result = test::run_program({program(), "run", run.string(), "--json"});
    EXPECT_EQ(result.status, 0) << result.err;
    return nlohmann::json::parse(result.out)["robots"][0]["ball_mm"];
  };
  write(run / "sim-summary.json",
        R"({"ball_placements": [{"t": 1.0, "from": [4700, 0], "to": [0, 0]}], "stack_robots": [{"team": 1, "player": 1}]})");
  const auto left_out = ball_error();
  EXPECT_EQ(left_out["count"], 40 - 10);  // 1.0-1.45 s
  EXPECT_NEAR(left_out["rmse"].get<double>(), 10, 1e-6);
  write(run / "sim-summary.json", R"({"stack_robots": [{"team": 1, "player": 1}]})");
  const auto counted = ball_error();  // without the placement, 10 frames 1990 mm off
  EXPECT_EQ(counted["count"], 40);
  EXPECT_GT(counted["rmse"].get<double>(), 900);
}
