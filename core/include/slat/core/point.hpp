#pragma once
// Points tagged with their frame. They store plain doubles so that they stay
// trivially copyable (boards hold them directly; Eigen types are not
// trivially copyable) and convert to Eigen for any arithmetic beyond this.
#include <Eigen/Core>

#include <cmath>

namespace slat::core {

/// A 2D point in millimetres in Frame.
template <class Frame>
struct Point2 {
  double x = 0.0;
  double y = 0.0;

  constexpr Point2() = default;
  constexpr Point2(double px, double py) : x(px), y(py) {}
  explicit Point2(const Eigen::Vector2d& v) : x(v.x()), y(v.y()) {}

  Eigen::Vector2d vec() const { return {x, y}; }
  /// Distance from the frame's origin.
  double norm() const { return std::hypot(x, y); }
  /// Bearing from the frame's origin, in (-pi, pi].
  double angle() const { return std::atan2(y, x); }

  bool is_approx(const Point2& other, double tolerance_mm = 1e-6) const {
    return std::abs(x - other.x) <= tolerance_mm && std::abs(y - other.y) <= tolerance_mm;
  }
  friend constexpr bool operator==(const Point2&, const Point2&) = default;

  // A displacement has no frame of its own; it is the caller's job to express
  // it in Frame (Pose2D::rotate does that for a direction in another frame).
  friend Point2 operator+(const Point2& p, const Eigen::Vector2d& d) {
    return {p.x + d.x(), p.y + d.y()};
  }
  friend Point2 operator-(const Point2& p, const Eigen::Vector2d& d) {
    return {p.x - d.x(), p.y - d.y()};
  }
  friend Eigen::Vector2d operator-(const Point2& a, const Point2& b) {
    return {a.x - b.x, a.y - b.y};
  }
};

/// A 3D point in millimetres in Frame.
template <class Frame>
struct Point3 {
  double x = 0.0;
  double y = 0.0;
  double z = 0.0;

  constexpr Point3() = default;
  constexpr Point3(double px, double py, double pz) : x(px), y(py), z(pz) {}
  explicit Point3(const Eigen::Vector3d& v) : x(v.x()), y(v.y()), z(v.z()) {}

  Eigen::Vector3d vec() const { return {x, y, z}; }
  double norm() const { return vec().norm(); }

  bool is_approx(const Point3& other, double tolerance_mm = 1e-6) const {
    return (vec() - other.vec()).cwiseAbs().maxCoeff() <= tolerance_mm;
  }
  friend constexpr bool operator==(const Point3&, const Point3&) = default;

  friend Point3 operator+(const Point3& p, const Eigen::Vector3d& d) {
    return Point3(p.vec() + d);
  }
  friend Point3 operator-(const Point3& p, const Eigen::Vector3d& d) {
    return Point3(p.vec() - d);
  }
  friend Eigen::Vector3d operator-(const Point3& a, const Point3& b) { return a.vec() - b.vec(); }
};

template <class Frame>
double distance(const Point2<Frame>& a, const Point2<Frame>& b) {
  return (a - b).norm();
}

template <class Frame>
double distance(const Point3<Frame>& a, const Point3<Frame>& b) {
  return (a - b).norm();
}

/// The point on the ground (z = 0) below or above p.
template <class Frame>
constexpr Point2<Frame> flatten(const Point3<Frame>& p) {
  return {p.x, p.y};
}

/// p lifted into 3D at height z (the ground by default).
template <class Frame>
constexpr Point3<Frame> lift(const Point2<Frame>& p, double z = 0.0) {
  return {p.x, p.y, z};
}

}  // namespace slat::core
