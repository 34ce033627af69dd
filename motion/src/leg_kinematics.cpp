#include "slat/motion/leg_kinematics.hpp"

#include <algorithm>
#include <cmath>

#include "slat/core/angle.hpp"
#include "slat/core/pose3d.hpp"

namespace slat::motion {

namespace {

using core::rotation_x;
using core::rotation_y;
using core::rotation_z;
using Eigen::Isometry3d;
using Eigen::Vector3d;

constexpr double kQuarterPi = core::kPi / 4;

double sign_of(Side side) { return side == Side::left ? 1.0 : -1.0; }

Isometry3d translation(double x, double y, double z) {
  Isometry3d t = Isometry3d::Identity();
  t.translation() = Vector3d(x, y, z);
  return t;
}

Isometry3d rotation(const Eigen::Matrix3d& r) {
  Isometry3d t = Isometry3d::Identity();
  t.linear() = r;
  return t;
}

/// atan2(x, z): the angle of a vector in the x-z plane that a rotation about
/// y by b increases by b.
double xz_angle(const Vector3d& v) { return std::atan2(v.x(), v.z()); }

/// The ankle relative to the hip joint's centre, for a sole target.
Isometry3d ankle_from_hip(Side side, const Isometry3d& sole, const LegDimensions& d) {
  const Isometry3d ankle = sole * translation(0, 0, d.foot_height);
  return translation(0, -sign_of(side) * d.hip_offset_y, d.hip_offset_z) * ankle;
}

/// Knee angle for a hip-ankle distance (clamped to what the leg reaches).
double knee_for_distance(double distance, const LegDimensions& d, bool& reachable) {
  const double l1 = d.thigh, l2 = d.tibia;
  const double c = (distance * distance - l1 * l1 - l2 * l2) / (2 * l1 * l2);
  reachable = c <= 1.0 && c >= -1.0;
  return std::acos(std::clamp(c, -1.0, 1.0));
}

JointRange leg_range(Side side, Joint left, Joint right) {
  return kNaoV6Limits[index(side == Side::left ? left : right)];
}

}  // namespace

LegLimits LegLimits::of(Side side) {
  return {kNaoV6Limits[index(Joint::LHipYawPitch)],
          leg_range(side, Joint::LHipRoll, Joint::RHipRoll),
          leg_range(side, Joint::LHipPitch, Joint::RHipPitch),
          leg_range(side, Joint::LKneePitch, Joint::RKneePitch),
          leg_range(side, Joint::LAnklePitch, Joint::RAnklePitch),
          leg_range(side, Joint::LAnkleRoll, Joint::RAnkleRoll)};
}

Isometry3d sole_in_torso(Side side, const LegJoints& j, const LegDimensions& d) {
  const double s = sign_of(side);
  return translation(0, s * d.hip_offset_y, -d.hip_offset_z) *
         rotation(rotation_x(-kQuarterPi * s) * rotation_z(-j.hip_yaw_pitch * s) *
                  rotation_x(kQuarterPi * s) * rotation_x(j.hip_roll) * rotation_y(j.hip_pitch)) *
         translation(0, 0, -d.thigh) * rotation(rotation_y(j.knee_pitch)) *
         translation(0, 0, -d.tibia) *
         rotation(rotation_y(j.ankle_pitch) * rotation_x(j.ankle_roll)) *
         translation(0, 0, -d.foot_height);
}

double hip_yaw_pitch_for(Side side, const Isometry3d& sole, const LegDimensions& d) {
  const double s = sign_of(side);
  const Isometry3d t = ankle_from_hip(side, sole, d);
  // The hip in the ankle frame depends only on knee and ankle joints.
  const Vector3d hip = t.inverse() * Vector3d::Zero();
  bool reachable = true;
  const double knee = knee_for_distance(hip.norm(), d, reachable);
  const double ankle_roll = std::atan2(hip.y(), hip.z());
  const Vector3d v = rotation_x(ankle_roll) * hip;
  const Vector3d w(-d.thigh * std::sin(knee), 0, d.tibia + d.thigh * std::cos(knee));
  const double ankle_pitch = xz_angle(w) - xz_angle(v);
  // What is left is Rz(-HipYawPitch * s) * Rx(HipRoll + pi/4 * s) * Ry(HipPitch).
  const Eigen::Matrix3d q = rotation_x(kQuarterPi * s) * t.linear() * rotation_x(-ankle_roll) *
                            rotation_y(-(knee + ankle_pitch));
  const double alpha = std::atan2(-q(0, 1), q(1, 1));
  // The other branch (cos of the roll negative) differs by pi; the joint's
  // range is narrower than pi, so at most one of them lies within it.
  const JointRange range = kNaoV6Limits[index(Joint::LHipYawPitch)];
  const double first = core::normalize_angle(-alpha * s);
  const double second = core::normalize_angle(first + core::kPi);
  if (range.contains(first) || !range.contains(second)) return first;
  return second;
}

namespace {

/// One of the (up to) four solutions of the five joints below HipYawPitch:
/// knee bent or overstretched, thigh below the hip (the usual) or raised above it.
LegJoints solve_branch(Side side, const Isometry3d& sole, double hip_yaw_pitch,
                       const LegDimensions& d, bool overstretched, bool thigh_raised) {
  const double s = sign_of(side);
  // Undo the yaw-pitch joint: what remains is
  //   Rx(HipRoll + pi/4 s) Ry(HipPitch) Tz(-thigh) Ry(Knee) Tz(-tibia) Ry(AnklePitch) Rx(AnkleRoll).
  const Isometry3d t = rotation(rotation_z(hip_yaw_pitch * s) * rotation_x(kQuarterPi * s)) *
                       ankle_from_hip(side, sole, d);
  const Vector3d p = t.translation();
  LegJoints j;
  j.hip_yaw_pitch = hip_yaw_pitch;
  bool reachable = true;
  j.knee_pitch = knee_for_distance(p.norm(), d, reachable);
  if (overstretched) j.knee_pitch = -j.knee_pitch;
  const Vector3d u(-d.tibia * std::sin(j.knee_pitch), 0,
                   -d.thigh - d.tibia * std::cos(j.knee_pitch));
  // After the roll, the ankle lies in the x-z plane at height -rho (or +rho).
  const double rho = std::hypot(p.y(), p.z());
  const double roll = thigh_raised ? std::atan2(-p.y(), p.z()) : std::atan2(p.y(), -p.z());
  j.hip_roll = core::normalize_angle(roll - kQuarterPi * s);
  j.hip_pitch =
      core::normalize_angle(std::atan2(p.x(), thigh_raised ? rho : -rho) - xz_angle(u));
  const Eigen::Matrix3d m =
      (rotation_x(roll) * rotation_y(j.hip_pitch + j.knee_pitch)).transpose() * t.linear();
  j.ankle_roll = std::atan2(-m(1, 2), m(1, 1));
  j.ankle_pitch = core::normalize_angle(std::atan2(-m(2, 0), m(0, 0)));
  return j;
}

}  // namespace

LegJoints solve_leg_with_yaw_pitch(Side side, const Isometry3d& sole, double hip_yaw_pitch,
                                   const LegDimensions& d, KneeBranch branch) {
  return solve_branch(side, sole, hip_yaw_pitch, d, branch == KneeBranch::overstretched, false);
}

namespace {

bool clamp_leg(LegJoints& j, Side side) {
  const LegLimits l = LegLimits::of(side);
  const LegJoints before = j;
  j.hip_yaw_pitch = l.hip_yaw_pitch.clamp(j.hip_yaw_pitch);
  j.hip_roll = l.hip_roll.clamp(j.hip_roll);
  j.hip_pitch = l.hip_pitch.clamp(j.hip_pitch);
  j.knee_pitch = l.knee_pitch.clamp(j.knee_pitch);
  j.ankle_pitch = l.ankle_pitch.clamp(j.ankle_pitch);
  j.ankle_roll = l.ankle_roll.clamp(j.ankle_roll);
  return before.hip_roll == j.hip_roll && before.hip_pitch == j.hip_pitch &&
         before.knee_pitch == j.knee_pitch && before.ankle_pitch == j.ankle_pitch &&
         before.ankle_roll == j.ankle_roll && before.hip_yaw_pitch == j.hip_yaw_pitch;
}

/// How far the solution's sole is from the target: position, and tilt (its
/// yaw is what the shared HipYawPitch allows).
void add_errors(Side side, const LegJoints& j, const Isometry3d& target, const LegDimensions& d,
                LegsSolution& out) {
  const Isometry3d got = sole_in_torso(side, j, d);
  out.position_error_mm =
      std::max(out.position_error_mm, (got.translation() - target.translation()).norm());
  out.tilt_error_rad = std::max(
      out.tilt_error_rad,
      std::acos(std::clamp(got.linear().col(2).dot(target.linear().col(2)), -1.0, 1.0)));
}

/// The usual solution (knee bent, thigh below the hip) if it is within the
/// limits, else the first other solution that is, else the usual one clamped.
LegJoints solve_within_limits(Side side, const Isometry3d& sole, double hip_yaw_pitch,
                              const LegDimensions& d, bool& free) {
  LegJoints usual = solve_branch(side, sole, hip_yaw_pitch, d, false, false);
  free = clamp_leg(usual, side);
  if (free) return usual;
  for (const auto& [overstretched, raised] : {std::pair{true, false}, {false, true}, {true, true}}) {
    LegJoints other = solve_branch(side, sole, hip_yaw_pitch, d, overstretched, raised);
    if (clamp_leg(other, side)) {
      free = true;
      return other;
    }
  }
  return usual;
}

}  // namespace

LegsSolution solve_legs(const Isometry3d& left_sole, const Isometry3d& right_sole,
                        const LegDimensions& d) {
  const double shared = kNaoV6Limits[index(Joint::LHipYawPitch)].clamp(
      0.5 * (hip_yaw_pitch_for(Side::left, left_sole, d) +
             hip_yaw_pitch_for(Side::right, right_sole, d)));
  LegsSolution out;
  bool left_free = true, right_free = true;
  out.left = solve_within_limits(Side::left, left_sole, shared, d, left_free);
  out.right = solve_within_limits(Side::right, right_sole, shared, d, right_free);
  out.clamped = !left_free || !right_free;
  add_errors(Side::left, out.left, left_sole, d, out);
  add_errors(Side::right, out.right, right_sole, d, out);
  out.exact = !out.clamped && out.position_error_mm < 0.1 && out.tilt_error_rad < 5e-3;
  return out;
}

void set_leg(JointArray& joints, Side side, const LegJoints& leg) {
  const bool left = side == Side::left;
  joints[index(Joint::LHipYawPitch)] = leg.hip_yaw_pitch;
  joints[index(left ? Joint::LHipRoll : Joint::RHipRoll)] = leg.hip_roll;
  joints[index(left ? Joint::LHipPitch : Joint::RHipPitch)] = leg.hip_pitch;
  joints[index(left ? Joint::LKneePitch : Joint::RKneePitch)] = leg.knee_pitch;
  joints[index(left ? Joint::LAnklePitch : Joint::RAnklePitch)] = leg.ankle_pitch;
  joints[index(left ? Joint::LAnkleRoll : Joint::RAnkleRoll)] = leg.ankle_roll;
}

LegJoints leg_of(const JointArray& joints, Side side) {
  const bool left = side == Side::left;
  return {joints[index(Joint::LHipYawPitch)],
          joints[index(left ? Joint::LHipRoll : Joint::RHipRoll)],
          joints[index(left ? Joint::LHipPitch : Joint::RHipPitch)],
          joints[index(left ? Joint::LKneePitch : Joint::RKneePitch)],
          joints[index(left ? Joint::LAnklePitch : Joint::RAnklePitch)],
          joints[index(left ? Joint::LAnkleRoll : Joint::RAnkleRoll)]};
}

}  // namespace slat::motion
