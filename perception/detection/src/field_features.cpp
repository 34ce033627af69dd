// Lines, circle, corners and penalty marks into Detections.
#include "slat/perception/detection/detection.hpp"
#include "slat/perception/detection/field_features.hpp"

#include "image_tests.hpp"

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

/// The image box of a ground square of the given size centred at p.
std::optional<internal::Box> ground_square(const core::CameraModel& camera, const Eigen::Vector2d& p, double size) {
  internal::Box box{1 << 20, 1 << 20, -(1 << 20), -(1 << 20)};
  for (const double dx : {-0.5, 0.5}) {
    for (const double dy : {-0.5, 0.5}) {
      const auto px = camera.ground_to_pixel(RobotPoint(p.x() + dx * size, p.y() + dy * size));
      if (!px) return std::nullopt;
      box.u0 = std::min(box.u0, static_cast<int>(std::floor(px->x())));
      box.v0 = std::min(box.v0, static_cast<int>(std::floor(px->y())));
      box.u1 = std::max(box.u1, static_cast<int>(std::ceil(px->x())));
      box.v1 = std::max(box.v1, static_cast<int>(std::ceil(px->y())));
    }
  }
  return box;
}

/// A penalty mark shows white in its own square and green around it.
bool looks_like_mark(const YuyvView& image, const core::CameraModel& camera, const Eigen::Vector2d& centre,
                     const DetectionParams& params) {
  const auto& mp = params.penalty_mark;
  const auto inner = ground_square(camera, centre, mp.size_mm);
  const auto outer = ground_square(camera, centre, 2.5 * mp.size_mm);
  if (!inner || !outer) return false;
  const internal::Box clipped = inner->clipped(image.width, image.height);
  if (clipped.empty() || clipped.u0 != inner->u0 || clipped.u1 != inner->u1) return false;
  auto white = [&](const YuyvView::Yuv& p) { return internal::is_white(p, params.color); };
  auto field = [&](const YuyvView::Yuv& p) { return internal::is_field(p, params.color); };
  const double inside = internal::share(image, *inner, 1, white);
  // The ring: the outer box's pixels outside the inner box (from the two
  // boxes' shares). It must be carpet: a robot's foot or the ball is white
  // too, but stands on grey and white, not on green.
  const double outer_area = (outer->u1 - outer->u0 + 1.0) * (outer->v1 - outer->v0 + 1.0);
  const double inner_area = (inner->u1 - inner->u0 + 1.0) * (inner->v1 - inner->v0 + 1.0);
  auto ring_share = [&](auto test) {
    const double outer_hits = internal::share(image, *outer, 1, test) * outer_area;
    const double inner_hits = internal::share(image, *inner, 1, test) * inner_area;
    return (outer_hits - inner_hits) / std::max(1.0, outer_area - inner_area);
  };
  // The ball is white on green too, but has black patches; a shadow on
  // the carpet is dark, but green.
  auto black = [&](const YuyvView::Yuv& p) { return internal::is_black(p, params.color) && !field(p); };
  const double black_share = internal::share(image, *outer, 1, black);
  const bool ball_patches = black_share >= mp.max_black_share && black_share * outer_area >= 3.0;  // not a stray pixel
  if (inside < mp.min_white_share || ball_patches || ring_share(white) > mp.max_ring_white_share ||
      ring_share(field) < mp.min_ring_field_share) {
    return false;
  }
  // A ball whose patches are grey in sunlight passes the black test; its
  // look against its own brightness does not (image 3's ball at 3.5 m).
  // The white seen may be its top, projected beyond it: look a radius lower too.
  const Eigen::Vector3d ground(centre.x(), centre.y(), 0.0);
  const double ball_px = camera.intrinsics().fx * params.ball.radius_mm / (ground - camera.extrinsics().translation()).norm();
  const Eigen::Vector2d box_centre(0.5 * (inner->u0 + inner->u1), 0.5 * (inner->v0 + inner->v1));
  for (const double down : {0.0, ball_px}) {
    if (internal::looks_like_a_ball(image, params, box_centre + Eigen::Vector2d(0.0, down), ball_px)) return false;
  }
  return true;
}

/// Small clusters of line points that are on no line and not on the circle.
std::vector<Eigen::Vector2d> mark_seeds(std::span<const Eigen::Vector2d> points, std::span<const FittedLine> lines,
                                        const std::optional<FittedCircle>& circle, const DetectionParams& params) {
  std::vector<Eigen::Vector2d> seeds;
  std::vector<Eigen::Vector2d> off_lines;
  const auto& mp = params.penalty_mark;
  for (const auto& p : points) {
    if (p.norm() > mp.max_range_mm) continue;
    bool on_line = false;
    for (const auto& line : lines) {
      const double t = line.direction.dot(p - line.point);
      on_line = on_line || (line.distance(p) < mp.min_distance_to_line_mm && t > line.t0 - mp.min_distance_to_line_mm &&
                            t < line.t1 + mp.min_distance_to_line_mm);
    }
    if (circle && std::abs((p - circle->centre).norm() - params.circle.radius_mm) < mp.min_distance_to_line_mm) {
      on_line = true;
    }
    if (on_line) continue;
    off_lines.push_back(p);
    const bool known = std::any_of(seeds.begin(), seeds.end(), [&](const Eigen::Vector2d& s) {
      return (s - p).norm() < 2.0 * mp.size_mm;
    });
    if (!known) seeds.push_back(p);
  }
  // A seed is its cluster's first point, an arm's end perhaps: the mark
  // test wants the cross's centre, so move each seed to the mean of the
  // points around it (twice: the first mean may still be off-centre).
  for (auto& seed : seeds) {
    for (int pass = 0; pass < 2; ++pass) {
      Eigen::Vector2d sum = Eigen::Vector2d::Zero();
      int n = 0;
      for (const auto& p : off_lines) {
        if ((p - seed).norm() < 1.5 * mp.size_mm) {
          sum += p;
          ++n;
        }
      }
      if (n > 0) seed = sum / n;
    }
  }
  // Seeds drawn onto the same cross are one mark.
  std::vector<Eigen::Vector2d> distinct;
  for (const auto& seed : seeds) {
    const bool known = std::any_of(distinct.begin(), distinct.end(),
                                   [&](const Eigen::Vector2d& d) { return (d - seed).norm() < mp.size_mm; });
    if (!known) distinct.push_back(seed);
  }
  return distinct;
}

void detect_penalty_marks(std::span<const Eigen::Vector2d> points, std::span<const FittedLine> lines,
                          const std::optional<FittedCircle>& circle, const core::CameraModel& camera,
                          const YuyvView& image, const DetectionParams& params, Detections& out) {
  if (!image.valid()) return;
  for (const auto& seed : mark_seeds(points, lines, circle, params)) {
    // The centre mark is the same cross: at the circle's centre it is no penalty mark.
    if (circle && (seed - circle->centre).norm() < 3.0 * params.penalty_mark.size_mm) continue;
    if (looks_like_mark(image, camera, seed, params)) {
      add_landmark(out, LandmarkKind::penalty_mark, seed, 0.0, 0.8, params.landmark_noise,
                   camera.intrinsics().fx);
    }
  }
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
  detect_penalty_marks(points, lines, circle, camera, image, params, out);
}

}  // namespace slat::perception::detection
