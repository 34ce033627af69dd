#include "slat/core/camera.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace slat::core {

CameraIntrinsics CameraIntrinsics::from_fov(int width, int height, double hfov_rad,
                                            double vfov_rad) {
  if (width <= 0 || height <= 0) {
    throw std::invalid_argument("CameraIntrinsics::from_fov: image size " + std::to_string(width) +
                                "x" + std::to_string(height) + " is not positive");
  }
  if (!(hfov_rad > 0.0 && hfov_rad < 3.1) || !(vfov_rad > 0.0 && vfov_rad < 3.1)) {
    throw std::invalid_argument("CameraIntrinsics::from_fov: field of view must be in (0, pi)");
  }
  CameraIntrinsics k;
  k.width = width;
  k.height = height;
  k.fx = (width / 2.0) / std::tan(hfov_rad / 2.0);
  k.fy = (height / 2.0) / std::tan(vfov_rad / 2.0);
  k.cx = (width - 1) / 2.0;
  k.cy = (height - 1) / 2.0;
  return k;
}

CameraIntrinsics CameraIntrinsics::scaled(int new_width, int new_height) const {
  const double sx = static_cast<double>(new_width) / width;
  const double sy = static_cast<double>(new_height) / height;
  CameraIntrinsics k = *this;
  k.width = new_width;
  k.height = new_height;
  k.fx = fx * sx;
  k.fy = fy * sy;
  // Scale the image edges, not the pixel centres: the edge -0.5 stays -0.5.
  k.cx = (cx + 0.5) * sx - 0.5;
  k.cy = (cy + 0.5) * sy - 0.5;
  return k;
}

double CameraIntrinsics::hfov() const {
  return std::atan((cx + 0.5) / fx) + std::atan((width - 0.5 - cx) / fx);
}
double CameraIntrinsics::vfov() const {
  return std::atan((cy + 0.5) / fy) + std::atan((height - 0.5 - cy) / fy);
}

std::optional<Eigen::Vector2d> CameraIntrinsics::project(const Point3<CameraFrame>& p) const {
  if (!(p.x > 0.0)) return std::nullopt;
  return Eigen::Vector2d(cx - fx * p.y / p.x, cy - fy * p.z / p.x);
}

Eigen::Vector3d CameraIntrinsics::ray(double u, double v) const {
  return {1.0, (cx - u) / fx, (cy - v) / fy};
}

std::optional<double> ImageLine::v_at(double u) const {
  if (std::abs(b) < 1e-12) return std::nullopt;
  return -(a * u + c) / b;
}

CameraModel::CameraModel(const CameraIntrinsics& intrinsics,
                         const Pose3D<RobotFrame, CameraFrame>& extrinsics)
    : intrinsics_(intrinsics), extrinsics_(extrinsics) {}

std::optional<Eigen::Vector2d> CameraModel::project(const Point3<RobotFrame>& p) const {
  return intrinsics_.project(extrinsics_.inverse() * p);
}

RobotRay CameraModel::pixel_to_ray(double u, double v) const {
  return {extrinsics_.position(), extrinsics_.rotate(intrinsics_.ray(u, v)).normalized()};
}

std::optional<Point2<RobotFrame>> CameraModel::pixel_to_ground(double u, double v) const {
  const Eigen::Vector3d d = extrinsics_.rotate(intrinsics_.ray(u, v));
  const Eigen::Vector3d o = extrinsics_.translation();
  if (!(o.z() > 0.0) || !(d.z() < 0.0)) return std::nullopt;
  const double s = -o.z() / d.z();
  return Point2<RobotFrame>(o.x() + s * d.x(), o.y() + s * d.y());
}

std::optional<Eigen::Vector2d> CameraModel::ground_to_pixel(const Point2<RobotFrame>& p) const {
  return project(lift(p));
}

double CameraModel::ray_z(double u, double v) const {
  return extrinsics_.rotate(intrinsics_.ray(u, v)).z();
}

std::optional<ImageLine> CameraModel::horizon() const {
  // z of the ray through (u, v) is linear in u and v: A u + B v + C.
  const Eigen::Matrix3d r = extrinsics_.rotation_matrix();
  const double a = -r(2, 1) / intrinsics_.fx;
  const double b = -r(2, 2) / intrinsics_.fy;
  const double c = r(2, 0) + r(2, 1) * intrinsics_.cx / intrinsics_.fx +
                   r(2, 2) * intrinsics_.cy / intrinsics_.fy;
  const double n = std::hypot(a, b);
  // The optical axis is (nearly) vertical: the horizon is at infinity.
  if (n < 1e-9 * std::abs(c) || n == 0.0) return std::nullopt;
  return ImageLine{a / n, b / n, c / n};
}

std::optional<std::pair<Eigen::Vector2d, Eigen::Vector2d>> CameraModel::horizon_endpoints() const {
  const auto h = horizon();
  if (!h) return std::nullopt;
  const double u0 = -0.5;
  const double u1 = intrinsics_.width - 0.5;
  const auto v0 = h->v_at(u0);
  const auto v1 = h->v_at(u1);
  if (!v0 || !v1) return std::nullopt;
  return std::pair{Eigen::Vector2d(u0, *v0), Eigen::Vector2d(u1, *v1)};
}

bool CameraModel::is_below_horizon(double u, double v) const { return ray_z(u, v) < 0.0; }

bool CameraModel::is_row_below_horizon(double v) const {
  // Linear in u: both ends below means the whole row is.
  return ray_z(-0.5, v) < 0.0 && ray_z(intrinsics_.width - 0.5, v) < 0.0;
}

bool CameraModel::row_touches_ground(double v) const {
  return ray_z(-0.5, v) < 0.0 || ray_z(intrinsics_.width - 0.5, v) < 0.0;
}

}  // namespace slat::core
