// MR-SLAT inside slat-perception, with every process of the team in
// lockstep on the three-robot scenario (thesis §5.3): the world model on the
// perception board, the own pose in the team messages, the teammates from
// their messages; judged against the sim's truth by slat-eval.
#include <gtest/gtest.h>

#include <cstdio>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "slat/eval/run_eval.hpp"
#include "slat/eval/trajectory.hpp"
#include "slat/testing/child_process.hpp"
#include "slat/testing/unique_ns.hpp"

using namespace slat;
namespace fs = std::filesystem;

namespace {

const std::string kSource = SLAT_SOURCE_DIR;

/// A run of slat-team in lockstep on a scenario of config/scenarios, in its
/// own namespace and run folder (removed when the run goes out of scope).
struct TeamRun {
  test::ScopedNamespace ns;
  fs::path out;
  test::RunResult team;

  /// seconds 0: the scenario's own duration.
  TeamRun(const std::string& scenario, const std::string& name, double seconds = 0,
          const std::vector<std::string>& extra = {})
      : out(fs::temp_directory_path() / ("slat-test-localization-" + name + "-" + std::to_string(getpid()))) {
    fs::remove_all(out);
    std::vector<std::string> argv{test::program("slat-team"), "--scenario",
                                  kSource + "/config/scenarios/" + scenario + ".yaml", "--config-dir",
                                  kSource + "/config", "--ns", ns.name(), "--out", out.string(), "--lockstep",
                                  "--log-level", "warn"};
    if (seconds > 0) argv.insert(argv.end(), {"--duration", std::to_string(seconds)});
    argv.insert(argv.end(), extra.begin(), extra.end());
    team = test::run_program(argv);
  }
  ~TeamRun() { fs::remove_all(out); }
  TeamRun(const TeamRun&) = delete;
  TeamRun& operator=(const TeamRun&) = delete;
};

/// Runs a scenario for `seconds` and returns slat-eval run --json.
nlohmann::json run_scenario_and_evaluate(const std::string& scenario, const std::string& name, double seconds,
                                         std::vector<std::string> extra = {}) {
  const TeamRun run(scenario, name, seconds, extra);
  EXPECT_EQ(run.team.status, 0) << run.team.err;
  const auto eval = test::run_program({test::program("slat-eval"), "run", run.out.string(), "--json"});
  EXPECT_EQ(eval.status, 0) << eval.err;
  return eval.status == 0 ? nlohmann::json::parse(eval.out) : nlohmann::json{};
}

/// The three-robot scenario.
nlohmann::json run_and_evaluate(const std::string& name, double seconds, std::vector<std::string> extra = {}) {
  return run_scenario_and_evaluate("three-robot-localization", name, seconds, std::move(extra));
}

}  // namespace

