#pragma once
// Scripted motion: the waypoints a robot follows in a scenario (go to a pose,
// pause, turn on the spot). The same follower walks the sim's scripted robots
// and the robots whose behavior runs the scripted role.
#include <optional>
#include <vector>

#include "slat/core/config.hpp"
#include "slat/core/pose2d.hpp"
#include "slat/motion/request.hpp"

namespace slat::behavior {

struct Waypoint {
  enum class Kind { go_to, pause, turn_to };
  Kind kind = Kind::pause;
  core::Point2<core::FieldFrame> position;  // go_to
  std::optional<double> heading;            // go_to: final heading (rad); turn_to: heading
  double speed_mm_s = 200;                  // go_to
  double duration_s = 0;                    // pause
  bool omni = false;  // go_to: keep the heading and walk sideways/backwards as needed
};

struct HeadScript {
  motion::HeadMode mode = motion::HeadMode::fixed;
  double yaw = 0;    // rad
  double pitch = 0;  // rad
  double scan_amplitude = 0;
  double scan_period_s = 4;
};

struct Script {
  std::vector<Waypoint> waypoints;
  bool loop = false;
  HeadScript head;
};

/// Reads a script: `script:` is a sequence of `{go_to: [x, y] or [x, y, heading_deg],
/// speed: mm/s, omni: bool}`, `{pause: s}`, `{turn_to: heading_deg}`;
/// `loop` and `head: {mode: fixed|scan, yaw_deg, pitch_deg, amplitude_deg,
/// period_s}` are optional siblings read by parse_head / the caller.
Script parse_script(const core::ConfigNode& robot);

struct FollowerParams {
  double arrive_mm = 40;         // a go_to is reached within this distance
  double arrive_rad = 0.05;      // a heading within this angle
  double turn_gain = 2.0;        // omega per rad of heading error
  double slow_down_mm = 300;     // speed ramps down over this distance
  double walk_while_turning_rad = 0.5;  // beyond this heading error, turn first
};

/// Follows a script from the pose it is given (truth in the sim, belief on a robot).
class ScriptFollower {
 public:
  explicit ScriptFollower(Script script, FollowerParams params = {});

  /// The walk request for now. Time is in seconds (pauses count on it).
  motion::MotionRequest step(const core::RobotPose& pose, double time_s);

  bool finished() const { return index_ >= script_.waypoints.size(); }
  std::size_t index() const { return index_; }
  const char* state_name() const;
  /// The pose the current waypoint leads to (the pose itself when pausing).
  core::RobotPose target(const core::RobotPose& pose) const;

 private:
  motion::MotionRequest walk_towards(const Waypoint& w, const core::RobotPose& pose);
  motion::MotionRequest turn_towards(double heading, const core::RobotPose& pose) const;
  void advance(double time_s);
  motion::MotionRequest with_head(motion::MotionRequest r) const;

  Script script_;
  FollowerParams params_;
  std::size_t index_ = 0;
  std::optional<double> pause_started_s_;
};

}  // namespace slat::behavior
