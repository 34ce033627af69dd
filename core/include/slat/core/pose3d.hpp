#pragma once
// Typed 3D rigid transforms, the 3D twin of Pose2D: Pose3D<To, From> maps
// coordinates in From to coordinates in To, e.g. the camera extrinsics
// Pose3D<RobotFrame, CameraFrame> = Pose3D<RobotFrame, TorsoFrame> *
// Pose3D<TorsoFrame, HeadFrame> * Pose3D<HeadFrame, CameraFrame>.
// It stores a unit quaternion and a translation as doubles (trivially
// copyable, fit for boards) and uses Eigen for the arithmetic.
#include "slat/core/frames.hpp"
#include "slat/core/point.hpp"
#include "slat/core/pose2d.hpp"

#include <Eigen/Geometry>

#include <cmath>

namespace slat::core {

/// Rotation by angle about the x axis (roll).
inline Eigen::Matrix3d rotation_x(double angle) {
  return Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitX()).toRotationMatrix();
}
/// Rotation by angle about the y axis (pitch): with x forward and z up, a
/// positive pitch tilts x downwards, as the NAO's HeadPitch does.
inline Eigen::Matrix3d rotation_y(double angle) {
  return Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitY()).toRotationMatrix();
}
/// Rotation by angle about the z axis (yaw): positive turns x towards y.
inline Eigen::Matrix3d rotation_z(double angle) {
  return Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}

template <class To, class From>
class Pose3D {
 public:
  /// The identity.
  constexpr Pose3D() = default;
  /// rot must be a rotation matrix; it is stored as a unit quaternion.
  Pose3D(const Eigen::Matrix3d& rot, const Eigen::Vector3d& trans)
      : Pose3D(Eigen::Quaterniond(rot), trans) {}
  Pose3D(const Eigen::Quaterniond& rot, const Eigen::Vector3d& trans) {
    set(rot.normalized(), trans);
  }

  static Pose3D from_translation(double x, double y, double z) {
    return {Eigen::Quaterniond::Identity(), Eigen::Vector3d(x, y, z)};
  }
  static Pose3D from_rotation(const Eigen::Matrix3d& rot) {
    return {rot, Eigen::Vector3d::Zero()};
  }
  /// The linear part of iso must be a rotation (no reflection or scale).
  static Pose3D from_isometry(const Eigen::Isometry3d& iso) {
    return {Eigen::Matrix3d(iso.linear()), Eigen::Vector3d(iso.translation())};
  }
  Eigen::Isometry3d to_isometry() const {
    Eigen::Isometry3d iso = Eigen::Isometry3d::Identity();
    iso.linear() = rotation_matrix();
    iso.translation() = translation();
    return iso;
  }

  Eigen::Quaterniond rotation() const { return {qw_, qx_, qy_, qz_}; }
  Eigen::Matrix3d rotation_matrix() const { return rotation().toRotationMatrix(); }
  Eigen::Vector3d translation() const { return {tx_, ty_, tz_}; }
  /// Where From's origin lies in To.
  Point3<To> position() const { return {tx_, ty_, tz_}; }

  /// A point given in From, expressed in To.
  Point3<To> operator*(const Point3<From>& p) const {
    return Point3<To>(rotate(p.vec()) + translation());
  }
  /// A direction (or displacement) given in From, expressed in To.
  Eigen::Vector3d rotate(const Eigen::Vector3d& direction) const {
    return rotation() * direction;
  }

  template <class Inner>
  Pose3D<To, Inner> operator*(const Pose3D<From, Inner>& inner) const {
    return {rotation() * inner.rotation(), rotate(inner.translation()) + translation()};
  }

  Pose3D<From, To> inverse() const {
    const Eigen::Quaterniond r = rotation().conjugate();
    return {r, -(r * translation())};
  }

  bool is_approx(const Pose3D& other, double tolerance_mm = 1e-6,
                 double tolerance_rad = 1e-9) const {
    return position().is_approx(other.position(), tolerance_mm) &&
           rotation().angularDistance(other.rotation()) <= tolerance_rad;
  }

 private:
  void set(const Eigen::Quaterniond& q, const Eigen::Vector3d& t) {
    // One sign per rotation (w >= 0) so that equal rotations store equally.
    const double s = q.w() < 0.0 ? -1.0 : 1.0;
    qw_ = s * q.w();
    qx_ = s * q.x();
    qy_ = s * q.y();
    qz_ = s * q.z();
    tx_ = t.x();
    ty_ = t.y();
    tz_ = t.z();
  }

  double qw_ = 1.0, qx_ = 0.0, qy_ = 0.0, qz_ = 0.0;
  double tx_ = 0.0, ty_ = 0.0, tz_ = 0.0;
};

/// Interpolates from a (s = 0) to b (s = 1): translation linearly, rotation
/// by slerp (e.g. camera extrinsics at a frame's time between two samples).
template <class To, class From>
Pose3D<To, From> interpolate(const Pose3D<To, From>& a, const Pose3D<To, From>& b, double s) {
  return {a.rotation().slerp(s, b.rotation()),
          a.translation() + s * (b.translation() - a.translation())};
}

/// A ground pose as a 3D pose: the same x, y on z = 0, rotated by theta about z.
template <class To, class From>
Pose3D<To, From> lift(const Pose2D<To, From>& pose) {
  return {rotation_z(pose.theta()), Eigen::Vector3d(pose.x(), pose.y(), 0.0)};
}

/// The ground part of a 3D pose: x, y of the translation and the heading of
/// From's x axis projected onto To's ground plane (meaningless if that axis
/// points straight up or down).
template <class To, class From>
Pose2D<To, From> flatten(const Pose3D<To, From>& pose) {
  const Eigen::Vector3d x_axis = pose.rotate(Eigen::Vector3d::UnitX());
  const Eigen::Vector3d t = pose.translation();
  return {t.x(), t.y(), std::atan2(x_axis.y(), x_axis.x())};
}

}  // namespace slat::core