// The scripted walkers drift by their odometry; localization from keyframes
// and teammates' messages keeps each own pose close to the truth, and each
// robot knows where its teammates are.
TEST(LocalizationProcess, ThreeRobotsLocalizeBetterThanOdometryAndSeeTheirTeammates) {
  const auto result = run_and_evaluate("team", 20);
  ASSERT_TRUE(result.contains("robots"));
  ASSERT_EQ(result["robots"].size(), 3u);
  for (const auto& r : result["robots"]) {
    SCOPED_TRACE(r["robot"].get<std::string>());
    const double estimate = r["estimate"]["position_mm"]["rmse"].get<double>();
    const double odometry = r["odometry"]["position_mm"]["rmse"].get<double>();
    EXPECT_GT(r["estimate"]["position_mm"]["count"].get<int>(), 550);  // a pose every frame (at most 600 in 20 s)
    EXPECT_LT(estimate, 100.0);
    EXPECT_LT(estimate, odometry);
    EXPECT_LT(r["estimate"]["heading_deg_rmse"].get<double>(), 3.0);
    EXPECT_GT(r["teammates_mm"]["count"].get<int>(), 900);  // both teammates, most of the run
    EXPECT_LT(r["teammates_mm"]["rmse"].get<double>(), 200.0);
    // Consistency: the estimation error squared, normalised by the filter's
    // covariance, within its chi-square 99 % bound on at least 90 % of the
    // frames. (The first 1.5 s are not: the first keyframes pull the start
    // pose up to 0.2 m off with a small covariance; 20 s keep that below 10 %.)
    EXPECT_GT(r["nees"]["frames"].get<int>(), 550);
    EXPECT_GE(r["nees"]["within_99"].get<double>(), 0.9);
    // And not conservative either: within the two-sided 99 % bounds on at
    // least 90 % of the frames (the consistency target). Before the
    // sim's cameras erred as a NAO's, the filter's covariance was about ten
    // times the error's on the sim, and 74-84 % of this run's frames were.
    std::printf("[ nees     ] %s: within the two-sided bounds %.1f %%, mean %.2f\n", r["robot"].get<std::string>().c_str(),
                100.0 * r["nees"]["within_bounds"].get<double>(), r["nees"]["mean"].get<double>());
    EXPECT_GE(r["nees"]["within_bounds"].get<double>(), 0.9);
  }
}

// Without slat-net a robot localizes alone: no teammates in its world model.
TEST(LocalizationProcess, WithoutTeamCommunicationEachRobotLocalizesAlone) {
  const auto result = run_and_evaluate("alone", 6, {"--without", "net"});
  ASSERT_TRUE(result.contains("robots"));
  ASSERT_EQ(result["robots"].size(), 3u);
  for (const auto& r : result["robots"]) {
    SCOPED_TRACE(r["robot"].get<std::string>());
    EXPECT_EQ(r["teammates_mm"]["count"].get<int>(), 0);
    EXPECT_LT(r["estimate"]["position_mm"]["rmse"].get<double>(), 150.0);
  }
}

// A referee carries player 1 a metre to the side and turns it (at 8 s of the
// scenario); its odometry does not know. What it sees stops associating, it
// relocalizes and is back on its true pose within seconds.
TEST(LocalizationProcess, ARobotCarriedByTheRefereeRelocalizes) {
  const TeamRun run("referee-moves-a-robot", "carried", 22);
  ASSERT_EQ(run.team.status, 0) << run.team.err;
  const auto& out = run.out;
  const auto truth = eval::read_tum(out / "truth" / "robot_1_1.tum");
  const auto estimate = eval::read_tum(out / "estimate" / "robot_1_1.tum");
  const auto error_at = [&](double t) {
    const auto e = eval::pose_at(estimate, t, 0.2);
    const auto q = eval::pose_at(truth, t);
    EXPECT_TRUE(e && q) << "no pose at " << t << " s";
    return e && q ? std::hypot(e->x_mm - q->x_mm, e->y_mm - q->y_mm) : 1e9;
  };
  EXPECT_LT(error_at(7.5), 150.0);  // before
  EXPECT_GT(error_at(8.1), 700.0);  // just carried: the estimate is where it was
  double worst_after = 0.0;
  for (double t = 16.0; t <= 21.5; t += 0.5) worst_after = std::max(worst_after, error_at(t));
  EXPECT_LT(worst_after, 150.0);
}

// Figure 5.1(b): the watcher walks towards an opponent that stands, then
// walks across its view. Its track follows the opponent within the issue's
// 250 mm (RMSE of the track samples within 1 m of it), through the
// keyframe gate's gaps, until the opponent leaves the view.
TEST(LocalizationProcess, AnOpponentWalkingAcrossTheViewIsTrackedWithin250mm) {
  const auto result = run_scenario_and_evaluate("fig51b-walking-watcher", "opponent", 20);
  ASSERT_TRUE(result.contains("robots"));
  ASSERT_EQ(result["robots"].size(), 1u);
  const auto& r = result["robots"][0];
  EXPECT_GT(r["opponent_tracks_mm"]["count"].get<int>(), 400);  // most of the 18 s it is in view (30 per s)
  EXPECT_LT(r["opponent_tracks_mm"]["rmse"].get<double>(), 250.0);
}

