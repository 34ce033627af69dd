#include "slat/core/geometry.hpp"

#include <gtest/gtest.h>

#include <type_traits>

namespace slat::core {
namespace {

constexpr double kEps = 1e-9;

TEST(Angle, NormalizesIntoHalfOpenRange) {
  EXPECT_DOUBLE_EQ(normalize_angle(0.0), 0.0);
  EXPECT_DOUBLE_EQ(normalize_angle(kPi), kPi);
  EXPECT_DOUBLE_EQ(normalize_angle(-kPi), kPi);  // -pi folds onto +pi
  EXPECT_NEAR(normalize_angle(3.0 * kPi), kPi, kEps);
  EXPECT_NEAR(normalize_angle(-3.0 * kPi), kPi, kEps);
  EXPECT_NEAR(normalize_angle(2.0 * kPi + 0.5), 0.5, kEps);
  EXPECT_NEAR(normalize_angle(-2.0 * kPi - 0.5), -0.5, kEps);
  EXPECT_NEAR(normalize_angle(1000.0), std::remainder(1000.0, 2.0 * kPi), kEps);
  for (double a = -20.0; a < 20.0; a += 0.37) {
    const double n = normalize_angle(a);
    EXPECT_GT(n, -kPi);
    EXPECT_LE(n, kPi);
    EXPECT_NEAR(std::cos(n), std::cos(a), 1e-12);
    EXPECT_NEAR(std::sin(n), std::sin(a), 1e-12);
  }
}

TEST(Angle, DifferenceTakesTheShortWay) {
  EXPECT_NEAR(angle_difference(deg_to_rad(170.0), deg_to_rad(-170.0)), deg_to_rad(-20.0), kEps);
  EXPECT_NEAR(angle_difference(deg_to_rad(-170.0), deg_to_rad(170.0)), deg_to_rad(20.0), kEps);
  EXPECT_NEAR(rad_to_deg(deg_to_rad(42.0)), 42.0, kEps);
}

TEST(Pose2D, TransformsARobotPointOntoTheField) {
  // Robot at (1000, 500) facing +y: a point 200 mm ahead of it is at (1000, 700).
  const RobotPose robot(1000.0, 500.0, kPi / 2.0);
  const Point2<RobotFrame> ahead(200.0, 0.0);
  const Point2<FieldFrame> on_field = robot * ahead;
  EXPECT_TRUE(on_field.is_approx({1000.0, 700.0}));
  // ... and a point to its left lies towards -x.
  EXPECT_TRUE((robot * Point2<RobotFrame>(0.0, 300.0)).is_approx({700.0, 500.0}));
  // Back again through the inverse.
  const Point2<RobotFrame> back = robot.inverse() * on_field;
  EXPECT_TRUE(back.is_approx(ahead));
}

TEST(Pose2D, FramesAreCheckedAtCompileTime) {
  using FieldFromRobot = Pose2D<FieldFrame, RobotFrame>;
  using RobotFromField = Pose2D<RobotFrame, FieldFrame>;
  static_assert(std::is_same_v<decltype(FieldFromRobot{} * Point2<RobotFrame>{}), Point2<FieldFrame>>);
  static_assert(std::is_same_v<decltype(FieldFromRobot{}.inverse()), RobotFromField>);
  static_assert(std::is_same_v<decltype(FieldFromRobot{} * OdometryDelta{}), FieldFromRobot>);
  static_assert(std::is_same_v<decltype(RobotFromField{} * FieldFromRobot{}), OdometryDelta>);
  // A field point can't go where a robot point is expected, nor the reverse.
  static_assert(!std::is_convertible_v<Point2<FieldFrame>, Point2<RobotFrame>>);
  static_assert(!std::is_invocable_v<std::multiplies<>, FieldFromRobot, Point2<FieldFrame>>);
  static_assert(!std::is_invocable_v<std::multiplies<>, FieldFromRobot, FieldFromRobot>);
  // Fit for shared-memory boards.
  static_assert(std::is_trivially_copyable_v<RobotPose>);
  static_assert(std::is_trivially_copyable_v<Point2<FieldFrame>>);
  static_assert(std::is_trivially_copyable_v<Pose3D<FieldFrame, CameraFrame>>);
  SUCCEED();
}

TEST(Pose2D, ComposesLikeIsometries) {
  const Pose2D<FieldFrame, RobotFrame> a(100.0, -200.0, 0.3);
  const Pose2D<RobotFrame, CameraFrame> b(50.0, 20.0, -1.2);
  const auto ab = a * b;
  const Eigen::Isometry2d expected = a.to_isometry() * b.to_isometry();
  EXPECT_TRUE(ab.is_approx(Pose2D<FieldFrame, CameraFrame>::from_isometry(expected)));
  const Point2<CameraFrame> p(300.0, 40.0);
  EXPECT_TRUE((ab * p).is_approx(a * (b * p)));
  EXPECT_TRUE((a * a.inverse()).is_approx(Pose2D<FieldFrame, FieldFrame>()));
  EXPECT_TRUE((a.inverse() * a).is_approx(Pose2D<RobotFrame, RobotFrame>()));
  EXPECT_TRUE(a.inverse().inverse().is_approx(a));
}

TEST(Pose2D, NormalizesHeadingOnEveryConstruction) {
  const RobotPose p(0.0, 0.0, 3.0 * kPi / 2.0);
  EXPECT_NEAR(p.theta(), -kPi / 2.0, kEps);
  const OdometryDelta turn(0.0, 0.0, 3.0);
  const RobotPose q = p * turn * turn;
  EXPECT_GT(q.theta(), -kPi);
  EXPECT_LE(q.theta(), kPi);
  EXPECT_NEAR(q.theta(), normalize_angle(-kPi / 2.0 + 6.0), kEps);
}

TEST(Pose2D, IsometryRoundTrip) {
  const RobotPose p(-1234.5, 678.9, -2.5);
  const RobotPose q = RobotPose::from_isometry(p.to_isometry());
  EXPECT_TRUE(q.is_approx(p));
  EXPECT_NEAR(p.to_isometry().linear().determinant(), 1.0, kEps);
}

TEST(Pose2D, OdometryDeltaLeadsFromOnePoseToTheNext) {
  const RobotPose then(1000.0, 0.0, kPi / 2.0);
  const RobotPose now(900.0, 400.0, kPi);
  const OdometryDelta delta = relative_pose(then, now);
  // Robot frame: it moved 400 forward, 100 to the left, and turned left.
  EXPECT_TRUE(delta.is_approx(OdometryDelta(400.0, 100.0, kPi / 2.0)));
  EXPECT_TRUE((then * delta).is_approx(now));
}

TEST(Pose2D, InterpolatesAlongTheShorterArc) {
  const RobotPose a(0.0, 0.0, deg_to_rad(170.0));
  const RobotPose b(1000.0, -500.0, deg_to_rad(-170.0));
  EXPECT_TRUE(interpolate(a, b, 0.0).is_approx(a));
  EXPECT_TRUE(interpolate(a, b, 1.0).is_approx(b));
  const RobotPose mid = interpolate(a, b, 0.5);
  EXPECT_TRUE(mid.position().is_approx({500.0, -250.0}));
  EXPECT_NEAR(mid.theta(), kPi, kEps);  // through 180 deg, not through 0
}

TEST(Point2, Arithmetic) {
  const Point2<FieldFrame> a(3000.0, 4000.0);
  EXPECT_DOUBLE_EQ(a.norm(), 5000.0);
  EXPECT_DOUBLE_EQ(distance(a, Point2<FieldFrame>(0.0, 0.0)), 5000.0);
  EXPECT_EQ(a + Eigen::Vector2d(1.0, 2.0), Point2<FieldFrame>(3001.0, 4002.0));
  EXPECT_TRUE((a - Point2<FieldFrame>(1000.0, 1000.0)).isApprox(Eigen::Vector2d(2000.0, 3000.0)));
  EXPECT_NEAR(Point2<RobotFrame>(0.0, 1.0).angle(), kPi / 2.0, kEps);
}

TEST(Segment2, DistanceAndClosestPoint) {
  const Segment2<FieldFrame> s{{0.0, 0.0}, {1000.0, 0.0}};
  EXPECT_DOUBLE_EQ(s.distance_to({500.0, 30.0}), 30.0);
  EXPECT_DOUBLE_EQ(s.distance_to({-30.0, 40.0}), 50.0);  // beyond an end
  EXPECT_TRUE(s.closest_point({1200.0, -5.0}).is_approx({1000.0, 0.0}));
  EXPECT_DOUBLE_EQ(s.length(), 1000.0);
}

TEST(Rotation, AxesAndSigns) {
  // Positive pitch tilts x (forward) down; positive yaw turns x to y (left).
  EXPECT_TRUE((rotation_y(kPi / 2.0) * Eigen::Vector3d::UnitX()).isApprox(-Eigen::Vector3d::UnitZ()));
  EXPECT_TRUE((rotation_z(kPi / 2.0) * Eigen::Vector3d::UnitX()).isApprox(Eigen::Vector3d::UnitY()));
  EXPECT_TRUE((rotation_x(kPi / 2.0) * Eigen::Vector3d::UnitY()).isApprox(Eigen::Vector3d::UnitZ()));
}

TEST(Pose3D, CameraChainProjectsOntoTheField) {
  // A camera 500 mm above the ground, pitched down 45 deg: its optical axis
  // meets the ground 500 mm ahead of the robot.
  const Pose3D<RobotFrame, TorsoFrame> torso = Pose3D<RobotFrame, TorsoFrame>::from_translation(0, 0, 400);
  const Pose3D<TorsoFrame, HeadFrame> neck(rotation_y(kPi / 4.0), Eigen::Vector3d(0, 0, 100));
  const Pose3D<HeadFrame, CameraFrame> mount;
  const Pose3D<RobotFrame, CameraFrame> camera = torso * neck * mount;
  const double d = 500.0 * std::sqrt(2.0);
  const Point3<RobotFrame> hit = camera * Point3<CameraFrame>(d, 0.0, 0.0);
  EXPECT_TRUE(hit.is_approx({500.0, 0.0, 0.0}, 1e-9));

  // Put the robot on the field at (1000, 1000) facing -x.
  const RobotPose robot(1000.0, 1000.0, kPi);
  const Pose3D<FieldFrame, CameraFrame> on_field = lift(robot) * camera;
  EXPECT_TRUE((on_field * Point3<CameraFrame>(d, 0.0, 0.0)).is_approx({500.0, 1000.0, 0.0}, 1e-9));
  EXPECT_TRUE(flatten(on_field).is_approx(Pose2D<FieldFrame, CameraFrame>(1000.0, 1000.0, kPi)));
  static_assert(std::is_same_v<decltype(on_field.inverse()), Pose3D<CameraFrame, FieldFrame>>);
}

TEST(Pose3D, InverseIsometryAndInterpolation) {
  const Eigen::Matrix3d r = rotation_z(0.7) * rotation_y(-0.2) * rotation_x(0.1);
  const Pose3D<TorsoFrame, CameraFrame> p(r, Eigen::Vector3d(50.0, -10.0, 60.0));
  EXPECT_TRUE((p * p.inverse()).is_approx(Pose3D<TorsoFrame, TorsoFrame>()));
  const Point3<CameraFrame> x(1.0, 2.0, 3.0);
  EXPECT_TRUE((p.inverse() * (p * x)).is_approx(x));
  EXPECT_TRUE((p * x).vec().isApprox(p.to_isometry() * x.vec()));
  using TorsoFromCamera = Pose3D<TorsoFrame, CameraFrame>;
  EXPECT_TRUE(TorsoFromCamera::from_isometry(p.to_isometry()).is_approx(p));

  const TorsoFromCamera a(rotation_y(0.2), Eigen::Vector3d(0.0, 0.0, 0.0));
  const TorsoFromCamera b(rotation_y(0.6), Eigen::Vector3d(100.0, 0.0, 0.0));
  const auto mid = interpolate(a, b, 0.5);
  EXPECT_TRUE(mid.is_approx(TorsoFromCamera(rotation_y(0.4), Eigen::Vector3d(50.0, 0.0, 0.0))));
}

TEST(Pose3D, LiftAndFlattenRoundTrip) {
  const RobotPose robot(-300.0, 250.0, -2.0);
  EXPECT_TRUE(flatten(lift(robot)).is_approx(robot));
  const Point2<FieldFrame> p(10.0, 20.0);
  EXPECT_EQ(flatten(lift(p, 5.0)), p);
}

}  // namespace
}  // namespace slat::core
