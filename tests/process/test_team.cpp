// The team on one host: slat-team starts the sim and every robot's
// processes, supervises them, and leaves nothing behind.
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "slat/motion/board.hpp"
#include "slat/net/board.hpp"
#include "slat/net/team_measurement.hpp"
#include "slat/perception/board.hpp"
#include "slat/shm/board.hpp"
#include "slat/sim/truth_board.hpp"
#include "slat/testing/child_process.hpp"
#include "slat/testing/unique_ns.hpp"
#include "slat/testing/wait.hpp"
#include "team_run.hpp"

using namespace slat;
namespace fs = std::filesystem;
using test::program;
using test::fresh_dir;
using test::read_file;
using test::team_args;
using test::wait_until;

namespace {

const std::string kSource = SLAT_SOURCE_DIR;

/// Processes whose command line mentions the namespace.
int processes_in_namespace(const std::string& ns) {
  int count = 0;
  for (const auto& entry : fs::directory_iterator("/proc")) {
    const auto name = entry.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::string cmdline = read_file(entry.path() / "cmdline");
    std::replace(cmdline.begin(), cmdline.end(), '\0', ' ');
    if (cmdline.find("--ns " + ns + " ") != std::string::npos) ++count;
  }
  return count;
}


}  // namespace

// Also what each robot estimated: its teammates' messages reach it at the
// same ticks in every run (the team_delivery phase), however fast DDS is.
TEST(Team, LockstepRunsOfOneSeedGiveIdenticalTrajectoriesAndEstimates) {
  std::string trajectories[2];
  std::string estimates[2];
  for (int run = 0; run < 2; ++run) {
    test::ScopedNamespace ns;
    const auto out = fresh_dir("det" + std::to_string(run));
    const auto result = test::run_program(
        team_args("three-robot-localization.yaml", ns.name(), out, {"--lockstep", "--duration", "3"}));
    ASSERT_EQ(result.status, 0) << result.err;
    for (const std::string robot : {"1_1", "1_2", "1_3"}) {
      const auto truth = read_file(out / "truth" / ("robot_" + robot + ".tum"));
      const auto odometry = read_file(out / "odometry" / ("robot_" + robot + ".tum"));
      EXPECT_GT(std::count(truth.begin(), truth.end(), '\n'), 290) << robot;
      trajectories[run] += truth + odometry;
      estimates[run] += read_file(out / "estimate" / ("robot_" + robot + ".tum")) +
                        read_file(out / "estimate" / ("world_" + robot + ".jsonl"));
    }
    // No teammate's message was given up for lost (that would not be deterministic).
    const auto summary = nlohmann::json::parse(read_file(out / "sim-summary.json"));
    for (const auto& robot : summary.at("stack_robots")) {
      EXPECT_GT(robot.at("team_sent").at("messages").get<int>(), 0) << robot.dump();
      EXPECT_EQ(robot.at("team_sent").at("delivery_timeouts").get<int>(), 0) << robot.dump();
    }
    fs::remove_all(out);
  }
  EXPECT_EQ(trajectories[0], trajectories[1]);
  // The robots did walk: the trajectory is not the start pose repeated.
  EXPECT_NE(trajectories[0].find("-3.4"), std::string::npos);
  // The estimates hold what teammates sent (the ball they saw, their poses).
  EXPECT_NE(estimates[0].find("\"teammates\":[{\"player\""), std::string::npos);
  if (estimates[0] != estimates[1]) {
    const auto at = std::mismatch(estimates[0].begin(), estimates[0].end(), estimates[1].begin(), estimates[1].end());
    const auto offset = static_cast<std::size_t>(at.first - estimates[0].begin());
    ADD_FAILURE() << "the estimates of two runs of one seed differ from byte " << offset << ": "
                  << estimates[0].substr(offset, 120) << " | " << estimates[1].substr(offset, 120);
  }
}

TEST(Team, StartsAndStopsWithNothingLeftBehind) {
  test::ScopedNamespace ns;
  const auto out = fresh_dir("clean");
  const auto result = test::run_program(team_args("fig51a-still-watcher.yaml", ns.name(), out, {"--duration", "2"}));
  ASSERT_EQ(result.status, 0) << result.err;
  EXPECT_TRUE(shm::list_boards(ns.name()).empty());
  EXPECT_EQ(processes_in_namespace(ns.name()), 0);
  for (const char* file : {"summary.json", "sim-summary.json", "events.json", "scenario.yaml",
                           "truth/robot_1_1.tum", "truth/robot_2_1.tum", "truth/ball.tum",
                           "truth/visibility.jsonl", "odometry/robot_1_1.tum", "estimate/robot_1_1.tum",
                           "keyframes/robot_1_1.jsonl", "logs/sim.log",
                           "logs/motion-1-1.log", "logs/behavior-1-1.log", "logs/supervisor.log"}) {
    EXPECT_TRUE(fs::exists(out / file)) << file;
  }
  EXPECT_NE(result.out.find("run folder: " + out.string()), std::string::npos) << result.out;
  fs::remove_all(out);
}

TEST(Team, SigtermStopsTheTeamEarlyAndCleansUp) {
  test::ScopedNamespace ns;
  const auto out = fresh_dir("term");
  test::ChildProcess team(team_args("fig51a-still-watcher.yaml", ns.name(), out, {"--duration", "60"}));
  ASSERT_TRUE(wait_until([&] { return shm::list_boards(ns.name()).size() >= 4; }, 60));
  team.kill(SIGTERM);
  EXPECT_EQ(team.wait(), 0) << team.err();
  EXPECT_TRUE(shm::list_boards(ns.name()).empty());
  EXPECT_EQ(processes_in_namespace(ns.name()), 0);
  fs::remove_all(out);
}

