#pragma once
// Scenarios (config/scenarios/*.yaml): who is on the field, who runs the slat
// stack and who follows a script, how the ball moves, and how walking errs.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "slat/behavior/script.hpp"
#include "slat/core/field.hpp"
#include "slat/core/pose2d.hpp"
#include "slat/sim/game_controller.hpp"

namespace slat::sim {

inline constexpr int kMaxRobotsPerTeam = 7;

/// How a stack-run robot's true motion differs from what motion executed,
/// so that odometry alone drifts like a real NAO's.
struct ErrorModel {
  // Defaults: on the three-robot run they give 320 to 450 mm odometry-only
  // position RMSE per minute, the thesis's range (320 to 640 mm).
  double scale_forward = 0.06;    // true forward distance = commanded * (1 + this)
  double scale_lateral = 0.10;
  double scale_turn = -0.04;      // true turn = commanded * (1 + this)
  double drift_rad_per_m = 0.05;  // heading drift per metre walked (one-sided feet)
  double noise_translation = 0.04;  // per-tick noise, fraction of the step
  double noise_rotation = 0.05;     // per-tick noise, fraction of the turn step
  double slip_on_turn = 0.08;       // random slip, fraction of the turn step
  // The camera's true orientation differs from what the joints and the IMU
  // report (the walk's sway, joint play): while the robot walks, roll and
  // pitch of the torso and the head's yaw each err by a slowly changing
  // (first-order Gauss-Markov) angle, about a pixel of tilt and 0.3 degrees
  // of yaw; standing, the sway settles (the error decays to none, so that a
  // still robot's view is still and its estimate not pulled by one error).
  // Without them the sim's kinematics are exact and its detections too
  // precise for a filter whose noise is set for a NAO: the estimates' NEES
  // fell below its lower bound (default game, seed 7: within the two-sided
  // bounds 76-90 % of the frames; 94-100 % with these, 90-97 % at twice
  // them, where the filter is overconfident).
  double camera_tilt_sigma_rad = 0.002;
  double camera_yaw_sigma_rad = 0.005;
  double camera_error_correlation_s = 0.3;
};

/// A referee carries the robot: at at_s it stands at pose (field frame),
/// without its odometry knowing (a penalty, a robot moved for a free kick).
struct Teleport {
  double at_s = 0;
  core::RobotPose pose;
};

// ErrorModel is declared above; every robot carries its own copy.
struct ScenarioRobot {
  int team = 1;
  int player = 1;
  core::RobotPose start;
  bool stack = false;  // true: the slat processes run it; false: the sim walks its script
  bool plays_game = false;  // stack robots: behavior plays the game (`control: game`), no script
  behavior::Script script;
  ErrorModel error;    // the scenario's, with this robot's own `error_model` keys on top
  std::vector<Teleport> teleports;  // in time order
};

struct BallKick {
  double at_s = 0;
  Eigen::Vector2d velocity_mm_s = Eigen::Vector2d::Zero();
};

struct BallScript {
  core::Point2<core::FieldFrame> start{0, 0};
  Eigen::Vector2d velocity_mm_s = Eigen::Vector2d::Zero();
  double friction_mm_s2 = 300;  // rolling deceleration on carpet
  std::vector<BallKick> kicks;
  // Stack robots touch it: a kick's swing sends it off, a walking body pushes it.
  double kick_speed_mm_s = 1800;  // the ball's speed after a kick (about 5 m on carpet)
  double body_radius_mm = 90;     // feet and shins, about the robot's centre
};

struct Scenario {
  std::string name;
  std::filesystem::path file;
  double duration_s = 60;
  std::uint64_t seed = 1;
  double camera_rate_hz = 30;
  bool lower_camera = false;  // render the lower camera too
  ErrorModel error;
  BallScript ball;
  GameScript game;  // the sim's GameController (disabled without `game:`)
  std::vector<ScenarioRobot> robots;

  std::vector<const ScenarioRobot*> stack_robots() const;
};

/// Reads and checks a scenario file; bad files throw core::ConfigError with
/// file, line and key (unknown keys included).
Scenario load_scenario(const std::filesystem::path& file, const core::FieldModel& field);

}  // namespace slat::sim