namespace {

/// The id of the track within 500 mm of `at` nearest to it, or -1.
long track_near(const nlohmann::json& world, const eval::StampedPose& at) {
  long id = -1;
  double nearest = 500.0;
  for (const auto& k : world.value("tracks", nlohmann::json::array())) {
    const double d = std::hypot(k.at("position")[0].get<double>() - at.x_mm, k.at("position")[1].get<double>() - at.y_mm);
    if (d < nearest) {
      nearest = d;
      id = k.at("id").get<long>();
    }
  }
  return id;
}

}  // namespace

// Two opponents walk to and fro across a still watcher's view, 0.6 m apart
// in depth (config/scenarios/crossing-opponents.yaml); at each crossing the
// nearer hides the farther for about a second. The issue asks that both
// keep their identities in at least 90 % of the crossings: the track
// nearest each opponent 1.5 s before a crossing is the one nearest it 1.5 s
// after. (Without the occlusion test of the duplicate rule the hidden
// one was taken for a duplicate of the one in front, and 4 of 9 crossings
// gave it a new track.)
TEST(LocalizationProcess, TwoOpponentsCrossingInFrontOfAWatcherKeepTheirTracks) {
  const TeamRun run("crossing-opponents", "crossing");
  ASSERT_EQ(run.team.status, 0) << run.team.err;
  const auto& out = run.out;
  const auto watcher = eval::read_tum(out / "truth" / "robot_1_1.tum");
  const auto near = eval::read_tum(out / "truth" / "robot_2_1.tum");
  const auto far = eval::read_tum(out / "truth" / "robot_2_2.tum");
  const auto world = eval::read_jsonl(out / "estimate" / "world_1_1.jsonl");
  ASSERT_GT(world.size(), 2500u);
  const auto world_at = [&](double t) {
    const auto it = std::lower_bound(world.begin(), world.end(), t,
                                     [](const nlohmann::json& w, double s) { return w.at("t").get<double>() < s; });
    return it == world.end() ? world.back() : *it;
  };
  const auto bearing_gap = [&](double t) {
    const auto w = eval::pose_at(watcher, t), a = eval::pose_at(near, t), b = eval::pose_at(far, t);
    if (!w || !a || !b) throw std::runtime_error("no truth at " + std::to_string(t) + " s");
    return std::remainder(std::atan2(a->y_mm - w->y_mm, a->x_mm - w->x_mm) - std::atan2(b->y_mm - w->y_mm, b->x_mm - w->x_mm),
                          2 * M_PI);
  };
  int crossings = 0, kept = 0;
  double previous = bearing_gap(0.1);
  for (double t = 0.2; t < 98.0; t += 0.1) {
    const double gap = bearing_gap(t);
    if ((gap > 0) == (previous > 0)) continue;
    previous = gap;
    if (t < 1.5) continue;
    ++crossings;
    const auto ids = [&](double s) {
      const auto a = eval::pose_at(near, s), b = eval::pose_at(far, s);
      if (!a || !b) throw std::runtime_error("no truth at " + std::to_string(s) + " s");
      return std::pair{track_near(world_at(s), *a), track_near(world_at(s), *b)};
    };
    const auto before = ids(t - 1.5), after = ids(t + 1.5);
    const bool ok = before.first >= 0 && before.second >= 0 && before.first != before.second && before == after;
    std::printf("[ crossing ] %.1f s: tracks %ld %ld before, %ld %ld after%s\n", t, before.first, before.second,
                after.first, after.second, ok ? "" : " (lost)");
    kept += ok ? 1 : 0;
  }
  EXPECT_GE(crossings, 8);
  EXPECT_GE(kept, 0.9 * crossings) << kept << " of " << crossings << " crossings kept both identities";
}
