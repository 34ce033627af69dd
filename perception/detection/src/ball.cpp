// The ball from the moving-object candidates: its centre and size from the
// box (or its black patches), checked against its distance and its look.
#include "objects.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <vector>

namespace slat::perception::detection {
namespace {

using internal::camera_distance;
using internal::ray_at_height;

/// The pixels of a disk that may be a ball's: neutral and not carpet. A
/// ball's white and its black patches are among them, told apart by their Y
/// against the brightest tenth's (see BallParams: on a real ball in
/// sunlight the patches are grey).
struct BallDisk {
  std::vector<int> neutral_y;
  int total = 0, carpet = 0;
  double bright = 0.0;  // Y of the brightest tenth of the neutral pixels
};

BallDisk sample_disk(const YuyvView& image, const DetectionParams& params, Eigen::Vector2d centre, double radius,
                     int step) {
  BallDisk disk;
  for (int v = static_cast<int>(centre.y() - radius); v <= static_cast<int>(centre.y() + radius); v += step) {
    for (int u = static_cast<int>(centre.x() - radius); u <= static_cast<int>(centre.x() + radius); u += step) {
      if (u < 0 || v < 0 || u >= image.width || v >= image.height) continue;
      if ((Eigen::Vector2d(u, v) - centre).squaredNorm() > radius * radius) continue;
      const auto p = image.at(u, v);
      ++disk.total;
      if (internal::is_field(p, params.color)) {
        ++disk.carpet;  // a real ball's shadow too: dark green
      } else if (std::abs(p.u - 128) <= params.ball.image_chroma_max && std::abs(p.v - 128) <= params.ball.image_chroma_max) {
        disk.neutral_y.push_back(p.y);
      }
    }
  }
  if (!disk.neutral_y.empty()) {
    std::vector<int> ys = disk.neutral_y;
    const auto tenth = ys.begin() + static_cast<std::ptrdiff_t>(0.9 * static_cast<double>(ys.size() - 1));
    std::nth_element(ys.begin(), tenth, ys.end());
    disk.bright = *tenth;
  }
  return disk;
}

/// The ball's centre from its own black patches: a mean shift of the black
/// pixels within about a radius of the centre (the radius that of a ball at
/// the centre's distance). The candidate's box is the region's, and a region
/// that joins what lies beside the ball (a post, the net, beyond the
/// carpet's edge, its shadow) has its centre elsewhere. Black by the colour
/// test, not against the disk's brightest tenth: that takes the shaded half
/// of a real ball for patches, and the shadow beside a line for a ball's.
std::optional<Eigen::Vector2d> centre_of_black_patches(const YuyvView& image, const core::CameraModel& camera,
                                                      const DetectionParams& params, Eigen::Vector2d centre) {
  const auto& bp = params.ball;
  for (int iteration = 0; iteration < 6; ++iteration) {
    const auto at = ray_at_height(camera, centre.x(), centre.y(), bp.radius_mm);
    if (!at) return std::nullopt;
    const double r = camera.intrinsics().fx * bp.radius_mm / camera_distance(camera, *at);
    const double window = 1.2 * r;
    const int step = r > 12.0 ? 2 : 1;
    Eigen::Vector2d sum = Eigen::Vector2d::Zero();
    int black = 0, total = 0;
    for (int v = static_cast<int>(centre.y() - window); v <= static_cast<int>(centre.y() + window); v += step) {
      for (int u = static_cast<int>(centre.x() - window); u <= static_cast<int>(centre.x() + window); u += step) {
        if (u < 0 || v < 0 || u >= image.width || v >= image.height) continue;
        if ((Eigen::Vector2d(u, v) - centre).squaredNorm() > window * window) continue;
        ++total;
        // Not carpet: a real ball's dark green shadow pulled the centre down by up to a radius.
        const auto p = image.at(u, v);
        if (internal::is_black(p, params.color) && !internal::is_field(p, params.color)) {
          sum += Eigen::Vector2d(u, v);
          ++black;
        }
      }
    }
    if (total == 0 || black < 3 || static_cast<double>(black) < 0.04 * total) return std::nullopt;
    const Eigen::Vector2d moved = sum / black;
    const bool settled = (moved - centre).norm() < 0.3;
    centre = moved;
    if (settled) break;
  }
  return centre;
}

/// A ball lies on the carpet, and the ground in front of it (the band just
/// below its disk in the image) is carpet, a line at most in part. True when
/// the band is off the image: nothing to tell.
bool lies_on_the_carpet(const YuyvView& image, const DetectionParams& params, Eigen::Vector2d centre,
                        double radius_px) {
  const int v0 = static_cast<int>(std::lround(centre.y() + 1.15 * radius_px));
  const int v1 = std::max(v0 + 1, static_cast<int>(std::lround(centre.y() + 1.6 * radius_px)));
  const int u0 = static_cast<int>(std::lround(centre.x() - 0.7 * radius_px));
  const int u1 = static_cast<int>(std::lround(centre.x() + 0.7 * radius_px));
  int carpet = 0, total = 0;
  for (int v = std::max(v0, 0); v <= std::min(v1, image.height - 1); ++v) {
    for (int u = std::max(u0, 0); u <= std::min(u1, image.width - 1); ++u) {
      ++total;
      carpet += internal::is_field(image.at(u, v), params.color) ? 1 : 0;
    }
  }
  return total < 4 || carpet >= params.ball.min_carpet_below_share * total;
}

}  // namespace

namespace internal {

bool looks_like_a_ball(const YuyvView& image, const DetectionParams& params, Eigen::Vector2d centre, double radius_px) {
  const auto& bp = params.ball;
  const BallDisk disk = sample_disk(image, params, centre, 0.9 * radius_px, std::max(1, static_cast<int>(radius_px / 6.0)));
  if (disk.total == 0 || disk.carpet > bp.max_image_field_share * disk.total || disk.bright < bp.image_white_y_min) {
    return false;
  }
  const auto share = [&](auto test) {
    return static_cast<double>(std::count_if(disk.neutral_y.begin(), disk.neutral_y.end(), test)) / disk.total;
  };
  return share([&](int y) { return y >= bp.image_white_of_bright * disk.bright; }) >= bp.min_image_white_share &&
         share([&](int y) { return y <= bp.image_black_of_bright * disk.bright; }) >= bp.min_image_black_share;
}

}  // namespace internal

namespace {

using internal::box_height;
using internal::box_width;
using internal::looks_like_a_ball;

struct BallFound {
  DetectedBall ball;
  /// Whether the candidate is the ball's alone; one searched for a ball
  /// beside something else may hold a robot or a post too.
  bool candidate_is_the_ball = true;
};

/// Where a candidate's ball lies in the image: its centre from the box (from
/// the far side and the width when the image's edge cuts it off) and its
/// radius; nullopt when too little of it is seen.
struct BallInBox {
  double u = 0.0, v = 0.0, radius_px = 0.0;
  bool whole = true;  // not cut off by the image's edge
};

std::optional<BallInBox> ball_in_box(const MovingObjectCandidate& c, const core::CameraIntrinsics& intrinsics) {
  // A ball cut off by the image's edge (at the feet: the bottom edge) has
  // its box centre in the wrong place; its full extent across the edge
  // gives the radius, and the centre lies one radius in from the far side.
  constexpr int kEdge = 2;  // px
  const bool cut_v = c.v0 < kEdge || c.v1 >= intrinsics.height - kEdge;
  const bool cut_u = c.u0 < kEdge || c.u1 >= intrinsics.width - kEdge;
  if (cut_u && cut_v) return std::nullopt;  // a corner: too little of it is seen
  const bool whole = !cut_u && !cut_v;
  const double box_w = box_width(c), box_h = box_height(c);
  double u = 0.5 * (c.u0 + c.u1), v = 0.5 * (c.v0 + c.v1), radius_px = 0.25 * (box_w + box_h);
  if (cut_v) {
    if (box_h < 0.4 * box_w) return std::nullopt;
    radius_px = 0.5 * box_w;
    v = c.v0 < kEdge ? c.v1 - radius_px : c.v0 + radius_px;
  } else if (cut_u) {
    if (box_w < 0.4 * box_h) return std::nullopt;
    radius_px = 0.5 * box_h;
    u = c.u0 < kEdge ? c.u1 - radius_px : c.u0 + radius_px;
  }
  return BallInBox{u, v, radius_px, whole};
}

/// A ball from a candidate: its centre from the box (ball_in_box), refined
/// by its black patches when the image is there and the box is not the
/// ball's alone, its size checked against its distance, and its look
/// checked in the image (without the image: the candidate's black and white
/// shares).
std::optional<BallFound> ball_from(const MovingObjectCandidate& c, const core::CameraModel& camera,
                                   const YuyvView& image, const DetectionParams& params) {
  const auto& bp = params.ball;
  const bool look = image.valid();
  if (!look && (static_cast<double>(c.black_share) < bp.min_black_share ||
                static_cast<double>(c.white_share) < bp.min_white_share)) {
    return std::nullopt;
  }
  const auto& intrinsics = camera.intrinsics();
  const auto seen = ball_in_box(c, intrinsics);
  if (!seen) return std::nullopt;
  const bool whole = seen->whole;
  const double box_w = box_width(c), box_h = box_height(c);
  double u = seen->u, v = seen->v, radius_px = seen->radius_px;
  // The ball's centre is radius_mm above the ground on the ray through the
  // centre pixel: more exact than the foot point, whose ground is the ball's
  // touching point seen from the side.
  auto centre = ray_at_height(camera, u, v, bp.radius_mm);
  if (!centre || Eigen::Vector2d(centre->x(), centre->y()).norm() > bp.max_range_mm) return std::nullopt;
  const double expected_px = intrinsics.fx * bp.radius_mm / camera_distance(camera, *centre);
  const double ratio = radius_px / expected_px;
  if (ratio < bp.min_radius_ratio) return std::nullopt;
  const double aspect = box_w / box_h;
  const bool ball_shaped = ratio <= bp.max_radius_ratio && (!whole || (aspect >= 0.6 && aspect <= 1.6));
  // A box too big for a ball alone, or not of its shape, may hold one
  // beside something else, which the image shows; but not one thinner
  // than a ball.
  if (!ball_shaped && (!look || !whole || ratio > bp.max_search_ratio ||
                       std::min(box_w, box_h) < 2.0 * bp.min_radius_ratio * expected_px)) {
    return std::nullopt;
  }
  // A box of a ball's size and shape is the ball's; one that is not (or
  // reaches the boundary) holds more than the ball, and the ball's black
  // patches say where it is in it. (Not always: the patches' centre lies
  // up to a fifth of a radius off, with the pattern's turn.)
  const bool box_fits = ball_shaped && !c.cuts_boundary && std::abs(std::log(ratio)) <= bp.box_fit_log_ratio &&
                        std::abs(std::log(aspect)) <= bp.box_fit_log_ratio;
  bool refined = false;
  if (!box_fits && whole && look) {
    const auto patches = centre_of_black_patches(image, camera, params, {u, v});
    const auto at = patches ? ray_at_height(camera, patches->x(), patches->y(), bp.radius_mm) : std::nullopt;
    // The ball is in the candidate's region: its centre within half a
    // radius of the box (the mean shift may walk off to what lies beside).
    const double margin = 0.5 * expected_px;
    const bool in_box = patches && patches->x() >= c.u0 - margin && patches->x() <= c.u1 + margin &&
                        patches->y() >= c.v0 - margin && patches->y() <= c.v1 + margin;
    if (at && in_box && Eigen::Vector2d(at->x(), at->y()).norm() <= bp.max_range_mm) {
      u = patches->x();
      v = patches->y();
      centre = at;
      refined = true;
    } else if (!ball_shaped) {
      return std::nullopt;
    }
  }
  // A refined ball's size is a ball's at its distance, not the box's.
  if (refined) radius_px = intrinsics.fx * bp.radius_mm / camera_distance(camera, *centre);
  if (look && (!looks_like_a_ball(image, params, {u, v}, radius_px) || !lies_on_the_carpet(image, params, {u, v}, radius_px))) {
    return std::nullopt;
  }
  BallFound found;
  found.candidate_is_the_ball = ball_shaped;
  DetectedBall& ball = found.ball;
  ball.valid = 1;
  ball.position = RobotPoint(centre->x(), centre->y());
  ball.pixel = {static_cast<float>(u), static_cast<float>(v)};
  ball.radius_px = static_cast<float>(radius_px);
  ball.score = static_cast<float>(std::clamp(1.0 - std::abs(std::log(ratio)), 0.0, 1.0));  // how well the box fits a ball
  ball.measurement = measure(ball.position, params.ball_noise, intrinsics.fx);
  return found;
}

}  // namespace

namespace internal {

DetectedBall detect_ball(CandidatesLeft& candidates, const core::CameraModel& camera, const YuyvView& image,
                         const DetectionParams& params) {
  const std::size_t n = candidates.all.size();
  // The ball: the nearest candidate that is one. There is one ball in a
  // game, but not in a hall; the nearest is seen best, and clutter beyond
  // the carpet is far.
  std::optional<BallFound> nearest;
  std::size_t ball_index = n;
  for (std::size_t i = 0; i < n; ++i) {
    const auto found = ball_from(candidates.all[i], camera, image, params);
    if (found && (!nearest || found->ball.position.norm() < nearest->ball.position.norm())) {
      nearest = found;
      ball_index = i;
    }
  }
  if (nearest && nearest->candidate_is_the_ball) candidates.used[ball_index] = 1;
  return nearest ? nearest->ball : DetectedBall{};
}

}  // namespace internal
}  // namespace slat::perception::detection
