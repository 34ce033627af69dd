// The world, scenarios and the run output of the simulator, and the script
// follower and walk that the sim shares with behavior and motion.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <vector>

#include "slat/behavior/script.hpp"
#include "slat/core/angle.hpp"
#include "slat/motion/walk.hpp"
#include "slat/perception/localization/params.hpp"
#include "slat/sim/run_output.hpp"
#include "slat/sim/scenario.hpp"
#include "slat/sim/world.hpp"
#include "slat/testing/source_tree.hpp"

using namespace slat;
namespace fs = std::filesystem;

namespace {


const core::FieldModel& field() {
  static const auto model = core::FieldModel::load(test::config_dir());
  return model;
}

fs::path write_scenario(const std::string& name, const std::string& text) {
  const auto dir = fs::temp_directory_path() / ("slat-test-world-" + std::to_string(getpid()));
  fs::create_directories(dir);
  const auto file = dir / name;
  std::ofstream(file) << text;
  return file;
}

std::string load_error(const std::string& text) {
  try {
    sim::load_scenario(write_scenario("s.yaml", text), field());
  } catch (const core::ConfigError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(Scenario, EveryShippedScenarioLoads) {
  for (const auto& file : fs::directory_iterator(test::config_dir() / "scenarios")) {
    const auto s = sim::load_scenario(file.path(), field());
    EXPECT_FALSE(s.robots.empty()) << file.path();
    EXPECT_FALSE(s.stack_robots().empty()) << file.path();
  }
}

TEST(Scenario, ReadsRobotsScriptsBallAndErrorModel) {
  const auto s = sim::load_scenario(write_scenario("ok.yaml", R"(name: ok
duration_s: 12
seed: 9
error_model: {scale_forward: 0.1, camera_yaw_sigma_rad: 0.02}
ball: {position: [100, 200], kicks: [{at_s: 1, velocity: [500, 0]}]}
robots:
  - team: 1
    player: 2
    control: stack
    pose: [-1000, 500, 90]
    error_model: {drift_rad_per_m: 0.2}
    script:
      - go_to: [0, 0, 45]
        speed: 150
      - pause: 2
      - turn_to: -90
)"),
                                     field());
  EXPECT_EQ(s.name, "ok");
  EXPECT_EQ(s.seed, 9u);
  ASSERT_EQ(s.robots.size(), 1u);
  const auto& r = s.robots[0];
  EXPECT_TRUE(r.stack);
  EXPECT_NEAR(r.start.theta(), core::kPi / 2, 1e-12);
  EXPECT_DOUBLE_EQ(r.error.scale_forward, 0.1);   // the scenario's
  EXPECT_DOUBLE_EQ(r.error.drift_rad_per_m, 0.2);  // its own on top
  EXPECT_DOUBLE_EQ(r.error.camera_yaw_sigma_rad, 0.02);
  EXPECT_DOUBLE_EQ(r.error.camera_tilt_sigma_rad, sim::ErrorModel{}.camera_tilt_sigma_rad);
  ASSERT_EQ(r.script.waypoints.size(), 3u);
  EXPECT_EQ(r.script.waypoints[0].kind, behavior::Waypoint::Kind::go_to);
  EXPECT_NEAR(*r.script.waypoints[0].heading, core::kPi / 4, 1e-12);
  EXPECT_DOUBLE_EQ(r.script.waypoints[1].duration_s, 2.0);
  EXPECT_EQ(s.ball.kicks.size(), 1u);
}

TEST(Scenario, BadFilesNameFileLineAndKey) {
  EXPECT_NE(load_error("robots:\n  - team: 3\n    player: 1\n    pose: [0, 0, 0]\n")
                .find("s.yaml:2: robots[0].team: expected an integer in [1,2], got '3'"),
            std::string::npos);
  EXPECT_NE(load_error("robots:\n  - team: 1\n    player: 1\n    pose: [0, 0]\n")
                .find("s.yaml:4: robots[0].pose: expected [x_mm, y_mm, heading_deg]"),
            std::string::npos);
  EXPECT_NE(load_error("robots:\n  - team: 1\n    player: 1\n    pose: [9000, 0, 0]\n")
                .find("start position lies outside the carpet"),
            std::string::npos);
  EXPECT_NE(load_error("robots:\n  - {team: 1, player: 1, pose: [0, 0, 0]}\n  - {team: 1, player: 1, pose: [500, 0, 0]}\n")
                .find("appears twice"),
            std::string::npos);
  EXPECT_NE(load_error("robots:\n  - team: 1\n    player: 1\n    pose: [0, 0, 0]\n    script:\n      - fly: 3\n")
                .find("expected one of go_to, pause, turn_to"),
            std::string::npos);
  EXPECT_NE(load_error("robots:\n  - team: 1\n    player: 1\n    pose: [0, 0, 0]\n    teleports:\n"
                       "      - {at_s: 5, pose: [0, 0, 0]}\n      - {at_s: 2, pose: [0, 0, 0]}\n")
                .find("s.yaml:7: robots[0].teleports[1].at_s: teleports must be in time order"),
            std::string::npos);
  EXPECT_NE(load_error("robots:\n  - team: 1\n    player: 1\n    pose: [0, 0, 0]\n    teleports:\n"
                       "      - {at_s: 5, pose: [0, 9000, 0]}\n")
                .find("lies outside the carpet"),
            std::string::npos);
  EXPECT_NE(load_error("duration_s: fast\nrobots: []\n").find("s.yaml:1: duration_s: expected a number"),
            std::string::npos);
  EXPECT_NE(load_error("robots: []\nspeed: 3\n").find("a scenario needs at least one robot"), std::string::npos);
  EXPECT_NE(load_error("robots:\n  - {team: 1, player: 1, pose: [0, 0, 0]}\nsped: 3\n").find("s.yaml:3: sped: unknown key"),
            std::string::npos);
}

TEST(ErrorModel, OdometryAloneDriftsAwayFromTheTruth) {
  std::mt19937_64 rng(1);
  sim::ErrorModel error;
  core::OdometryDelta truth;
  core::OdometryDelta commanded;
  const motion::WalkVelocity walk{200, 0, 0.1};
  for (int i = 0; i < 3000; ++i) {  // 30 s
    truth = truth * sim::World::true_motion(walk, 0.01, error, rng);
    commanded = commanded * core::OdometryDelta(walk.vx_mm_s * 0.01, 0, walk.omega_rad_s * 0.01);
  }
  const double drift = core::distance(truth.position(), commanded.position());
  EXPECT_GT(drift, 150.0);
  EXPECT_LT(drift, 1500.0);
  // No error model: no drift.
  sim::ErrorModel none{0, 0, 0, 0, 0, 0, 0, 0, 0, 1};
  core::OdometryDelta exact;
  for (int i = 0; i < 3000; ++i) exact = exact * sim::World::true_motion(walk, 0.01, none, rng);
  EXPECT_NEAR(core::distance(exact.position(), commanded.position()), 0.0, 1e-6);
}

// The filter's consistency on the sim rests on its model of the camera's
// error being the sim's (config/localization.yaml association.camera_error):
// change one, change the other.
TEST(ErrorModel, TheCamerasErrorIsTheOneTheShippedFilterModels) {
  const auto filter = perception::localization::LocalizationParams::load(std::string(SLAT_SOURCE_DIR) + "/config");
  const sim::ErrorModel sim;
  const auto& c = filter.association.camera_error;
  EXPECT_DOUBLE_EQ(c.correlation_s, sim.camera_error_correlation_s);
  EXPECT_DOUBLE_EQ(c.yaw_sigma_rad, sim.camera_yaw_sigma_rad);
  EXPECT_DOUBLE_EQ(c.tilt_sigma_rad, sim.camera_tilt_sigma_rad);
}

TEST(ErrorModel, TheCamerasErrorIsASlowAngleOfItsSigma) {
  // Walking, each angle is a first-order Gauss-Markov process: its spread
  // is the model's sigma, and one correlation time later it keeps exp(-1)
  // of its value.
  std::mt19937_64 rng(3);
  sim::ErrorModel error;
  error.camera_tilt_sigma_rad = 0.002;
  error.camera_yaw_sigma_rad = 0.005;
  error.camera_error_correlation_s = 0.3;
  sim::CameraError camera;
  constexpr double kDt = 0.01;
  constexpr int kLag = 30;  // 0.3 s
  std::vector<double> yaw, pitch;
  for (int i = 0; i < 200000; ++i) {  // 2000 s
    sim::World::drift_camera_error(camera, kDt, true, error, rng);
    yaw.push_back(camera.head_yaw);
    pitch.push_back(camera.torso_pitch);
  }
  const auto rms = [](const std::vector<double>& x) {
    double sum = 0;
    for (double v : x) sum += v * v;
    return std::sqrt(sum / static_cast<double>(x.size()));
  };
  EXPECT_NEAR(rms(yaw), 0.005, 0.0005);
  EXPECT_NEAR(rms(pitch), 0.002, 0.0002);
  double lagged = 0, same = 0;
  for (std::size_t i = kLag; i < yaw.size(); ++i) {
    lagged += yaw[i] * yaw[i - kLag];
    same += yaw[i] * yaw[i];
  }
  EXPECT_NEAR(lagged / same, std::exp(-1.0), 0.05);
  // Standing, the sway settles: after ten correlation times almost none is left.
  camera = {0.004, -0.004, 0.01};
  for (int i = 0; i < 300; ++i) sim::World::drift_camera_error(camera, kDt, false, error, rng);
  EXPECT_LT(std::abs(camera.head_yaw), 0.01 * std::exp(-9.0));
  EXPECT_LT(std::abs(camera.torso_roll) + std::abs(camera.torso_pitch), 0.008 * std::exp(-9.0));
  // Without the camera terms the camera is the body's.
  error.camera_tilt_sigma_rad = error.camera_yaw_sigma_rad = 0;
  camera = {};
  for (int i = 0; i < 1000; ++i) sim::World::drift_camera_error(camera, kDt, true, error, rng);
  EXPECT_LT(std::abs(camera.head_yaw) + std::abs(camera.torso_roll) + std::abs(camera.torso_pitch), 1e-12);
}

TEST(World, ScriptedRobotReachesItsWaypointsAndTheBallRollsOut) {
  const auto s = sim::load_scenario(write_scenario("walk.yaml", R"(robots:
  - team: 2
    player: 1
    pose: [0, 0, 0]
    script:
      - go_to: [1000, 500, 90]
        speed: 200
ball: {position: [0, 0], velocity: [600, 0], friction_mm_s2: 300}
)"),
                                    field());
  sim::World world(s, field());
  for (int i = 0; i < 2000; ++i) world.step(0.01, [](const sim::SimRobot&) { return std::nullopt; });
  const auto& pose = world.robots()[0].pose;
  EXPECT_NEAR(pose.x(), 1000, 45);
  EXPECT_NEAR(pose.y(), 500, 45);
  EXPECT_NEAR(pose.theta(), core::kPi / 2, 0.06);
  EXPECT_TRUE(world.robots()[0].follower->finished());
  // v^2 / (2 a) = 600 mm: the ball stops there.
  EXPECT_NEAR(world.ball().position.x, 600, 10);
  EXPECT_NEAR(world.ball().velocity_mm_s.norm(), 0, 1e-9);
}

TEST(World, ARefereeCarriesARobotAtItsTime) {
  const auto s = sim::load_scenario(write_scenario("carried.yaml", R"(robots:
  - team: 1
    player: 1
    pose: [0, 0, 0]
    teleports:
      - {at_s: 0.5, pose: [-2000, 1000, 90]}
)"),
                                    field());
  sim::World world(s, field());
  for (int i = 0; i < 49; ++i) world.step(0.01, [](const sim::SimRobot&) { return std::nullopt; });
  EXPECT_TRUE(world.robots()[0].pose.is_approx(core::RobotPose(0, 0, 0), 1e-9));
  world.step(0.01, [](const sim::SimRobot&) { return std::nullopt; });
  EXPECT_TRUE(world.robots()[0].pose.is_approx(core::RobotPose(-2000, 1000, core::kPi / 2), 1e-9, 1e-9));
}

TEST(World, BallBouncesOffTheCarpetEdge) {
  const auto s = sim::load_scenario(write_scenario("ball.yaml",
                                                   "robots:\n  - {team: 1, player: 1, pose: [0, 0, 0]}\n"
                                                   "ball: {position: [5000, 0], velocity: [2000, 0], friction_mm_s2: 0}\n"),
                                    field());
  sim::World world(s, field());
  for (int i = 0; i < 50; ++i) world.step(0.01, [](const sim::SimRobot&) { return std::nullopt; });
  EXPECT_LT(world.ball().velocity_mm_s.x(), 0);
  EXPECT_LE(world.ball().position.x, field().carpet_area().x_max);
}

TEST(World, InAGameTheRefereePutsAnOutBallBackAndWithoutOneItStaysOut) {
  // Rolling out over the sideline and stopping 300 mm beyond it.
  const std::string robot_and_ball =
      "robots:\n  - {team: 1, player: 1, control: game, pose: [0, 0, 0]}\n"
      "ball: {position: [1000, 2700], velocity: [0, 600], friction_mm_s2: 300}\n";
  const std::string game = "game:\n  states: [{at_s: 0, state: playing}]\n  ball_out_replaced_after_s: 2\n";
  const auto run = [](const sim::Scenario& s, double seconds) {
    sim::World world(s, field());
    for (int i = 0; i < std::lround(seconds / 0.01); ++i) {
      world.step(0.01, [](const sim::SimRobot&) { return std::nullopt; });
    }
    return world.ball();
  };
  const auto refereed = sim::load_scenario(write_scenario("out.yaml", robot_and_ball + game), field());
  EXPECT_NEAR(run(refereed, 2.5).position.y, 3300, 10);  // out since 0.8 s, not yet back
  const auto back = run(refereed, 4.0);
  EXPECT_NEAR(back.position.x, 1000, 1e-9);
  EXPECT_NEAR(back.position.y, 2500, 1e-9);
  EXPECT_EQ(back.velocity_mm_s.norm(), 0.0);
  const auto unrefereed = sim::load_scenario(write_scenario("free.yaml", robot_and_ball), field());
  EXPECT_NEAR(run(unrefereed, 4.0).position.y, 3300, 10);
  // A ball in play is not touched, even by a referee who puts an out one back at once.
  const auto at_once = sim::load_scenario(
      write_scenario("now.yaml", "robots:\n  - {team: 1, player: 1, control: game, pose: [0, 0, 0]}\n"
                                 "ball: {position: [0, 1000], velocity: [600, 0], friction_mm_s2: 300}\n"
                                 "game:\n  states: [{at_s: 0, state: playing}]\n  ball_out_replaced_after_s: 0\n"),
      field());
  const auto rolling = run(at_once, 1.0);
  EXPECT_NEAR(rolling.position.x, 450, 10);  // 600 t - 150 t^2
  EXPECT_NEAR(rolling.velocity_mm_s.x(), 300, 10);
}

TEST(World, TheRefereePutsABallFromAGoalOnTheCentreMarkAndAnOutOneInsideTheLines) {
  const auto& f = field().dimensions();
  using P = core::Point2<core::FieldFrame>;
  EXPECT_TRUE(sim::World::replaced_ball(P{4700, 300}, f).is_approx(P{0, 0}, 1e-9));
  EXPECT_TRUE(sim::World::replaced_ball(P{4700, -1000}, f).is_approx(P{4000, -1000}, 1e-9));
  EXPECT_TRUE(sim::World::replaced_ball(P{-4800, 3300}, f).is_approx(P{-4000, 2500}, 1e-9));
  EXPECT_TRUE(sim::World::replaced_ball(P{4400, 2900}, f).is_approx(P{4400, 2900}, 1e-9));  // in play
}

namespace {

/// When config/motions/kick_*.yaml's foot meets the ball.
constexpr double kKickContactS = 0.95;

/// A stack robot's motion state: standing, or d seconds into a keyframe motion.
motion::MotionState playing(motion::Action action, double elapsed_s) {
  motion::MotionState m;
  m.action = action;
  m.action_elapsed_s = elapsed_s;
  const bool kick = action == motion::Action::kick_left || action == motion::Action::kick_right;
  m.action_contact_s = kick ? kKickContactS : 0.0;
  return m;
}

const char* kStackRobotAndBall = R"(robots:
  - {team: 1, player: 1, control: game, pose: [0, 0, 0]}
ball: {position: [180, 50], friction_mm_s2: 0}
)";

}  // namespace

TEST(World, AKicksSwingSendsABallAtTheFootOffAlongTheRobotsHeading) {
  const auto s = sim::load_scenario(write_scenario("kick.yaml", kStackRobotAndBall), field());
  sim::World world(s, field());
  double elapsed = 0;
  while (elapsed < kKickContactS + 0.05) {
    elapsed += 0.01;
    world.step(0.01, [&](const sim::SimRobot&) { return playing(motion::Action::kick_left, elapsed); });
  }
  const auto v = world.ball().velocity_mm_s;
  EXPECT_NEAR(v.norm(), s.ball.kick_speed_mm_s, 0.3 * s.ball.kick_speed_mm_s);
  EXPECT_LT(std::abs(std::atan2(v.y(), v.x())), core::deg_to_rad(15));
}

TEST(World, TheWrongFootOrABallOutOfReachIsNotKicked) {
  const auto s = sim::load_scenario(write_scenario("nokick.yaml", kStackRobotAndBall), field());
  for (const auto action : {motion::Action::kick_right, motion::Action::sit}) {
    sim::World world(s, field());
    double elapsed = 0;
    for (int i = 0; i < 150; ++i) {
      elapsed += 0.01;
      world.step(0.01, [&](const sim::SimRobot&) { return playing(action, elapsed); });
    }
    EXPECT_EQ(world.ball().velocity_mm_s.norm(), 0.0) << motion::to_string(action);
  }
}

TEST(World, AWalkingRobotPushesTheBallOutOfItsWay) {
  const auto s = sim::load_scenario(write_scenario("push.yaml", R"(robots:
  - {team: 1, player: 1, control: game, pose: [0, 0, 0]}
ball: {position: [400, 0], friction_mm_s2: 300}
)"),
                                    field());
  sim::World world(s, field());
  motion::MotionState walking;
  walking.vx_mm_s = 200;
  for (int i = 0; i < 200; ++i) world.step(0.01, [&](const sim::SimRobot&) { return walking; });
  const double gap = world.ball().position.x - world.robots()[0].pose.x();
  EXPECT_GE(gap, s.ball.body_radius_mm + field().dimensions().ball_diameter / 2 - 1.0);
  EXPECT_GT(world.ball().position.x, 400.0);
}

TEST(GameScript, StatesAndPenaltiesAtTheirTimes) {
  const auto s = sim::load_scenario(write_scenario("game.yaml", R"(robots:
  - {team: 1, player: 1, control: game, pose: [0, 0, 0]}
game:
  kicking_team: 2
  states: [{at_s: 0, state: initial}, {at_s: 1, state: ready}, {at_s: 5, state: playing}]
  penalties: [{at_s: 6, duration_s: 4, team: 1, player: 3}]
)"),
                                    field());
  ASSERT_TRUE(s.game.enabled());
  EXPECT_EQ(sim::game_at(s.game, 0.5, 0).state, net::GameState::initial);
  EXPECT_EQ(sim::game_at(s.game, 1.0, 0).state, net::GameState::ready);
  const auto playing = sim::game_at(s.game, 7.5, 9);
  EXPECT_EQ(playing.state, net::GameState::playing);
  EXPECT_EQ(playing.packet_number, 9);
  EXPECT_EQ(playing.kicking_team, 2);
  EXPECT_EQ(playing.teams[0].team_number, 1);
  EXPECT_EQ(playing.teams[0].players[2].penalty, 2);
  EXPECT_EQ(playing.teams[0].players[2].secs_till_unpenalised, 3);
  EXPECT_EQ(playing.teams[1].players[2].penalty, 0);
  EXPECT_EQ(sim::game_at(s.game, 10.0, 0).teams[0].players[2].penalty, 0);
  EXPECT_EQ(sim::game_at(s.game, 8.0, 0).secs_remaining, 600 - 3);
}

TEST(GameScript, BadGamesNameFileLineAndKey) {
  const std::string robot = "robots:\n  - {team: 1, player: 1, control: game, pose: [0, 0, 0]}\n";
  EXPECT_NE(load_error(robot + "game:\n  states: [{at_s: 3, state: ready}, {at_s: 1, state: set}]\n")
                .find("states must be in time order"),
            std::string::npos);
  EXPECT_NE(load_error(robot + "game:\n  states:\n    - {at_s: 0, state: kickoff}\n")
                .find("s.yaml:5: game.states[0].state: expected one of"),
            std::string::npos);
  EXPECT_NE(load_error("robots:\n  - {team: 1, player: 1, control: game, pose: [0, 0, 0], script: [{pause: 1}]}\n")
                .find("a robot with control: game has no script"),
            std::string::npos);
}

TEST(Walk, RespectsSpeedAndAccelerationLimitsAndIntegratesOdometry) {
  motion::WalkController walk;
  motion::MotionRequest request;
  request.mode = motion::MotionMode::walk;
  request.vx_mm_s = 1000;  // beyond the NAO's
  request.omega_rad_s = 5;
  const auto first = walk.step(request, 0.01);
  EXPECT_NEAR(first.vx_mm_s, 5, 1e-9);  // 500 mm/s^2 * 10 ms
  for (int i = 0; i < 200; ++i) walk.step(request, 0.01);
  EXPECT_DOUBLE_EQ(walk.velocity().vx_mm_s, motion::WalkLimits{}.max_vx_mm_s);
  EXPECT_DOUBLE_EQ(walk.velocity().omega_rad_s, motion::WalkLimits{}.max_omega_rad_s);
  // Standing: decelerates to zero and the odometry stops changing.
  request.mode = motion::MotionMode::stand;
  for (int i = 0; i < 200; ++i) walk.step(request, 0.01);
  EXPECT_TRUE(walk.velocity().is_zero());
  const auto stopped = walk.odometry();
  walk.step(request, 0.01);
  EXPECT_TRUE(walk.odometry().is_approx(stopped));
}

TEST(Walk, StraightWalkOdometryMatchesDistance) {
  motion::WalkController walk;
  motion::MotionRequest request;
  request.mode = motion::MotionMode::walk;
  request.vx_mm_s = 200;
  for (int i = 0; i < 1000; ++i) walk.step(request, 0.01);  // 10 s, 0.4 s to reach speed
  EXPECT_NEAR(walk.odometry().x(), 200 * 10 - 200 * 0.4 / 2, 1.0);
  EXPECT_NEAR(walk.odometry().y(), 0, 1e-9);
}

TEST(Follower, PausesTurnsAndLoops) {
  behavior::Script script;
  behavior::Waypoint pause;
  pause.kind = behavior::Waypoint::Kind::pause;
  pause.duration_s = 1;
  behavior::Waypoint turn;
  turn.kind = behavior::Waypoint::Kind::turn_to;
  turn.heading = 1.0;
  script.waypoints = {pause, turn};
  behavior::ScriptFollower follower(script);
  const core::RobotPose pose(0, 0, 0);
  EXPECT_EQ(follower.step(pose, 0.0).mode, motion::MotionMode::stand);
  EXPECT_STREQ(follower.state_name(), "pause");
  const auto turning = follower.step(pose, 1.5);
  EXPECT_STREQ(follower.state_name(), "turn_to");
  EXPECT_GT(turning.omega_rad_s, 0);
  EXPECT_EQ(turning.vx_mm_s, 0);
  follower.step(core::RobotPose(0, 0, 1.0), 2.0);
  EXPECT_TRUE(follower.finished());
}

TEST(Events, RobotEnteringAndLeavingAViewAreDetectedOnceEach) {
  sim::EventDetector detector(3);
  auto frame = [](double t, std::set<std::pair<int, int>> robots) {
    return sim::CameraObservation{t, 1, 1, "upper", static_cast<std::uint64_t>(t * 30), std::move(robots), {"L"}};
  };
  for (int i = 0; i < 10; ++i) detector.observe(frame(i / 30.0, {}));
  detector.observe(frame(10 / 30.0, {{2, 1}}));
  detector.observe(frame(11 / 30.0, {}));  // a flicker: not an event
  for (int i = 12; i < 20; ++i) detector.observe(frame(i / 30.0, {{2, 1}}));
  for (int i = 20; i < 30; ++i) detector.observe(frame(i / 30.0, {}));
  const auto& events = detector.events();
  ASSERT_EQ(events.size(), 3u) << events.dump();
  EXPECT_EQ(events[0]["type"], "robot_enters");
  EXPECT_NEAR(events[0]["t"].get<double>(), 12 / 30.0, 1e-3);
  EXPECT_EQ(events[1]["type"], "robot_count_rises");
  EXPECT_EQ(events[2]["type"], "robot_leaves");
  EXPECT_NEAR(events[2]["t"].get<double>(), 20 / 30.0, 1e-3);
}
