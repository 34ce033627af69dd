#include "slat/behavior/walk_to.hpp"

#include <algorithm>
#include <cmath>

#include "slat/core/angle.hpp"

namespace slat::behavior {

namespace {

/// The walking direction in the field frame: towards the target, bent away
/// from the obstacles that lie between (not those behind the robot or the target).
Eigen::Vector2d way_around(const Eigen::Vector2d& from, const Eigen::Vector2d& to,
                           std::span<const core::Point2<core::FieldFrame>> obstacles, const WalkToParams& p) {
  const Eigen::Vector2d to_target = to - from;
  const double distance = to_target.norm();
  Eigen::Vector2d direction = to_target / distance;
  Eigen::Vector2d push = Eigen::Vector2d::Zero();
  for (const auto& o : obstacles) {
    const Eigen::Vector2d at(o.x, o.y);
    const Eigen::Vector2d away = from - at;
    const double d = away.norm();
    if (d >= p.avoid_radius_mm || d < 1e-6) continue;
    const double ahead = (at - from).dot(direction);
    if (ahead < -100 || ahead > distance) continue;  // behind the robot, or beyond the target
    // Push sideways as well as away, so that the robot goes around rather
    // than stopping in front of a robot that stands on its way.
    Eigen::Vector2d side(-direction.y(), direction.x());
    if (side.dot(away) < 0) side = -side;
    const double strength = p.avoid_gain * (1 - d / p.avoid_radius_mm);
    push += strength * (0.5 * away / d + side);
  }
  const Eigen::Vector2d bent = direction + push;
  return bent.norm() > 1e-6 ? Eigen::Vector2d(bent.normalized()) : direction;
}

}  // namespace

bool arrived(const core::RobotPose& pose, const core::RobotPose& target, const WalkToParams& p) {
  return (target.position() - pose.position()).norm() < p.arrive_mm &&
         std::abs(core::angle_difference(target.theta(), pose.theta())) < p.arrive_rad;
}

motion::MotionRequest walk_to(const core::RobotPose& pose, const core::RobotPose& target,
                              std::span<const core::Point2<core::FieldFrame>> obstacles,
                              const WalkToParams& p) {
  motion::MotionRequest r;
  const Eigen::Vector2d from(pose.x(), pose.y());
  const Eigen::Vector2d to(target.x(), target.y());
  const double distance = (to - from).norm();
  const bool near = distance < p.omni_within_mm;
  if (arrived(pose, target, p)) return r;  // stand
  r.mode = motion::MotionMode::walk;
  const double speed = p.max_speed_mm_s * std::clamp(distance / p.slow_down_mm, 0.15, 1.0);
  if (distance < p.arrive_mm) {
    r.omega_rad_s = std::clamp(p.turn_gain * core::angle_difference(target.theta(), pose.theta()),
                               -p.max_omega_rad_s, p.max_omega_rad_s);
    return r;
  }
  const Eigen::Vector2d way = way_around(from, to, obstacles, p);
  const double way_heading = std::atan2(way.y(), way.x());
  const double heading = near ? target.theta() : way_heading;
  const double heading_error = core::angle_difference(heading, pose.theta());
  r.omega_rad_s = std::clamp(p.turn_gain * heading_error, -p.max_omega_rad_s, p.max_omega_rad_s);
  if (!near && std::abs(heading_error) > p.walk_while_turning_rad) return r;  // turn first
  // The way in the robot's own frame.
  const double c = std::cos(pose.theta()), s = std::sin(pose.theta());
  r.vx_mm_s = speed * (c * way.x() + s * way.y());
  r.vy_mm_s = speed * (-s * way.x() + c * way.y());
  return r;
}

}  // namespace slat::behavior
