// Goal posts, the ball and robots from the moving-object candidates.
#include "slat/perception/detection/detection.hpp"

#include "image_tests.hpp"
#include "slat/core/segment.hpp"
#include "slat/perception/preprocessing/preprocessing.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <span>
#include <vector>

namespace slat::perception::detection {
namespace {

using internal::Box;

Box box_of(const MovingObjectCandidate& c) { return {c.u0, c.v0, c.u1, c.v1}; }
double box_width(const MovingObjectCandidate& c) { return c.u1 - c.u0 + 1.0; }
double box_height(const MovingObjectCandidate& c) { return c.v1 - c.v0 + 1.0; }

/// Where the ray through pixel (u, v) meets the plane z = height (robot frame).
std::optional<Eigen::Vector3d> ray_at_height(const core::CameraModel& camera, double u, double v, double height) {
  const core::RobotRay ray = camera.pixel_to_ray(u, v);
  const double dz = ray.direction.z();
  const double rise = height - ray.origin.z;
  if (std::abs(dz) < 1e-9 || rise / dz <= 0.0) return std::nullopt;
  return ray.origin.vec() + (rise / dz) * ray.direction;
}

double camera_distance(const core::CameraModel& camera, const Eigen::Vector3d& p) {
  return (p - camera.extrinsics().translation()).norm();
}

// --- ball -------------------------------------------------------------------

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

using internal::looks_like_a_ball;

struct BallFound {
  DetectedBall ball;
  /// Whether the candidate is the ball's alone; one searched for a ball
  /// beside something else may hold a robot or a post too.
  bool candidate_is_the_ball = true;
};

/// A ball from a candidate: its centre from the box (from the far side and
/// the width when the image's edge cuts it off), refined by its black
/// patches when the image is there and the box is not the ball's alone, its
/// size checked against its distance, and its look checked in the image
/// (without the image: the candidate's black and white shares).
std::optional<BallFound> ball_from(const MovingObjectCandidate& c, const core::CameraModel& camera,
                                   const YuyvView& image, const DetectionParams& params) {
  const auto& bp = params.ball;
  const bool look = image.valid();
  if (!look && (static_cast<double>(c.black_share) < bp.min_black_share ||
                static_cast<double>(c.white_share) < bp.min_white_share)) {
    return std::nullopt;
  }
  // A ball cut off by the image's edge (at the feet: the bottom edge) has
  // its box centre in the wrong place; its full extent across the edge
  // gives the radius, and the centre lies one radius in from the far side.
  const auto& intrinsics = camera.intrinsics();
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

// --- goal posts -------------------------------------------------------------

struct PostHit {
  double u = 0.0;   // centre column of the post's foot
  double v = 0.0;   // its foot row
};

/// White runs in row v of the box whose width is a post's at that row's
/// ground distance.
std::vector<std::pair<int, int>> post_runs(const YuyvView& image, const core::CameraModel& camera, const Box& box,
                                           int v, const DetectionParams& params) {
  std::vector<std::pair<int, int>> runs;
  const auto ground = camera.pixel_to_ground(0.5 * (box.u0 + box.u1), v);
  if (!ground) return runs;
  const double dist = camera_distance(camera, {ground->x, ground->y, 0.0});
  const double expected = camera.intrinsics().fx * params.goal_post.diameter_mm / dist;
  // A sunlit post is all white, and white alone starts no region: the
  // candidate may hold only its shaded side, so look a post's width beyond.
  const int reach = static_cast<int>(std::ceil(params.goal_post.max_width_ratio * expected));
  const int u0 = std::max(0, box.u0 - reach), u1 = std::min(image.width - 1, box.u1 + reach);
  int start = -1;
  for (int u = u0; u <= u1 + 1; ++u) {
    const bool white = u <= u1 && internal::is_white(image.at(u, v), params.color, params.goal_post.white_y_min);
    if (white && start < 0) start = u;
    if (!white && start >= 0) {
      const double width = u - start;
      // A run cut by the widened window has no known width; one beside the
      // box is another candidate's post (or nobody's).
      const bool cut = (start == u0 && u0 > 0) || (u - 1 == u1 && u1 < image.width - 1);
      const bool overlaps_box = start <= box.u1 && u - 1 >= box.u0;
      if (!cut && overlaps_box && width >= params.goal_post.min_width_ratio * expected &&
          width <= params.goal_post.max_width_ratio * expected) {
        runs.emplace_back(start, u - 1);
      }
      start = -1;
    }
  }
  return runs;
}

/// Whether row v is white at column u in a run at most
/// max_column_width_ratio x expected_px (a post's width) wide and, if
/// post_wide, at least min_width_ratio x expected_px: a post is a
/// narrow white column, a wall or a sunlit window behind it is white far to
/// the sides. (A post's shaded side may be too dark for white.)
bool narrow_white_at(const YuyvView& image, int u, int v, double expected_px, bool post_wide,
                     const DetectionParams& params) {
  const auto white = [&](int x) {
    return internal::is_white(image.at(x, v), params.color, params.goal_post.white_y_min);
  };
  if (v < 0 || v >= image.height || !white(u)) return false;
  const int widest = static_cast<int>(std::floor(params.goal_post.max_column_width_ratio * expected_px));
  int left = u, right = u;
  while (left > 0 && right - left < widest && white(left - 1)) --left;
  while (right + 1 < image.width && right - left < widest && white(right + 1)) ++right;
  return right - left < widest && (!post_wide || right - left + 1 >= params.goal_post.min_width_ratio * expected_px);
}

/// The share of the rows v0..v1 (v0 <= v1) in which column u is a narrow
/// white column (see narrow_white_at).
double narrow_white_share(const YuyvView& image, int u, int v0, int v1, double expected_px, bool post_wide,
                          const DetectionParams& params) {
  int narrow = 0;
  for (int v = v0; v <= v1; ++v) narrow += narrow_white_at(image, u, v, expected_px, post_wide, params) ? 1 : 0;
  return narrow / static_cast<double>(v1 - v0 + 1);
}

/// How many pixels of column u in rows v0..v1 are white (a post's white).
int white_in_column(const YuyvView& image, int u, int v0, int v1, const DetectionParams& params) {
  int white = 0;
  for (int v = v0; v <= v1; ++v) white += internal::is_white(image.at(u, v), params.color, params.goal_post.white_y_min) ? 1 : 0;
  return white;
}

/// A post's width in the image (px) at its foot's ground point.
double post_width_px(const core::CameraModel& camera, const RobotPoint& ground, const DetectionParams& params) {
  return camera.intrinsics().fx * params.goal_post.diameter_mm / camera_distance(camera, {ground.x, ground.y, 0.0});
}

/// A post rises as an unbroken white column from its foot to above a
/// robot's height (or out of the image); a robot's white parts are broken by
/// its grey joints and its jersey. With narrow_column (posts at the carpet's
/// edge) the column must also be narrow in its middle.
bool rises(const YuyvView& image, const core::CameraModel& camera, int u, int foot_v, const RobotPoint& ground,
           const DetectionParams& params) {
  const auto top = camera.project(core::Point3<core::RobotFrame>(ground.x, ground.y, params.goal_post.min_rise_mm));
  if (!top) return false;
  const int full_top_v = static_cast<int>(std::lround(top->y()));
  // Most of the rise must be in view: a near robot's shin, cut by the image
  // top, is white all the way up too.
  if (full_top_v < 0 && foot_v < 0.6 * (foot_v - full_top_v)) return false;
  const int top_v = std::max(0, full_top_v);
  if (foot_v - top_v < 4) return false;
  const int span = foot_v - top_v;
  if (white_in_column(image, u, top_v, foot_v, params) < static_cast<int>(0.85 * (span + 1))) return false;
  if (!params.goal_post.narrow_column) return true;
  // Narrow in its middle: at the foot a goal's base frame and at the top
  // its crossbar join the post's white.
  const double narrow = narrow_white_share(image, u, top_v + span * 15 / 100, foot_v - span * 15 / 100,
                                           post_width_px(camera, ground, params), false, params);
  return narrow >= 0.85;
}

/// A post stands on the carpet: field green lies within
/// `max_field_gap_mm` on the ground in front of its foot (the foot row is
/// already below the goal line's white). Window frames and walls beyond the
/// carpet's edge end on a skirting or a floor instead.
bool stands_on_field(const YuyvView& image, const core::CameraModel& camera, int u, int foot_v, const RobotPoint& ground,
                     const DetectionParams& params) {
  const double range = ground.vec().norm();
  const double nearer = std::max(0.0, range - params.goal_post.max_field_gap_mm) / std::max(range, 1.0);
  const auto front = camera.project(core::Point3<core::RobotFrame>(nearer * ground.x, nearer * ground.y, 0.0));
  const int last_v = std::min(image.height - 1,
                              std::max(foot_v + 2, front ? static_cast<int>(std::lround(front->y())) : foot_v + 2));
  for (int v = foot_v + 1; v <= last_v; ++v) {
    if (internal::is_field(image.at(u, v), params.color)) return true;
  }
  return false;
}

/// A post ends at the goal's height: the column from 100 to 300 mm above
/// it is not all white (with narrow_column: no white column of a post's
/// width, since behind a post at the carpet's edge a white wall or a sunlit
/// window is white but wide). A window frame runs on.
bool ends_at_goal_height(const YuyvView& image, const core::CameraModel& camera, int u, int foot_v,
                         const RobotPoint& ground, const DetectionParams& params) {
  const double h = params.goal_post.goal_height_mm;
  const auto low = camera.project(core::Point3<core::RobotFrame>(ground.x, ground.y, h + 100.0));
  const auto high = camera.project(core::Point3<core::RobotFrame>(ground.x, ground.y, h + 300.0));
  if (!low) return true;  // out of view: nothing to check
  const int v0 = high ? std::max(0, static_cast<int>(std::lround(high->y()))) : 0;
  const int v1 = std::min(foot_v, static_cast<int>(std::lround(low->y())));
  if (v1 - v0 < 2) return true;  // above the image: nothing to check
  if (!params.goal_post.narrow_column) return white_in_column(image, u, v0, v1, params) < static_cast<int>(0.85 * (v1 - v0 + 1));
  return narrow_white_share(image, u, v0, v1, post_width_px(camera, ground, params), true, params) < 0.85;
}

/// Posts in a window of the image: white runs of a post's width in its
/// lower half, each followed down to its foot and checked to be a post's.
std::vector<PostHit> posts_in(const Box& window, const YuyvView& image, const core::CameraModel& camera,
                              const DetectionParams& params) {
  std::vector<PostHit> hits;
  const Box box = window.clipped(image.width, image.height);
  if (box.empty()) return hits;
  const int step = std::max(2, (box.v1 - box.v0) / 16);
  for (int v = box.v1; v >= box.v0 + (box.v1 - box.v0) / 2; v -= step) {
    for (const auto& [a, b] : post_runs(image, camera, box, v, params)) {
      const int u = (a + b) / 2;
      if (std::any_of(hits.begin(), hits.end(), [&](const PostHit& h) { return std::abs(h.u - u) < 2 * (b - a + 1); })) continue;
      // Walk down to the foot: the last white pixel of the column.
      int foot = v;
      while (foot + 1 < image.height &&
             internal::is_white(image.at(u, foot + 1), params.color, params.goal_post.white_y_min)) {
        ++foot;
      }
      if (foot + 1 >= image.height) continue;  // the foot is cut off: no ground point
      // The foot pixel's ground point, for the checks that the column is a post's.
      const auto ground = camera.pixel_to_ground(u, foot + 0.5);
      if (!ground || !rises(image, camera, u, foot, *ground, params) ||
          !stands_on_field(image, camera, u, foot, *ground, params) ||
          !ends_at_goal_height(image, camera, u, foot, *ground, params)) {
        continue;
      }
      hits.push_back({static_cast<double>(u), foot + 0.5});
    }
  }
  return hits;
}

/// Windows just above the field boundary where white rises out of the
/// field: a post standing at the carpet's far edge (a hall whose carpet ends
/// behind the goal) cuts no boundary, so no candidate holds it.
std::vector<Box> post_windows_at_the_edge(const FieldBoundary& boundary, const YuyvView& image,
                                          const DetectionParams& params) {
  std::vector<Box> windows;
  if (boundary.valid == 0) return windows;
  const int probe = params.goal_post.edge_probe_px;
  int start = -1, low = 0;
  for (int u = 0; u <= image.width; ++u) {
    bool white = false;
    int edge = 0;
    if (u < image.width) {
      edge = static_cast<int>(std::lround(preprocessing::boundary_row_at(boundary, static_cast<float>(u), image.height)));
      const int v = edge - probe;
      white = v >= 0 && edge < image.height &&
              internal::is_white(image.at(u, v), params.color, params.goal_post.white_y_min);
    }
    if (white && start < 0) {
      start = u;
      low = edge;
    } else if (white) {
      low = std::max(low, edge);
    } else if (start >= 0) {
      windows.push_back({start, low - probe - params.goal_post.edge_window_px, u - 1, low - probe});
      start = -1;
    }
  }
  return windows;
}

bool could_hold_posts(const MovingObjectCandidate& c, const DetectionParams& params) {
  // A post reaches above the field boundary (or out of the image's top).
  return static_cast<double>(c.white_share) >= params.goal_post.min_white_share && (c.cuts_boundary != 0 || c.v0 == 0);
}

// --- robots -----------------------------------------------------------------

/// The team whose jersey colour covers enough of the box, or 0.
std::uint8_t jersey_team(const MovingObjectCandidate& c, const YuyvView& image, const RobotParams& rp) {
  if (!image.valid()) return 0;
  std::uint8_t best = 0;
  double best_share = rp.min_jersey_share;
  for (std::size_t t = 0; t < rp.jerseys.size(); ++t) {
    const auto& j = rp.jerseys[t];
    if (j.size() != 2) continue;
    const double s = internal::share(image, box_of(c), 2, [&](const YuyvView::Yuv& p) {
      return std::abs(p.u - j[0]) <= rp.jersey_chroma_tolerance && std::abs(p.v - j[1]) <= rp.jersey_chroma_tolerance;
    });
    if (s > best_share) {
      best_share = s;
      best = static_cast<std::uint8_t>(t + 1);
    }
  }
  return best;
}

/// Whether the carpet shows just below the box: a robot's feet stand on the
/// field, while a robot whose feet another one hides ends on that one.
bool stands_on_field(const MovingObjectCandidate& c, const YuyvView& image, const DetectionParams& params) {
  if (!image.valid()) return true;  // cannot tell
  const int v0 = c.v1 + 2, v1 = c.v1 + 5;
  if (v1 >= image.height) return false;
  const int margin = (c.u1 - c.u0) / 4;
  const Box below{c.u0 + margin, v0, c.u1 - margin, v1};
  return internal::share(image, below, 1, [&](const YuyvView::Yuv& p) { return internal::is_field(p, params.color); }) >=
         params.robots.min_green_below;
}

/// The row where the robot meets the carpet: from the region's bottom down
/// while the box's middle columns still show no carpet (a segmentation may
/// cut a robot short at its white shins, or split off its feet), and no
/// ball's black patch (a ball in front hides the feet; through it, the feet
/// were found at the ball's bottom, 13 % too near). nullopt if that runs out
/// of the image (the feet are not in view).
std::optional<int> foot_row(const MovingObjectCandidate& c, const YuyvView& image, const DetectionParams& params) {
  if (!image.valid()) return c.v1;
  const int margin = (c.u1 - c.u0) / 4;
  const int limit = std::min(image.height - 1, c.v1 + 2 * (c.v1 - c.v0 + 1) + 8);
  auto field = [&](const YuyvView::Yuv& p) { return internal::is_field(p, params.color); };
  auto black = [&](const YuyvView::Yuv& p) { return internal::is_black(p, params.color); };
  int v = c.v1;
  while (v < limit) {
    const Box below{c.u0 + margin, v + 1, c.u1 - margin, v + 1};
    if (internal::share(image, below, 1, field) >= 0.7 || internal::share(image, below, 1, black) >= 0.15) break;
    ++v;
  }
  if (v >= limit || v + 3 >= image.height) return std::nullopt;
  return v;
}

// --- feet on a field marking ---------------------------------------------------

/// The field markings this frame's detection found, on the ground: a robot
/// standing on one reaches down through it in the image (the colour table
/// calls a line white, as it calls a NAO's feet).
struct Markings {
  std::span<const DetectedLine> lines;
  std::optional<RobotPoint> circle_centre;
  double circle_radius_mm = 0.0;
  bool empty() const { return lines.empty() && !circle_centre; }
};

Markings markings_of(const Detections& found, const DetectionParams& params) {
  Markings m;
  m.lines = std::span<const DetectedLine>(found.lines.data(), std::min<std::size_t>(found.line_count, Detections::kMaxLines));
  for (std::uint32_t i = 0; i < std::min<std::size_t>(found.landmark_count, Detections::kMaxLandmarks); ++i) {
    if (found.landmarks[i].kind == LandmarkKind::centre_circle) m.circle_centre = found.landmarks[i].position;
  }
  m.circle_radius_mm = params.circle.radius_mm;
  return m;
}

/// What a ground point lies on: a marking that crosses the line of sight
/// (its band passes under the feet in the image and can be looked past),
/// one that runs along it (it shows in the same columns as the robot above
/// it, so those columns cannot tell where the feet are), or neither.
enum class OnMarking { none, crossing, along };

/// Within tolerance_mm of a marking's middle; where two meet (the halfway
/// line and the circle), a crossing one wins. A line runs on beyond the
/// points that found it (the robot hides part of it), so its segment counts
/// as longer by 400 mm at both ends.
OnMarking on_marking(const Markings& m, const RobotPoint& p, double tolerance_mm) {
  constexpr double extend_mm = 400.0;
  constexpr double min_sin = 0.5;  // crossing: at least 30 degrees from the line of sight
  const Eigen::Vector2d sight = p.vec().normalized();
  OnMarking found = OnMarking::none;
  auto add = [&](const Eigen::Vector2d& tangent) {
    const bool crossing = std::abs(sight.x() * tangent.y() - sight.y() * tangent.x()) >= min_sin;
    found = crossing ? OnMarking::crossing : (found == OnMarking::none ? OnMarking::along : found);
  };
  for (const auto& line : m.lines) {
    const core::Segment2<core::RobotFrame> seen{line.a, line.b};
    if (seen.length() < 1.0) continue;
    const Eigen::Vector2d dir = seen.direction();
    const core::Segment2<core::RobotFrame> extended{seen.a - extend_mm * dir, seen.b + extend_mm * dir};
    if (extended.distance_to(p) < tolerance_mm) add(dir);
  }
  if (m.circle_centre) {
    const Eigen::Vector2d radial = p - *m.circle_centre;
    if (radial.norm() > 1.0 && std::abs(radial.norm() - m.circle_radius_mm) < tolerance_mm) {
      add(Eigen::Vector2d(-radial.y(), radial.x()).normalized());
    }
  }
  return found;
}

/// Where the feet are seen, in the image.
struct Feet {
  int v;     // the row where the robot meets the carpet
  double u;  // the foot column
};

/// The lowest robot row of column u, from foot_v up: the first of two
/// non-carpet rows in a row. With markings, the rows of a crossing marking
/// are looked past, and a column whose lowest object stands on a marking
/// along the line of sight gives nullopt.
std::optional<int> lowest_robot_row(int u, int foot_v, int top_v, const core::CameraModel& camera,
                                    const YuyvView& image, const Markings* markings, const DetectionParams& params) {
  int run = 0;
  bool at_bottom = true;  // no object below yet: the next one is what the column stands on
  for (int v = foot_v; v >= top_v; --v) {
    bool skip = internal::is_field(image.at(u, v), params.color);
    if (!skip && markings) {
      const auto here = camera.pixel_to_ground(u, v + 0.5), below = camera.pixel_to_ground(u, v + 1.5);
      // Far away one pixel is many millimetres of ground.
      const OnMarking on = here && below ? on_marking(*markings, *here,
                                                      params.robots.on_marking_mm + core::distance(*below, *here))
                                         : OnMarking::none;
      if (on == OnMarking::along && at_bottom) return std::nullopt;
      skip = on == OnMarking::crossing;
      if (!skip) at_bottom = false;
    }
    // Carpet again: what was seen below was noise, not what the column stands on.
    if (internal::is_field(image.at(u, v), params.color)) at_bottom = true;
    run = skip ? 0 : run + 1;
    if (run == 2) return v + 1;
  }
  return std::nullopt;
}

/// The lowest robot row of each middle column of the box, (row, column).
std::vector<std::pair<int, int>> lowest_rows(const MovingObjectCandidate& c, int foot_v, const core::CameraModel& camera,
                                             const YuyvView& image, const Markings* markings,
                                             const DetectionParams& params) {
  const int margin = (c.u1 - c.u0) / 4;
  std::vector<std::pair<int, int>> rows;
  for (int u = c.u0 + margin; u <= c.u1 - margin; u += 2) {
    if (const auto row = lowest_robot_row(u, foot_v, c.v0, camera, image, markings, params)) rows.emplace_back(*row, u);
  }
  return rows;
}

/// The row that 30 % of the columns reach down to (foot_row's measure: a
/// row where the middle columns show less than 70 % carpet).
int row_reached_by_30_percent(std::vector<std::pair<int, int>> rows) {
  std::sort(rows.begin(), rows.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  return rows[static_cast<std::size_t>(0.3 * static_cast<double>(rows.size() - 1))].first;
}

/// The feet of a robot whose region reaches down through a field marking it
/// stands on: the foot row moves up by as much as the marking took of the
/// middle columns, the foot column to the middle of the columns that reach
/// that low. Without a marking there, the region's own foot.
Feet feet_above_markings(const MovingObjectCandidate& c, int foot_v, const core::CameraModel& camera,
                         const YuyvView& image, const Markings& markings, const DetectionParams& params) {
  const double foot_u = c.foot.u >= c.u0 && c.foot.u <= c.u1 ? static_cast<double>(c.foot.u) : 0.5 * (c.u0 + c.u1);
  const Feet region{foot_v, foot_u};
  if (!image.valid() || markings.empty()) return region;
  const auto plain = lowest_rows(c, foot_v, camera, image, nullptr, params);
  const auto above = lowest_rows(c, foot_v, camera, image, &markings, params);
  if (plain.empty() || above.empty()) return region;
  const int reached = row_reached_by_30_percent(above);
  const int lift = row_reached_by_30_percent(plain) - reached;
  if (lift <= 0) return region;
  double sum = 0.0;
  int n = 0;
  for (const auto& [row, u] : above) {
    if (row < reached - 2) continue;
    sum += u;
    ++n;
  }
  return {foot_v - lift, n > 0 ? sum / n : foot_u};
}

/// Whether the carpet shows beside the feet (on either side, the other may
/// be another robot): a robot stands on the field, a region of the room
/// above it that reaches down to the carpet does not.
bool carpet_beside(const MovingObjectCandidate& c, const YuyvView& image, const DetectionParams& params) {
  if (!image.valid()) return true;
  const int w = std::max(4, (c.u1 - c.u0 + 1) / 4);
  const int v1 = c.v1 - 1, v0 = std::max(0, c.v1 - 1 - std::max(2, (c.v1 - c.v0 + 1) / 8));
  auto field = [&](const YuyvView::Yuv& p) { return internal::is_field(p, params.color); };
  bool seen = false, carpet = false;
  for (const Box side : {Box{c.u0 - w, v0, c.u0 - 1, v1}, Box{c.u1 + 1, v0, c.u1 + w, v1}}) {
    if (side.u0 < 0 || side.u1 >= image.width) continue;
    seen = true;
    carpet = carpet || internal::share(image, side, 1, field) >= 0.5;
  }
  return !seen || carpet;
}

/// The share of the box (feet included) that is bright and neutral like a
/// NAO's shell, measured in the image: the candidate's white share counts
/// the colour table's white, which keeps shaded shell faces out (to keep
/// sunlit carpet out). Without an image, the candidate's white share.
double shell_share(const MovingObjectCandidate& c, const YuyvView& image, const DetectionParams& params) {
  if (!image.valid()) return static_cast<double>(c.white_share);
  const auto& rp = params.robots;
  return internal::share(image, box_of(c), 2, [&](const YuyvView::Yuv& p) {
    return internal::is_white(p, params.color, rp.shell_y_min);
  });
}

/// The robot a candidate shows, or nullopt with why (for tools and tests).
std::optional<DetectedRobot> robot_from(MovingObjectCandidate c, const core::CameraModel& camera,
                                        const YuyvView& image, const Markings& markings,
                                        const DetectionParams& params, std::string_view* why = nullptr) {
  const auto reject = [&](std::string_view reason) -> std::optional<DetectedRobot> {
    if (why) *why = reason;
    return std::nullopt;
  };
  const auto& rp = params.robots;
  const auto region_foot_v = foot_row(c, image, params);
  if (!region_foot_v) return reject("no carpet below the region (feet not in view)");
  c.v1 = static_cast<std::uint16_t>(*region_foot_v);
  // The carpet checks below and beside look at the region's own bottom.
  const MovingObjectCandidate region = c;
  // The foot point from the image: the candidate's foot column (the middle
  // of its lowest part: in a region of two robots, the nearer one's feet),
  // at the foot row, above the marking it may stand on.
  const Feet feet = feet_above_markings(c, *region_foot_v, camera, image, markings, params);
  c.v1 = static_cast<std::uint16_t>(feet.v);
  const auto ground = camera.pixel_to_ground(feet.u, feet.v + 0.5);
  if (!ground || region.v1 + 2 >= camera.height()) return reject("foot row not on the ground or at the image bottom");
  c.ground = *ground;
  const Eigen::Vector2d foot = c.ground.vec();
  if (foot.norm() > rp.max_range_mm || foot.norm() < 1.0) return reject("foot point out of range");
  const double fx = camera.intrinsics().fx;
  const double dist = camera_distance(camera, {foot.x(), foot.y(), 0.0});
  // Height in the image against a standing robot's at that distance.
  const auto head = camera.project(core::Point3<core::RobotFrame>(foot.x(), foot.y(), rp.height_mm));
  const auto sole = camera.ground_to_pixel(c.ground);
  if (!head || !sole) return reject("robot height does not project");
  const double expected_h = std::abs(sole->y() - head->y());
  const double ratio = box_height(c) / std::max(1.0, expected_h);
  // A region cut off at the image's top, or at the field boundary (the
  // preprocessing looks below it only, and a near robot's head rises above
  // it), can be shorter than a robot, never taller.
  const bool cut_at_top = c.v0 <= 1 || c.cuts_boundary != 0;
  if (ratio > rp.max_height_ratio) return reject("taller than a robot");
  if (!cut_at_top && ratio < rp.min_height_ratio) return reject("shorter than a robot");
  const double width_mm = box_width(c) * dist / fx;
  if (width_mm < rp.min_width_mm) return reject("narrower than a robot");
  if (width_mm > rp.max_width_mm) return reject("wider than a robot");
  if (!stands_on_field(region, image, params)) return reject("no carpet just below the feet");
  if (!carpet_beside(region, image, params)) return reject("no carpet beside the feet");
  if (shell_share(c, image, params) < rp.min_shell_share) return reject("too little of a robot's shell");
  if (static_cast<double>(c.black_share) > rp.max_black_share) return reject("too much black");

  DetectedRobot r;
  r.team = jersey_team(c, image, rp);
  // The foot point is the feet's front edge: the robot stands behind it.
  const Eigen::Vector2d centre = foot + rp.foot_offset_mm * foot.normalized();
  r.position = RobotPoint(centre);
  r.u0 = c.u0;
  r.v0 = c.v0;
  r.u1 = c.u1;
  r.v1 = c.v1;
  const double shape = std::clamp(1.0 - std::abs(std::log(cut_at_top ? 1.0 : ratio)), 0.0, 1.0);
  r.score = static_cast<float>(0.5 + 0.3 * shape + (r.team != 0 ? 0.2 : 0.0));
  if (static_cast<double>(r.score) < rp.min_score) return reject("score too low");
  r.measurement = measure(r.position, params.robot_noise, fx);
  return r;
}

/// The lowest row of column u in the candidate's box where an object stands
/// on the carpet (every second row: the lowest of three non-carpet samples
/// in a row, so that noise does not count), or nullopt if the column shows
/// carpet only.
std::optional<int> lowest_object_row(const MovingObjectCandidate& c, int u, const YuyvView& image,
                                     const DetectionParams& params) {
  int run = 0;
  for (int v = std::min<int>(c.v1, image.height - 1); v >= c.v0; v -= 2) {
    run = internal::is_field(image.at(u, v), params.color) ? 0 : run + 1;
    if (run == 3) return v + 4;
  }
  return std::nullopt;
}

/// A region of several robots, one behind the other, meets the carpet at
/// different rows: the nearer robot's feet lower in the image. Its columns
/// grouped by that row, every group as wide as a robot at its own distance
/// is a candidate of its own (the region's foot column finds only the
/// nearest robot). Empty when the region stands on one row.
std::vector<MovingObjectCandidate> split_by_feet(const MovingObjectCandidate& c, const core::CameraModel& camera,
                                                 const YuyvView& image, const DetectionParams& params) {
  if (!image.valid() || !c.ground_valid) return {};
  const double region_mm = box_width(c) * camera_distance(camera, {c.ground.x, c.ground.y, 0.0}) /
                           camera.intrinsics().fx;
  if (region_mm < params.robots.split_width_mm) return {};
  const int step = std::max(2, static_cast<int>(box_width(c)) / 32);
  // Feet of one robot stand within a few rows; a robot behind another
  // stands well above (far smaller steps are the carpet's perspective).
  const int tolerance = std::max(3, static_cast<int>(0.04 * box_height(c)));
  struct Group {
    int u0, u1;
    std::vector<int> rows;
  };
  std::vector<Group> groups;
  for (int u = c.u0; u <= c.u1; u += step) {
    const auto row = lowest_object_row(c, u, image, params);
    if (!row) continue;
    if (!groups.empty() && groups.back().u1 + 2 * step >= u && std::abs(*row - groups.back().rows.back()) <= tolerance) {
      groups.back().u1 = u;
      groups.back().rows.push_back(*row);
    } else {
      groups.push_back({u, u, {*row}});
    }
  }
  std::vector<MovingObjectCandidate> parts;
  for (auto& g : groups) {
    std::nth_element(g.rows.begin(), g.rows.begin() + static_cast<std::ptrdiff_t>(g.rows.size() / 2), g.rows.end());
    const int foot_v = g.rows[g.rows.size() / 2];
    const auto ground = camera.pixel_to_ground(0.5 * (g.u0 + g.u1), foot_v + 0.5);
    if (!ground) continue;
    const double dist = camera_distance(camera, {ground->x, ground->y, 0.0});
    if ((g.u1 - g.u0 + 1) * dist / camera.intrinsics().fx < params.robots.min_width_mm) continue;
    MovingObjectCandidate part = c;
    part.u0 = static_cast<std::uint16_t>(g.u0);
    part.u1 = static_cast<std::uint16_t>(g.u1);
    part.v1 = static_cast<std::uint16_t>(foot_v);
    part.foot = {0.5f * static_cast<float>(g.u0 + g.u1), static_cast<float>(foot_v)};
    parts.push_back(part);
  }
  if (parts.size() < 2) return {};
  return parts;
}

/// Fragments of one robot (legs, jersey, arms as separate regions) find the
/// same feet: keep the first.
bool duplicate(const DetectedRobot& r, const Detections& out) {
  for (std::uint32_t i = 0; i < out.robot_count; ++i) {
    const double d = (out.robots[i].position.vec() - r.position.vec()).norm();
    if (d < 150.0 + 0.1 * r.position.norm()) return true;
  }
  return false;
}

void add_post(Detections& out, const PostHit& hit, const core::CameraModel& camera, const DetectionParams& params) {
  if (out.landmark_count >= Detections::kMaxLandmarks) return;
  const auto ground = camera.pixel_to_ground(hit.u, hit.v);
  if (!ground) return;
  // The foot pixel is the post's front; its centre is a radius behind.
  const Eigen::Vector2d front = ground->vec();
  // Far away a pixel of the foot row is metres on the ground.
  if (front.norm() > params.goal_post.max_range_mm) return;
  const Eigen::Vector2d centre = front + 0.5 * params.goal_post.diameter_mm * front.normalized();
  // Two candidates (a post's sunlit and shaded sides) may both hold it.
  for (std::uint32_t i = 0; i < out.landmark_count; ++i) {
    const auto& l = out.landmarks[i];
    if (l.kind == LandmarkKind::goal_post && (l.position.vec() - centre).norm() < 2.0 * params.goal_post.diameter_mm) return;
  }
  DetectedLandmark& l = out.landmarks[out.landmark_count++];
  l.kind = LandmarkKind::goal_post;
  l.position = RobotPoint(centre);
  l.score = 0.8f;
  l.measurement = measure(l.position, params.landmark_noise, camera.intrinsics().fx);
}

}  // namespace

void detect_objects(const MovingObjectCandidates& candidates, const FieldBoundary& boundary,
                    const core::CameraModel& camera, const YuyvView& image, const DetectionParams& params,
                    Detections& out) {
  const std::size_t n = std::min<std::size_t>(candidates.count, MovingObjectCandidates::kMax);
  std::vector<char> used(n, 0);
  // The ball: the nearest candidate that is one. There is one ball in a
  // game, but not in a hall; the nearest is seen best, and clutter beyond
  // the carpet is far.
  std::optional<BallFound> nearest;
  std::size_t ball_index = n;
  for (std::size_t i = 0; i < n; ++i) {
    const auto found = ball_from(candidates.candidates[i], camera, image, params);
    if (found && (!nearest || found->ball.position.norm() < nearest->ball.position.norm())) {
      nearest = found;
      ball_index = i;
    }
  }
  out.ball = nearest ? nearest->ball : DetectedBall{};
  if (nearest && nearest->candidate_is_the_ball) used[ball_index] = 1;
  // Goal posts: white columns of a post's width in candidates cutting the boundary.
  if (image.valid()) {
    for (std::size_t i = 0; i < n; ++i) {
      const auto& c = candidates.candidates[i];
      if (used[i] || !could_hold_posts(c, params)) continue;
      const auto hits = posts_in(box_of(c), image, camera, params);
      for (const auto& hit : hits) add_post(out, hit, camera, params);
      // A region holding a post is the goal (perhaps with the net), not a robot.
      if (!hits.empty()) used[i] = 1;
    }
    // Posts at the carpet's far edge stand against what lies beyond it, in
    // the light and shade of a hall: white is looked for down to a shaded
    // post's brightness, and the checks' narrowness tells a wall or a
    // window behind.
    DetectionParams at_the_edge = params;
    at_the_edge.goal_post.white_y_min = params.goal_post.edge_white_y_min;
    at_the_edge.goal_post.min_rise_mm = params.goal_post.edge_min_rise_mm;
    at_the_edge.goal_post.narrow_column = true;
    for (const Box& window : post_windows_at_the_edge(boundary, image, at_the_edge)) {
      // White rising above a candidate that reaches the boundary there is
      // its own (a robot's shell, or a post the candidates' search saw).
      const int edge_v = window.v1 + params.goal_post.edge_probe_px;
      const bool on_a_candidate = std::any_of(candidates.candidates.begin(), candidates.candidates.begin() + n,
                                              [&](const MovingObjectCandidate& c) {
                                                return c.u0 <= window.u1 && c.u1 >= window.u0 &&
                                                       c.v0 <= edge_v + params.goal_post.edge_candidate_gap_px;
                                              });
      if (on_a_candidate) continue;
      for (const auto& hit : posts_in(window, image, camera, at_the_edge)) {
        // Its foot is at the edge: one further down stands on the carpet,
        // in front of the edge, where its candidate would have held it.
        const float edge = preprocessing::boundary_row_at(boundary, static_cast<float>(hit.u), image.height);
        if (std::abs(hit.v - static_cast<double>(edge)) <= params.goal_post.edge_foot_px) add_post(out, hit, camera, params);
      }
    }
  }
  out.robot_count = 0;
  const Markings markings = markings_of(out, params);
  for (std::size_t i = 0; i < n && out.robot_count < Detections::kMaxRobots; ++i) {
    if (used[i]) continue;
    const auto& c = candidates.candidates[i];
    const auto r = robot_from(c, camera, image, markings, params);
    if (r && !duplicate(*r, out)) out.robots[out.robot_count++] = *r;
    for (const auto& part : split_by_feet(c, camera, image, params)) {
      if (out.robot_count >= Detections::kMaxRobots) break;
      const auto behind = robot_from(part, camera, image, markings, params);
      if (behind && !duplicate(*behind, out)) out.robots[out.robot_count++] = *behind;
    }
  }
}

std::string_view robot_rejection(const MovingObjectCandidate& candidate, const core::CameraModel& camera,
                                 const YuyvView& image, const Detections& field_features,
                                 const DetectionParams& params) {
  std::string_view why;
  return robot_from(candidate, camera, image, markings_of(field_features, params), params, &why) ? std::string_view{}
                                                                                                  : why;
}

void detect(const LineCandidates& lines, const MovingObjectCandidates& objects, const FieldBoundary& boundary,
            const core::CameraModel& camera, const YuyvView& image, const DetectionParams& params, Detections& out) {
  out = Detections{};
  detect_field_features(lines, camera, image, params, out);
  detect_objects(objects, boundary, camera, image, params, out);
}

}  // namespace slat::perception::detection
