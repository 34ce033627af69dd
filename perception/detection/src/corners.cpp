// Line junctions classified by how each line meets the junction: both end
// there (L), one ends on the other (T) or both pass through (X).
#include "slat/core/angle.hpp"
#include "slat/perception/detection/field_features.hpp"

#include <cmath>
#include <numbers>

namespace slat::perception::detection {
namespace {

double heading(const Eigen::Vector2d& v) { return std::atan2(v.y(), v.x()); }

/// An X looks the same turned by a quarter: fold into [0, pi/2).
double x_direction(const Eigen::Vector2d& along) {
  double a = std::fmod(heading(along), std::numbers::pi / 2.0);
  if (a < 0.0) a += std::numbers::pi / 2.0;
  return a;
}

enum class Meets { ends, passes, misses };

/// How a line meets the junction at parameter t: the junction may lie a
/// little beyond a segment (lines end short of a junction where the line
/// candidates stop, e.g. at the other line's edge).
Meets meets(const FittedLine& line, double t, const CornerParams& params) {
  if (t < line.t0 - params.max_extension_mm || t > line.t1 + params.max_extension_mm) return Meets::misses;
  if (t < line.t0 + params.end_tolerance_mm || t > line.t1 - params.end_tolerance_mm) return Meets::ends;
  return Meets::passes;
}

/// The unit vector from the junction towards the line's far end.
Eigen::Vector2d arm(const FittedLine& line, double t) {
  return (t - line.t0 > line.t1 - t) ? Eigen::Vector2d(-line.direction) : line.direction;
}

std::optional<Corner> junction(const FittedLine& l1, const FittedLine& l2, const CornerParams& params) {
  const double cross = l1.direction.x() * l2.direction.y() - l1.direction.y() * l2.direction.x();
  // |cross| = sin of the angle between the lines: near 1 for perpendicular ones.
  if (std::abs(cross) < std::cos(params.max_angle_error_rad)) return std::nullopt;
  const Eigen::Vector2d r = l2.point - l1.point;
  const double t1 = (r.x() * l2.direction.y() - r.y() * l2.direction.x()) / cross;
  const double t2 = (r.x() * l1.direction.y() - r.y() * l1.direction.x()) / cross;
  const Meets m1 = meets(l1, t1, params);
  const Meets m2 = meets(l2, t2, params);
  if (m1 == Meets::misses || m2 == Meets::misses) return std::nullopt;
  Corner c;
  c.position = l1.point + t1 * l1.direction;
  if (m1 == Meets::ends && m2 == Meets::ends) {
    c.kind = LandmarkKind::l_corner;
    c.direction = heading(arm(l1, t1) + arm(l2, t2));
  } else if (m1 == Meets::ends) {
    c.kind = LandmarkKind::t_corner;
    c.direction = heading(arm(l1, t1));
  } else if (m2 == Meets::ends) {
    c.kind = LandmarkKind::t_corner;
    c.direction = heading(arm(l2, t2));
  } else {
    c.kind = LandmarkKind::x_corner;
    c.direction = x_direction(l1.direction);
  }
  c.direction = core::normalize_angle(c.direction);
  if (c.kind == LandmarkKind::x_corner) c.direction = x_direction(l1.direction);
  return c;
}

/// Where a line passes through the circle (the halfway line's two X).
void circle_crossings(const FittedLine& line, const FittedCircle& circle, double radius,
                      const CornerParams& params, std::vector<Corner>& out) {
  const Eigen::Vector2d f = line.point - circle.centre;
  const double b = f.dot(line.direction);
  const double disc = b * b - (f.squaredNorm() - radius * radius);
  if (disc <= 0.0) return;
  const double root = std::sqrt(disc);
  for (const double t : {-b - root, -b + root}) {
    if (meets(line, t, params) != Meets::passes) continue;
    out.push_back({LandmarkKind::x_corner, line.point + t * line.direction, x_direction(line.direction)});
  }
}

}  // namespace

std::vector<Corner> find_corners(std::span<const FittedLine> lines, const std::optional<FittedCircle>& circle,
                                 double circle_radius_mm, const CornerParams& params) {
  std::vector<Corner> corners;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    for (std::size_t j = i + 1; j < lines.size(); ++j) {
      if (auto c = junction(lines[i], lines[j], params)) corners.push_back(*c);
    }
    if (circle) circle_crossings(lines[i], *circle, circle_radius_mm, params, corners);
  }
  return corners;
}

}  // namespace slat::perception::detection
