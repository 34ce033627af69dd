#pragma once
// Typed 2D rigid transforms. Pose2D<To, From> maps coordinates given in From
// to coordinates in To; equivalently it is the pose of From's origin and axes
// expressed in To. So the robot's pose on the field is
// Pose2D<FieldFrame, RobotFrame>, and frames must chain at compile time:
//   Pose2D<A, B> * Pose2D<B, C> -> Pose2D<A, C>
//   Pose2D<A, B> * Point2<B>    -> Point2<A>
//   Pose2D<A, B>::inverse()     -> Pose2D<B, A>
// It stores x, y, theta as doubles (trivially copyable, fit for boards).
#include "slat/core/angle.hpp"
#include "slat/core/frames.hpp"
#include "slat/core/point.hpp"

#include <Eigen/Geometry>

#include <cmath>

namespace slat::core {

template <class To, class From>
class Pose2D {
 public:
  /// The identity.
  constexpr Pose2D() = default;
  /// Translation in mm (From's origin in To) and rotation in rad; theta is
  /// normalised to (-pi, pi].
  Pose2D(double x, double y, double theta) : x_(x), y_(y), theta_(normalize_angle(theta)) {}
  Pose2D(const Point2<To>& position, double theta) : Pose2D(position.x, position.y, theta) {}

  /// The rotation part of iso must be a rotation (no reflection or scale).
  static Pose2D from_isometry(const Eigen::Isometry2d& iso) {
    const auto& t = iso.translation();
    return {t.x(), t.y(), std::atan2(iso.linear()(1, 0), iso.linear()(0, 0))};
  }
  Eigen::Isometry2d to_isometry() const {
    Eigen::Isometry2d iso = Eigen::Isometry2d::Identity();
    iso.linear() = rotation().toRotationMatrix();
    iso.translation() = translation();
    return iso;
  }

  double x() const { return x_; }
  double y() const { return y_; }
  double theta() const { return theta_; }
  /// Where From's origin lies in To.
  Point2<To> position() const { return {x_, y_}; }
  Eigen::Vector2d translation() const { return {x_, y_}; }
  Eigen::Rotation2Dd rotation() const { return Eigen::Rotation2Dd(theta_); }

  /// A point given in From, expressed in To.
  Point2<To> operator*(const Point2<From>& p) const {
    return Point2<To>(rotate(p.vec()) + translation());
  }
  /// A direction (or displacement) given in From, expressed in To.
  Eigen::Vector2d rotate(const Eigen::Vector2d& direction) const {
    return rotation() * direction;
  }

  template <class Inner>
  Pose2D<To, Inner> operator*(const Pose2D<From, Inner>& inner) const {
    const Eigen::Vector2d t = rotate(inner.translation()) + translation();
    return {t.x(), t.y(), theta_ + inner.theta()};
  }

  Pose2D<From, To> inverse() const {
    const Eigen::Vector2d t = -(rotation().inverse() * translation());
    return {t.x(), t.y(), -theta_};
  }

  bool is_approx(const Pose2D& other, double tolerance_mm = 1e-6,
                 double tolerance_rad = 1e-9) const {
    return position().is_approx(other.position(), tolerance_mm) &&
           std::abs(angle_difference(theta_, other.theta_)) <= tolerance_rad;
  }
  friend constexpr bool operator==(const Pose2D&, const Pose2D&) = default;

 private:
  double x_ = 0.0;
  double y_ = 0.0;
  double theta_ = 0.0;
};

/// The robot's pose on the field.
using RobotPose = Pose2D<FieldFrame, RobotFrame>;
/// Motion of the robot between two instants: the pose of the robot frame now
/// in the robot frame then. Apply as `pose_now = pose_then * delta`.
using OdometryDelta = Pose2D<RobotFrame, RobotFrame>;

/// The pose of b in a's frame, `a.inverse() * b`; for two robot poses this is
/// the odometry delta that leads from a to b.
template <class To, class From>
Pose2D<From, From> relative_pose(const Pose2D<To, From>& a, const Pose2D<To, From>& b) {
  return a.inverse() * b;
}

/// Interpolates from a (s = 0) to b (s = 1): translation linearly, heading
/// along the shorter arc, which is what a robot moving between two stamped
/// poses does for small steps. s outside [0, 1] extrapolates.
template <class To, class From>
Pose2D<To, From> interpolate(const Pose2D<To, From>& a, const Pose2D<To, From>& b, double s) {
  const Eigen::Vector2d t = a.translation() + s * (b.translation() - a.translation());
  return {t.x(), t.y(), a.theta() + s * angle_difference(b.theta(), a.theta())};
}

}  // namespace slat::core