TEST(Team, SigkilledRobotProcessIsRestartedAndWritesItsBoardAgain) {
  test::ScopedNamespace ns;
  const auto out = fresh_dir("restart");
  test::ChildProcess team(team_args("fig51b-walking-watcher.yaml", ns.name(), out, {"--duration", "120"}));
  shm::Reader<motion::Board> motion_board(ns.board("motion", 1, 1));
  ASSERT_TRUE(wait_until([&] {
    return motion_board.open() && motion_board.board()->writer_status().alive &&
           motion_board.entry<"state">().version() > 10;
  }, 60));
  const auto* reader = motion_board.board();
  const auto first_pid = reader->writer_status().pid;
  const auto versions_before = motion_board.entry<"state">().version();
  ASSERT_EQ(kill(first_pid, SIGKILL), 0);
  ASSERT_TRUE(wait_until([&] {
    const auto s = reader->writer_status();
    return s.alive && s.pid != first_pid;
  }, 30)) << "motion was not restarted";
  // The restarted motion writes the same board again, numbering on.
  const auto& state = motion_board.entry<"state">();
  EXPECT_TRUE(wait_until([&] { return state.version() > versions_before + 20; }, 30));
  EXPECT_EQ(reader->writer_status().generation, 2u);
  // And the robot walks on: in the sim's truth it keeps going down the field.
  shm::Reader<sim::TruthBoard> truth(ns.board("truth", 0, 0));
  ASSERT_TRUE(truth.wait_open(5 * core::kNanosPerSecond));
  const auto x_of_walker = [&] { return truth.read<"world">()->value.robots[0].pose.x(); };
  const double x_after_restart = x_of_walker();
  EXPECT_TRUE(wait_until([&] { return x_of_walker() > x_after_restart + 150; }, 30))
      << "the robot did not walk on after motion's restart: x " << x_of_walker();
  team.kill(SIGTERM);
  EXPECT_EQ(team.wait(), 0) << team.err();
  const auto log = read_file(out / "logs" / "supervisor.log");
  EXPECT_NE(log.find("motion-1-1 killed by signal 9"), std::string::npos) << log;
  EXPECT_NE(log.find("restarted motion-1-1"), std::string::npos) << log;
  EXPECT_TRUE(shm::list_boards(ns.name()).empty());
  fs::remove_all(out);
}

TEST(Team, BadScenarioIsRefusedWithFileLineAndKey) {
  test::ScopedNamespace ns;
  const auto dir = fresh_dir("bad");
  fs::create_directories(dir);
  std::ofstream(dir / "bad.yaml") << "name: bad\nduration_s: 10\nrobots:\n  - team: 1\n    player: 9\n    pose: [0, 0, 0]\n";
  auto args = team_args("default.yaml", ns.name(), dir / "run", {});
  args[2] = (dir / "bad.yaml").string();
  const auto result = test::run_program(args);
  EXPECT_EQ(result.status, 1);
  EXPECT_NE(result.err.find("bad.yaml:5: robots[0].player: expected an integer in [1,7], got '9'"),
            std::string::npos)
      << result.err;
  EXPECT_TRUE(shm::list_boards(ns.name()).empty());
  std::ofstream(dir / "typo.yaml") << "name: typo\nrobots:\n  - team: 1\n    player: 1\n    pose: [0, 0, 0]\n    contrl: stack\n";
  args[2] = (dir / "typo.yaml").string();
  const auto typo = test::run_program(args);
  EXPECT_EQ(typo.status, 1);
  EXPECT_NE(typo.err.find("typo.yaml:6: robots[0].contrl: unknown key"), std::string::npos) << typo.err;
  fs::remove_all(dir);
}

TEST(Team, WrongCommandLineUseExitsWithTwo) {
  EXPECT_EQ(test::run_program({program("slat-team")}).status, 2);
  EXPECT_EQ(test::run_program({program("slat-team"), "--scenario", "/nonexistent.yaml"}).status, 2);
  EXPECT_EQ(test::run_program({program("slat-team"), "--scenario",
                               kSource + "/config/scenarios/default.yaml", "--ns", "a.b"}).status, 2);
}

TEST(Team, TeammatesHearEachOthersKeyframesThroughPerceptionAndNet) {
  test::ScopedNamespace ns;
  const auto out = fresh_dir("teammates");
  test::ChildProcess team(team_args("three-robot-localization.yaml", ns.name(), out, {"--duration", "120"}));
  shm::Reader<net::TeamBoard> board(ns.board("team", 1, 1));
  const bool heard = wait_until([&] {
    const auto status = board.read<"teammates">();
    return status && status->value.teammates[1].received >= 5 && status->value.teammates[2].received >= 5;
  }, 90);
  ASSERT_TRUE(heard) << "robot 1.1 did not hear players 2 and 3";
  const auto status = board.read<"teammates">();
  EXPECT_EQ(status->value.teammates[0].received, 0u);  // its own slot stays empty
  EXPECT_EQ(status->value.teammates[1].active, 1);
  EXPECT_EQ(status->value.rejected.invalid_value, 0u);  // perception's messages pass slat-net's checks
  EXPECT_EQ(status->value.rejected.too_old, 0u);
  // What arrives is what perception measured: the message carries landmarks.
  shm::Reader<perception::Board> perception(ns.board("perception", 1, 2));
  const auto outgoing = perception.read<"outgoing">();
  ASSERT_TRUE(outgoing);
  EXPECT_EQ(outgoing->value.keyframe, 1);
  team.kill(SIGTERM);
  EXPECT_EQ(team.wait(), 0) << team.err();
  EXPECT_TRUE(shm::list_boards(ns.name()).empty());
  fs::remove_all(out);
}
