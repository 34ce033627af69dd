// Penalty marks: small clusters of line points on no line and off the
// circle whose square in the image is white on green.
#include "slat/perception/detection/field_features.hpp"

#include "image_tests.hpp"

#include <algorithm>
#include <cmath>

namespace slat::perception::detection {
namespace {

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

}  // namespace

std::vector<Eigen::Vector2d> find_penalty_marks(std::span<const Eigen::Vector2d> points,
                                                std::span<const FittedLine> lines,
                                                const std::optional<FittedCircle>& circle,
                                                const core::CameraModel& camera, const YuyvView& image,
                                                const DetectionParams& params) {
  std::vector<Eigen::Vector2d> marks;
  if (!image.valid()) return marks;
  for (const auto& seed : mark_seeds(points, lines, circle, params)) {
    // The centre mark is the same cross: at the circle's centre it is no penalty mark.
    if (circle && (seed - circle->centre).norm() < 3.0 * params.penalty_mark.size_mm) continue;
    if (looks_like_mark(image, camera, seed, params)) marks.push_back(seed);
  }
  return marks;
}

}  // namespace slat::perception::detection
