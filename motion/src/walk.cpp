#include "slat/motion/walk.hpp"

#include <algorithm>
#include <cmath>

#include "slat/core/angle.hpp"
#include "approach.hpp"

namespace slat::motion {

namespace {

using internal::approach;

}  // namespace

WalkVelocity clamp_to_limits(const WalkVelocity& requested, const WalkLimits& limits) {
  return {std::clamp(requested.vx_mm_s, -limits.max_vx_back_mm_s, limits.max_vx_mm_s),
          std::clamp(requested.vy_mm_s, -limits.max_vy_mm_s, limits.max_vy_mm_s),
          std::clamp(requested.omega_rad_s, -limits.max_omega_rad_s, limits.max_omega_rad_s)};
}

WalkController::WalkController(WalkLimits limits, BodyParams body)
    : limits_(limits), body_(body) {}

WalkVelocity WalkController::step(const MotionRequest& request, double dt_s) {
  WalkVelocity target;
  if (request.mode == MotionMode::walk) {
    target = clamp_to_limits({request.vx_mm_s, request.vy_mm_s, request.omega_rad_s}, limits_);
  }
  velocity_.vx_mm_s = approach(velocity_.vx_mm_s, target.vx_mm_s, limits_.accel_x_mm_s2 * dt_s);
  velocity_.vy_mm_s = approach(velocity_.vy_mm_s, target.vy_mm_s, limits_.accel_y_mm_s2 * dt_s);
  velocity_.omega_rad_s =
      approach(velocity_.omega_rad_s, target.omega_rad_s, limits_.accel_omega_rad_s2 * dt_s);
  // Integrate along the arc's midpoint heading: exact enough at 100 Hz.
  const double dtheta = velocity_.omega_rad_s * dt_s;
  const double c = std::cos(dtheta / 2);
  const double s = std::sin(dtheta / 2);
  const double dx = (velocity_.vx_mm_s * c - velocity_.vy_mm_s * s) * dt_s;
  const double dy = (velocity_.vx_mm_s * s + velocity_.vy_mm_s * c) * dt_s;
  odometry_ = odometry_ * core::OdometryDelta(dx, dy, dtheta);
  if (walking()) step_phase_ += 2 * core::kPi * body_.step_frequency_hz * dt_s;
  return velocity_;
}

void WalkController::fill_body(const MotionRequest& request, double time_s, MotionSample& sample) {
  const double dt = std::max(0.0, time_s - last_time_s_);
  last_time_s_ = time_s;
  double yaw_target = request.head_yaw;
  if (request.head_mode == HeadMode::scan && request.scan_period_s > 0) {
    yaw_target += request.scan_amplitude * std::sin(2 * core::kPi * time_s / request.scan_period_s);
  }
  const double max_head = body_.head_speed_rad_s * dt;
  head_yaw_ = approach(head_yaw_, yaw_target, max_head);
  head_pitch_ = approach(head_pitch_, request.head_pitch, max_head);

  const double bob = walking() ? body_.bob_mm * 0.5 * (1 - std::cos(2 * step_phase_)) : 0.0;
  sample.odometry = odometry_;
  sample.head_yaw = head_yaw_;
  sample.head_pitch = head_pitch_;
  sample.torso_height_mm = body_.torso_height_mm - bob;
  sample.torso_roll = walking() ? body_.sway_roll_rad * std::sin(step_phase_) : 0.0;
  sample.torso_pitch = body_.lean_pitch_rad_per_m_s * velocity_.vx_mm_s * 1e-3;
}

}  // namespace slat::motion
