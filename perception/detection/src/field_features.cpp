// Lines, circle, corners and penalty marks into Detections (the steps are
// lines.cpp, circle.cpp, corners.cpp and penalty_marks.cpp).
#include "slat/perception/detection/detection.hpp"
#include "slat/perception/detection/field_features.hpp"

#include <algorithm>
#include <cmath>

namespace slat::perception::detection {
namespace {

RobotPoint robot_point(const Eigen::Vector2d& v) { return RobotPoint(v); }

/// Lines most of whose points are on the circle are chords of it, not lines,
/// however long (a chord and the end of a line beyond it can be one Hough
/// line); a field line crossing the circle shares only the crossings.
void drop_circle_chords(std::vector<FittedLine>& lines, const FittedCircle& circle) {
  std::vector<char> on_circle;
  for (const auto i : circle.inliers) {
    if (on_circle.size() <= i) on_circle.resize(static_cast<std::size_t>(i) + 1u, 0);
    on_circle[i] = 1;
  }
  std::erase_if(lines, [&](const FittedLine& line) {
    std::size_t shared = 0;
    for (const auto i : line.inliers) shared += (i < on_circle.size() && on_circle[i]) ? 1u : 0u;
    return 2u * shared >= line.inliers.size();
  });
}

Eigen::Vector2d closest_on_segment(const FittedLine& line) {
  const double t = std::clamp(-line.direction.dot(line.point), line.t0, line.t1);
  return line.point + t * line.direction;
}

void add_landmark(Detections& out, LandmarkKind kind, const Eigen::Vector2d& position, double direction,
                  double score, const MeasurementNoise& noise, double fx) {
  if (out.landmark_count >= Detections::kMaxLandmarks) return;
  DetectedLandmark& l = out.landmarks[out.landmark_count++];
  l.kind = kind;
  l.position = robot_point(position);
  l.direction = static_cast<float>(direction);
  l.score = static_cast<float>(std::clamp(score, 0.0, 1.0));
  l.measurement = measure(l.position, noise, fx);
}

void write_lines(std::span<const FittedLine> lines, const DetectionParams& params, double fx, Detections& out) {
  out.line_count = 0;
  for (const auto& line : lines) {
    if (out.line_count >= Detections::kMaxLines) break;
    DetectedLine& d = out.lines[out.line_count++];
    d.a = robot_point(line.a());
    d.b = robot_point(line.b());
    d.support = static_cast<std::uint32_t>(line.inliers.size());
    d.closest = measure(robot_point(closest_on_segment(line)), params.line_noise, fx);
  }
}

}  // namespace

void detect_field_features(const LineCandidates& candidates, const core::CameraModel& camera,
                           const YuyvView& image, const DetectionParams& params, Detections& out) {
  const std::size_t n = std::min<std::size_t>(candidates.count, LineCandidates::kMax);
  std::vector<Eigen::Vector2d> points;
  points.reserve(n);
  for (std::size_t i = 0; i < n; ++i) points.push_back(candidates.points[i].ground.vec());

  std::vector<FittedLine> lines = fit_lines(points, params.lines);
  const std::optional<FittedCircle> circle = fit_circle(points, lines, params.circle);
  if (circle) drop_circle_chords(lines, *circle);
  // Pieces that bend like the circle are no straight lines, circle or not.
  std::erase_if(lines, [&](const FittedLine& line) {
    return line_shape(points, line, params.circle.radius_mm) == LineShape::curved;
  });

  const double fx = camera.intrinsics().fx;
  write_lines(lines, params, fx, out);
  if (circle) {
    const double score = std::min(1.0, circle->coverage_rad / (2.0 * params.circle.min_coverage_rad));
    add_landmark(out, LandmarkKind::centre_circle, circle->centre, 0.0, score, params.landmark_noise, fx);
  }
  for (const auto& c : find_corners(lines, circle, params.circle.radius_mm, params.corners)) {
    add_landmark(out, c.kind, c.position, c.direction, 0.7, params.landmark_noise, fx);
  }
  for (const auto& mark : find_penalty_marks(points, lines, circle, camera, image, params)) {
    add_landmark(out, LandmarkKind::penalty_mark, mark, 0.0, 0.8, params.landmark_noise, fx);
  }
}

}  // namespace slat::perception::detection
