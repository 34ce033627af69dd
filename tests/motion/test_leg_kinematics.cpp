// NAO v6 leg kinematics: the inverse kinematics reproduces what the forward
// kinematics says, over the legs' whole range, and never leaves the limits.
#include <gtest/gtest.h>

#include <random>

#include "slat/motion/leg_kinematics.hpp"

using namespace slat::motion;

namespace {

double uniform(std::mt19937_64& rng, const JointRange& r) {
  return std::uniform_real_distribution<double>(r.min, r.max)(rng);
}

LegJoints random_leg(std::mt19937_64& rng, Side side, double shared_yaw_pitch) {
  const LegLimits l = LegLimits::of(side);
  return {shared_yaw_pitch, uniform(rng, l.hip_roll), uniform(rng, l.hip_pitch),
          uniform(rng, l.knee_pitch), uniform(rng, l.ankle_pitch), uniform(rng, l.ankle_roll)};
}

bool within(const LegJoints& j, Side side) {
  const LegLimits l = LegLimits::of(side);
  return l.hip_yaw_pitch.contains(j.hip_yaw_pitch) && l.hip_roll.contains(j.hip_roll) &&
         l.hip_pitch.contains(j.hip_pitch) && l.knee_pitch.contains(j.knee_pitch) &&
         l.ankle_pitch.contains(j.ankle_pitch) && l.ankle_roll.contains(j.ankle_roll);
}

double rotation_error(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle();
}

}  // namespace

TEST(LegKinematics, StraightLegsHangBelowTheHips) {
  const LegDimensions d;
  const auto left = sole_in_torso(Side::left, {}, d);
  const auto right = sole_in_torso(Side::right, {}, d);
  EXPECT_NEAR(left.translation().y(), 50.0, 1e-9);
  EXPECT_NEAR(right.translation().y(), -50.0, 1e-9);
  EXPECT_NEAR(left.translation().z(), -(85.0 + 100.0 + 102.9 + 45.19), 1e-9);
  EXPECT_NEAR(left.translation().x(), 0.0, 1e-9);
}

TEST(LegKinematics, PositiveHipYawPitchTurnsBothFeetOutwards) {
  LegJoints j;
  j.hip_yaw_pitch = -0.4;  // NAO: negative LHipYawPitch spreads the toes
  const auto left = sole_in_torso(Side::left, j);
  const auto right = sole_in_torso(Side::right, j);
  const double left_yaw = std::atan2(left.linear()(1, 0), left.linear()(0, 0));
  const double right_yaw = std::atan2(right.linear()(1, 0), right.linear()(0, 0));
  EXPECT_NEAR(left_yaw, -right_yaw, 1e-9);  // mirrored
  EXPECT_GT(std::abs(left_yaw), 0.1);
}

TEST(LegKinematics, InverseMatchesForwardWithinATenthOfAMillimetreOverTheRange) {
  std::mt19937_64 rng(8);
  const LegDimensions d;
  const JointRange shared = LegLimits::of(Side::left).hip_yaw_pitch;
  int checked = 0;
  double worst_mm = 0, worst_rad = 0;
  for (int i = 0; i < 20000; ++i) {
    const double yaw_pitch = uniform(rng, shared);
    const LegJoints left = random_leg(rng, Side::left, yaw_pitch);
    const LegJoints right = random_leg(rng, Side::right, yaw_pitch);
    const auto left_target = sole_in_torso(Side::left, left, d);
    const auto right_target = sole_in_torso(Side::right, right, d);
    const LegsSolution s = solve_legs(left_target, right_target, d);
    ASSERT_TRUE(within(s.left, Side::left)) << i;
    ASSERT_TRUE(within(s.right, Side::right)) << i;
    const auto left_got = sole_in_torso(Side::left, s.left, d);
    const auto right_got = sole_in_torso(Side::right, s.right, d);
    const double mm = std::max((left_got.translation() - left_target.translation()).norm(),
                               (right_got.translation() - right_target.translation()).norm());
    const double rad =
        std::max(rotation_error(left_got, left_target), rotation_error(right_got, right_target));
    worst_mm = std::max(worst_mm, mm);
    worst_rad = std::max(worst_rad, rad);
    ASSERT_LT(mm, 0.1) << "sample " << i;
    ASSERT_LT(rad, 1e-3) << "sample " << i;
    ++checked;
  }
  EXPECT_EQ(checked, 20000);
  RecordProperty("worst_mm", std::to_string(worst_mm));
  std::printf("worst IK error: %.2e mm, %.2e rad\n", worst_mm, worst_rad);
}

TEST(LegKinematics, UnreachableTargetsGiveJointsWithinLimits) {
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> coordinate(-400, 400);
  std::uniform_real_distribution<double> angle(-3, 3);
  for (int i = 0; i < 5000; ++i) {
    auto target = [&] {
      Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
      t.linear() = (Eigen::AngleAxisd(angle(rng), Eigen::Vector3d::UnitZ()) *
                    Eigen::AngleAxisd(angle(rng), Eigen::Vector3d::UnitY()) *
                    Eigen::AngleAxisd(angle(rng), Eigen::Vector3d::UnitX()))
                       .toRotationMatrix();
      t.translation() = Eigen::Vector3d(coordinate(rng), coordinate(rng), coordinate(rng));
      return t;
    };
    const LegsSolution s = solve_legs(target(), target());
    ASSERT_TRUE(within(s.left, Side::left)) << i;
    ASSERT_TRUE(within(s.right, Side::right)) << i;
    EXPECT_EQ(s.left.hip_yaw_pitch, s.right.hip_yaw_pitch);
  }
}

TEST(LegKinematics, WalkingPosesAreSolvedExactly) {
  // Flat soles under the hips at walking heights, one foot ahead.
  for (double x : {-60.0, 0.0, 60.0}) {
    Eigen::Isometry3d left = Eigen::Isometry3d::Identity();
    left.translation() = Eigen::Vector3d(x, 50, -310);
    Eigen::Isometry3d right = Eigen::Isometry3d::Identity();
    right.translation() = Eigen::Vector3d(-x, -50, -300);
    const LegsSolution s = solve_legs(left, right);
    EXPECT_TRUE(s.exact) << x;
  }
}

TEST(Joints, NamesRoundTripInLolaOrder) {
  EXPECT_EQ(kJointNames.size(), kJointCount);
  for (std::size_t i = 0; i < kJointCount; ++i) {
    EXPECT_EQ(index(*joint_from_name(kJointNames[i])), i);
  }
  EXPECT_EQ(*joint_from_name("RHipYawPitch"), Joint::LHipYawPitch);
  EXPECT_FALSE(joint_from_name("Tail"));
  EXPECT_EQ(index(Joint::RHand), 24u);
  EXPECT_EQ(index(Joint::RHipRoll), 13u);
}
