#pragma once
// The steps of field-feature detection on robot-relative ground points (mm),
// exposed for tests and tools; detect_field_features chains them.
#include "slat/core/camera.hpp"
#include "slat/core/yuyv.hpp"
#include "slat/perception/detection/params.hpp"
#include "slat/perception/representations.hpp"

#include <Eigen/Core>

#include <cstdint>
#include <optional>
#include <span>
#include <utility>
#include <vector>

namespace slat::perception::detection {

/// A straight line segment fitted to ground points: point + t * direction for
/// t in [t0, t1] (direction a unit vector).
struct FittedLine {
  Eigen::Vector2d point = Eigen::Vector2d::Zero();
  Eigen::Vector2d direction = Eigen::Vector2d::UnitX();
  double t0 = 0.0;
  double t1 = 0.0;
  std::vector<std::uint16_t> inliers;  // indices into the points

  Eigen::Vector2d a() const { return point + t0 * direction; }
  Eigen::Vector2d b() const { return point + t1 * direction; }
  double length() const { return t1 - t0; }
  /// Unsigned distance of q from the infinite line.
  double distance(const Eigen::Vector2d& q) const;
  /// The inliers as (position along the line, index), in order along it.
  std::vector<std::pair<double, std::uint16_t>> inliers_along(std::span<const Eigen::Vector2d> points) const;
};

/// Hough transform over (theta, rho) of the points, the strongest peak first;
/// each peak's points refined by weighted total least squares, split at gaps,
/// and removed before the next peak; collinear overlapping pieces merged.
std::vector<FittedLine> fit_lines(std::span<const Eigen::Vector2d> points, const LineParams& params);

/// Whether a fitted line's points bend like the centre circle (its pieces
/// make short "lines" in the Hough space), lie straight, or the points are
/// too few and noisy to tell.
enum class LineShape { straight, curved, unknown };
LineShape line_shape(std::span<const Eigen::Vector2d> points, const FittedLine& line, double radius_mm);

struct FittedCircle {
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  std::vector<std::uint16_t> inliers;
  double coverage_rad = 0.0;  // occupied angular bins times the bin width
};

/// RANSAC for a circle of the known radius: two points give the (two)
/// possible centres; points on long or straight lines do not count as
/// support (their tangent stretches fake arcs), but for runs of them that
/// bend like the circle (see eligible_points); the best hypothesis is refined by least
/// squares and accepted with enough support and angular coverage.
std::optional<FittedCircle> fit_circle(std::span<const Eigen::Vector2d> points,
                                       std::span<const FittedLine> lines, const CircleParams& params);

/// L, T and X junctions of pairs of near-perpendicular lines (and the X where
/// a line crosses the circle), with core::FieldCorner's direction convention.
struct Corner {
  LandmarkKind kind = LandmarkKind::l_corner;
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
  double direction = 0.0;
};
std::vector<Corner> find_corners(std::span<const FittedLine> lines, const std::optional<FittedCircle>& circle,
                                 double circle_radius_mm, const CornerParams& params);

/// Penalty marks (ground points, mm): small clusters of the points on no
/// line and off the circle, moved to their cluster's middle, whose square
/// in the image is white inside a ring of carpet and shows no ball; not the
/// centre mark at the circle's centre. Empty without an image.
std::vector<Eigen::Vector2d> find_penalty_marks(std::span<const Eigen::Vector2d> points,
                                                std::span<const FittedLine> lines,
                                                const std::optional<FittedCircle>& circle,
                                                const core::CameraModel& camera, const core::YuyvView& image,
                                                const DetectionParams& params);

}  // namespace slat::perception::detection
