#pragma once
// Walking to a field pose around obstacles: far from the target the robot
// turns towards where it goes and walks forwards (a NAO walks fastest
// forwards); near it, it walks omnidirectionally and turns to the target's
// heading. Obstacles (robots) within avoid_radius_mm of the way bend the
// walking direction away from them (a repulsive field, as most SPL teams'
// path planners do before they build a graph).
#include <span>

#include "slat/core/point.hpp"
#include "slat/core/pose2d.hpp"
#include "slat/motion/request.hpp"

namespace slat::behavior {

struct WalkToParams {
  double max_speed_mm_s = 220;
  double max_omega_rad_s = 1.0;
  double turn_gain = 2.0;           // omega per rad of heading error
  double omni_within_mm = 500;      // nearer than this: omnidirectional, final heading
  double walk_while_turning_rad = 0.6;  // beyond this heading error, turn first
  double slow_down_mm = 400;        // speed ramps down over this distance
  double arrive_mm = 60;            // arrived within this distance
  double arrive_rad = 0.12;         // and this heading error
  double avoid_radius_mm = 550;     // obstacle centres nearer than this bend the way
  double avoid_gain = 1.5;          // how hard (1: as strong as the pull of the target)
};

/// Whether pose is at target within the params' tolerances.
bool arrived(const core::RobotPose& pose, const core::RobotPose& target, const WalkToParams& params);

/// The walk request from pose towards target; stand once arrived.
motion::MotionRequest walk_to(const core::RobotPose& pose, const core::RobotPose& target,
                              std::span<const core::Point2<core::FieldFrame>> obstacles,
                              const WalkToParams& params);

}  // namespace slat::behavior
