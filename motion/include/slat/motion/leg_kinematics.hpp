#pragma once
// NAO v6 leg kinematics: where a sole is in the torso frame for given leg
// joints (forward), and the joints that put both soles where the walk wants
// them (inverse). Torso frame as in the NAO documentation: origin at the
// torso's reference point, x forward, y left, z up; the sole frame sits on the
// ground under the ankle, axes parallel to the foot.
//
// The chain of the left leg (the right one mirrors y and the signs of the
// yaw-pitch axis):
//   Trans(0, +hip_offset_y, -hip_offset_z) * R(axis (0, 1, 1)/sqrt2, -HipYawPitch)
//   * Rx(HipRoll) * Ry(HipPitch) * Trans(0, 0, -thigh) * Ry(KneePitch)
//   * Trans(0, 0, -tibia) * Ry(AnklePitch) * Rx(AnkleRoll) * Trans(0, 0, -foot_height)
// HipYawPitch is one motor for both legs (LHipYawPitch = RHipYawPitch), so the
// two soles have only 11 degrees of freedom together: the inverse kinematics
// solves each leg, takes one shared HipYawPitch, and solves both legs again
// with it (exact when the targets came from a coupled pose, and otherwise
// exact in position and sole tilt, with the yaw what the shared joint allows).
#include <Eigen/Geometry>

#include "slat/motion/joints.hpp"

namespace slat::motion {

/// NAO v6 leg link lengths (mm), from the NAO documentation ("Links").
struct LegDimensions {
  double hip_offset_y = 50.0;
  double hip_offset_z = 85.0;
  double thigh = 100.0;
  double tibia = 102.9;
  double foot_height = 45.19;
  /// The sole's outline about the point under the ankle (for support polygons).
  double foot_front = 110.0;  // toe ahead of the ankle
  double foot_back = 50.0;    // heel behind it
  double foot_inner = 35.0;   // towards the other foot
  double foot_outer = 45.0;
};

enum class Side { left, right };

/// The six joints of one leg (HipYawPitch is the shared one).
struct LegJoints {
  double hip_yaw_pitch = 0;
  double hip_roll = 0;
  double hip_pitch = 0;
  double knee_pitch = 0;
  double ankle_pitch = 0;
  double ankle_roll = 0;
};

/// The sole's pose in the torso frame.
Eigen::Isometry3d sole_in_torso(Side side, const LegJoints& joints, const LegDimensions& dims = {});

/// The joint ranges of one leg (NAO v6).
struct LegLimits {
  JointRange hip_yaw_pitch, hip_roll, hip_pitch, knee_pitch, ankle_pitch, ankle_roll;
  static LegLimits of(Side side);
};

struct LegsSolution {
  LegJoints left;
  LegJoints right;
  /// False when a target was out of reach or a joint had to be clamped to its
  /// limit (the joints are then the nearest the legs can do, within limits).
  /// True means both soles are within 0.1 mm and 0.3 deg of their targets
  /// (exact for coupled targets; with unequal yaws the shared joint tilts
  /// them a little); their yaws
  /// only as far as the shared HipYawPitch allows.
  bool exact = true;
  bool clamped = false;          // a joint was held at its limit
  double position_error_mm = 0;  // the worse sole's, after clamping
  double tilt_error_rad = 0;
};

/// Joints for both soles' target poses in the torso frame. The shared
/// HipYawPitch is the mean of what each leg alone would need, unless given.
/// Every returned joint is within its limit.
LegsSolution solve_legs(const Eigen::Isometry3d& left_sole, const Eigen::Isometry3d& right_sole,
                        const LegDimensions& dims = {});

/// Which of the two knee solutions: bent forward (KneePitch >= 0), or the
/// mirror with the knee a little past straight (KneePitch <= 0).
enum class KneeBranch { bent, overstretched };

/// One leg for a given HipYawPitch: position exact when reachable, the
/// sole's tilt as close as the chain allows. Not clamped.
LegJoints solve_leg_with_yaw_pitch(Side side, const Eigen::Isometry3d& sole, double hip_yaw_pitch,
                                   const LegDimensions& dims = {},
                                   KneeBranch branch = KneeBranch::bent);
/// The HipYawPitch that one leg alone needs to reach the sole exactly.
double hip_yaw_pitch_for(Side side, const Eigen::Isometry3d& sole, const LegDimensions& dims = {});

/// Leg joints into / out of a whole-body joint array (LoLA order).
void set_leg(JointArray& joints, Side side, const LegJoints& leg);
LegJoints leg_of(const JointArray& joints, Side side);

}  // namespace slat::motion
