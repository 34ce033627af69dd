#pragma once
// The first form of the walk: it executes a requested velocity within a
// NAO's speed and acceleration limits and integrates the odometry of what it
// executed. (The pendulum-planned omnidirectional walk with leg inverse
// kinematics replaces the inside of step() later; its interface stays.)
#include "slat/core/pose2d.hpp"
#include "slat/motion/board.hpp"
#include "slat/motion/request.hpp"

namespace slat::motion {

struct WalkLimits {
  double max_vx_mm_s = 250;        // forward
  double max_vx_back_mm_s = 150;   // backward
  double max_vy_mm_s = 120;        // the walk's widest side steps (LipmWalk: 30 mm per 0.25 s)
  double max_omega_rad_s = 1.0472;  // 60 deg/s
  double accel_x_mm_s2 = 500;
  double accel_y_mm_s2 = 200;      // faster reversals of a side walk outrun the landing correction
  double accel_omega_rad_s2 = 3.0;
};

/// The body's motion that goes with a walk: torso bob and sway at the step
/// frequency (what moves the cameras while walking).
struct BodyParams {
  double torso_height_mm = 335;
  double step_frequency_hz = 2.0;
  double bob_mm = 4;          // torso height change over a step
  double sway_roll_rad = 0.03;
  double lean_pitch_rad_per_m_s = 0.1;  // leans into forward speed
  double head_speed_rad_s = 3.0;
};

struct WalkVelocity {
  double vx_mm_s = 0;
  double vy_mm_s = 0;
  double omega_rad_s = 0;
  bool is_zero() const { return vx_mm_s == 0 && vy_mm_s == 0 && omega_rad_s == 0; }
};

/// Clamps a requested velocity to the limits.
WalkVelocity clamp_to_limits(const WalkVelocity& requested, const WalkLimits& limits);

class WalkController {
 public:
  explicit WalkController(WalkLimits limits = {}, BodyParams body = {});

  /// Advances by dt seconds towards the request; returns the executed velocity.
  WalkVelocity step(const MotionRequest& request, double dt_s);
  /// What step() integrated so far (odometry frame = robot frame at start).
  const core::Pose2D<core::OdometryFrame, core::RobotFrame>& odometry() const { return odometry_; }
  /// Continues from an odometry value (a restarted motion takes over its board).
  void reset_odometry(const core::Pose2D<core::OdometryFrame, core::RobotFrame>& odometry) {
    odometry_ = odometry;
  }
  const WalkVelocity& velocity() const { return velocity_; }
  bool walking() const { return !velocity_.is_zero(); }

  /// Head and torso for the current instant (after step()).
  void fill_body(const MotionRequest& request, double time_s, MotionSample& sample);

 private:
  WalkLimits limits_;
  BodyParams body_;
  WalkVelocity velocity_;
  core::Pose2D<core::OdometryFrame, core::RobotFrame> odometry_;
  double step_phase_ = 0;  // rad, advances at the step frequency while walking
  double head_yaw_ = 0;
  double head_pitch_ = 0;
  double last_time_s_ = 0;
};

}  // namespace slat::motion
