#pragma once
// The omnidirectional walk: footsteps planned with a linear inverted pendulum
// (LIPM), joint targets from the leg inverse kinematics, odometry from the
// executed steps.
//
// Every step lasts step_duration_s. During a step the centre of mass (CoM)
// moves as a pendulum of height com_height_mm over the support foot (the ZMP
// stays at the support foot's centre):  c'' = (c - p) g / z.  At the start of
// each step the walk plans where the swing foot lands with Kajita's modified
// foot placement (Introduction to Humanoid Robotics, 4.2.5): the landing spot
// that brings the CoM closest to the periodic gait (the "walk primitive") of
// the commanded step, weighing position and velocity errors. The commanded
// step comes from the velocity (vx, vy, omega) after the speed and
// acceleration limits of WalkLimits.
//
// The robot frame is the torso's ground point: the CoM's projection with the
// mean heading of the two feet. The odometry is that pose in the odometry
// frame (the robot frame when the walk started), so it is integrated from the
// executed steps. A start shifts the weight first: in double support, with
// the ZMP under the foot that will swing, until the CoM moves towards the
// support foot at the gait's speed. A stop ends with the feet side by side and the CoM moved
// back between them over a double-support phase.
#include <Eigen/Core>

#include "slat/core/pose2d.hpp"
#include "slat/motion/joints.hpp"
#include "slat/motion/leg_kinematics.hpp"
#include "slat/motion/walk.hpp"

namespace slat::motion {

struct WalkParams {
  double step_duration_s = 0.25;
  double com_height_mm = 260;     // pendulum height above the ground
  double torso_height_mm = 315;   // torso origin above the ground while walking
  double foot_separation_mm = 100;  // between the two soles' centres, standing
  double step_height_mm = 20;     // swing foot lift
  double max_step_forward_mm = 70;
  double max_step_backward_mm = 45;
  double min_foot_separation_mm = 70;  // the trailing foot of a side step, never closer
  double max_step_side_mm = 75;   // the leading foot's reach beyond the separation (with the correction)
  double max_step_turn_rad = 0.35;
  double max_placement_correction_mm = 80;  // of the pendulum's landing correction
  double position_weight = 10;    // Kajita's a and b
  double velocity_weight = 1;
  double stop_duration_s = 0.4;   // double support that brings the CoM back
  double lean_pitch_rad_per_m_s = 0.1;  // torso leans into forward speed
  double sway_roll_rad = 0.03;    // the torso's roll at the CoM's widest sway (compliance)
};

/// A foot on the ground (or its landing spot), in the odometry frame.
struct Footprint {
  Eigen::Vector2d position = Eigen::Vector2d::Zero();  // the sole's centre under the ankle
  double yaw = 0;
};

/// The walk's pendulum and feet at one instant, in the odometry frame.
struct WalkInstant {
  Eigen::Vector2d com = Eigen::Vector2d::Zero();
  Eigen::Vector2d com_velocity = Eigen::Vector2d::Zero();
  Eigen::Vector2d zmp = Eigen::Vector2d::Zero();
  Footprint left, right;
  double left_lift_mm = 0, right_lift_mm = 0;
  bool double_support = true;
  Side support = Side::left;  // in single support
};

class LipmWalk {
 public:
  explicit LipmWalk(WalkParams params = {}, WalkLimits limits = {}, LegDimensions dims = {});

  /// Advances by dt seconds towards the requested velocity (zero: stop).
  void step(const WalkVelocity& requested, double dt_s);

  /// Where the robot is, integrated from the executed steps.
  core::Pose2D<core::OdometryFrame, core::RobotFrame> odometry() const;
  void reset_odometry(const core::Pose2D<core::OdometryFrame, core::RobotFrame>& odometry);
  /// The robot's velocity over the last step() (its frame then), what moved the body.
  const WalkVelocity& executed() const { return executed_; }
  /// The velocity the steps are planned for (after limits).
  const WalkVelocity& commanded() const { return velocity_.velocity(); }
  bool walking() const { return mode_ != Mode::standing; }
  std::uint64_t steps_taken() const { return steps_; }

  const WalkInstant& instant() const { return now_; }
  /// The leg joints of this instant (LoLA order, legs only; others zero).
  const JointArray& joints() const { return joints_; }
  /// False if the last IK could not reach the soles exactly (then clamped).
  bool legs_exact() const { return legs_.exact; }
  const LegsSolution& legs() const { return legs_; }
  double torso_height_mm() const { return params_.torso_height_mm; }
  double torso_pitch() const { return torso_pitch_; }
  /// The torso's modelled sway (what an IMU would see), rad.
  double torso_roll() const;
  const WalkParams& params() const { return params_; }

  /// The torso's pose in the odometry frame (from the CoM and the feet).
  core::Pose2D<core::OdometryFrame, core::RobotFrame> torso_pose() const;

 private:
  enum class Mode { standing, starting, walking, stopping };

  void start_step();
  void update_instant();
  void solve_joints();
  Footprint plan_landing(const Footprint& support, Side swing, const Eigen::Vector2d& com_end,
                         const Eigen::Vector2d& vel_end, bool stop) const;

  WalkParams params_;
  LegDimensions dims_;
  WalkController velocity_;  // the speed and acceleration limits
  double tc_ = 0;           // sqrt(z / g), s

  Mode mode_ = Mode::standing;
  double t_ = 0;            // time into the current step (or start, or stop)
  double start_duration_s_ = 0;
  double swing_begin_s_ = 0;  // the first step's swing starts late
  Side support_ = Side::right;
  Footprint left_, right_;
  Footprint swing_start_, swing_target_;
  Eigen::Vector2d com0_ = Eigen::Vector2d::Zero(), vel0_ = Eigen::Vector2d::Zero();  // at step start
  Eigen::Vector2d stop_from_ = Eigen::Vector2d::Zero();
  WalkInstant now_;
  JointArray joints_{};
  LegsSolution legs_;
  bool wants_to_walk_ = false;
  double torso_pitch_ = 0;
  WalkVelocity executed_;
  std::uint64_t steps_ = 0;
  core::Pose2D<core::OdometryFrame, core::OdometryFrame> odometry_offset_;
};

}  // namespace slat::motion
