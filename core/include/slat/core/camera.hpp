#pragma once
// The pinhole camera model shared by the simulator (what to draw where) and
// perception (where a pixel lies on the ground).
//
// Pixel coordinates: u to the right, v down; (0, 0) is the centre of the
// top-left pixel, so pixel column i covers u in [i - 0.5, i + 0.5] and the
// image spans [-0.5, width - 0.5] x [-0.5, height - 0.5]. The camera frame is
// CameraFrame (x along the optical axis, y left, z up), so
//   u = cx - fx * y / x,   v = cy - fy * z / x.
// Lenses are treated as distortion-free (the NAO v6 cameras are close to it).
#include "slat/core/frames.hpp"
#include "slat/core/point.hpp"
#include "slat/core/pose3d.hpp"

#include <Eigen/Core>

#include <optional>

namespace slat::core {

struct CameraIntrinsics {
  int width = 640;
  int height = 480;
  double fx = 0.0;  ///< focal length in pixels along u
  double fy = 0.0;  ///< along v
  double cx = 0.0;  ///< principal point
  double cy = 0.0;

  /// A camera whose full image spans the given fields of view (radians),
  /// with the principal point at the image centre ((width - 1) / 2, ...).
  static CameraIntrinsics from_fov(int width, int height, double hfov_rad, double vfov_rad);

  /// The same camera at another resolution (focal lengths and principal
  /// point scaled; the field of view stays).
  CameraIntrinsics scaled(int new_width, int new_height) const;

  double hfov() const;
  double vfov() const;

  /// Whether a pixel position lies inside the image (see the convention above).
  bool contains(const Eigen::Vector2d& pixel) const {
    return pixel.x() >= -0.5 && pixel.y() >= -0.5 && pixel.x() <= width - 0.5 &&
           pixel.y() <= height - 0.5;
  }

  /// The pixel of a point in the camera frame, or nullopt if it is not in
  /// front of the camera (x <= 0). The pixel may lie outside the image.
  std::optional<Eigen::Vector2d> project(const Point3<CameraFrame>& p) const;
  /// The direction through pixel (u, v) in the camera frame, scaled so that
  /// its x is 1 (not normalised: x = 1 puts a point at depth 1 mm).
  Eigen::Vector3d ray(double u, double v) const;
};

/// A straight line a*u + b*v + c = 0 in the image with (a, b) a unit vector.
struct ImageLine {
  double a = 0.0;
  double b = 1.0;
  double c = 0.0;

  /// Signed distance in pixels; for a horizon negative means below (ground).
  double signed_distance(double u, double v) const { return a * u + b * v + c; }
  /// The line's v at column u, or nullopt if the line is vertical.
  std::optional<double> v_at(double u) const;
};

/// A ray in the robot frame; direction is a unit vector.
struct RobotRay {
  Point3<RobotFrame> origin;
  Eigen::Vector3d direction;
};

class CameraModel {
 public:
  CameraModel() = default;
  /// extrinsics: the camera's pose in the robot's ground frame (maps camera
  /// coordinates to robot coordinates).
  CameraModel(const CameraIntrinsics& intrinsics, const Pose3D<RobotFrame, CameraFrame>& extrinsics);

  const CameraIntrinsics& intrinsics() const { return intrinsics_; }
  const Pose3D<RobotFrame, CameraFrame>& extrinsics() const { return extrinsics_; }
  int width() const { return intrinsics_.width; }
  int height() const { return intrinsics_.height; }

  /// The pixel of a point, or nullopt if it is behind the camera (or on its
  /// plane). The pixel may lie outside the image: check intrinsics().contains.
  std::optional<Eigen::Vector2d> project(const Point3<RobotFrame>& p) const;

  /// The ray from the optical centre through pixel (u, v).
  RobotRay pixel_to_ray(double u, double v) const;

  /// Where the ray through pixel (u, v) meets the ground (z = 0), or nullopt
  /// if it does not (at or above the horizon, or the camera is not above the
  /// ground).
  std::optional<Point2<RobotFrame>> pixel_to_ground(double u, double v) const;
  /// The pixel of a ground point; nullopt if it is behind the camera.
  std::optional<Eigen::Vector2d> ground_to_pixel(const Point2<RobotFrame>& p) const;

  /// The horizon: the image of the ground plane's line at infinity, oriented
  /// so that signed_distance < 0 below it (towards the ground). nullopt if the
  /// camera looks straight up or down (then there is no horizon line in the
  /// image plane).
  std::optional<ImageLine> horizon() const;
  /// The horizon's v at the left (u = -0.5) and right (u = width - 0.5) image
  /// borders, if it is not vertical; they may lie outside the image.
  std::optional<std::pair<Eigen::Vector2d, Eigen::Vector2d>> horizon_endpoints() const;

  /// Whether the ray through (u, v) points below the horizon (at the ground).
  bool is_below_horizon(double u, double v) const;
  /// Whether the whole row v lies below the horizon (every pixel of it looks
  /// at the ground); rows above the first such row need no ground scanning.
  bool is_row_below_horizon(double v) const;
  /// Whether any pixel of row v lies below the horizon.
  bool row_touches_ground(double v) const;

 private:
  /// z component (robot frame) of the unnormalised ray through (u, v).
  double ray_z(double u, double v) const;

  CameraIntrinsics intrinsics_{};
  Pose3D<RobotFrame, CameraFrame> extrinsics_{};
};

}  // namespace slat::core
