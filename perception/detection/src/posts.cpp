// Goal posts: white columns of a post's width that rise from the carpet to
// the goal's height, in the candidates that cut the field boundary and along
// the boundary where a hall's carpet ends behind the goal.
#include "objects.hpp"

#include "slat/perception/preprocessing/preprocessing.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <span>
#include <vector>

namespace slat::perception::detection {
namespace {

using internal::Box;
using internal::box_of;
using internal::camera_distance;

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

/// Posts at the carpet's far edge stand against what lies beyond it, in
/// the light and shade of a hall: white is looked for down to a shaded
/// post's brightness, and the checks' narrowness tells a wall or a
/// window behind.
void posts_at_the_edge(std::span<const MovingObjectCandidate> candidates, const FieldBoundary& boundary,
                       const core::CameraModel& camera, const YuyvView& image, const DetectionParams& params,
                       Detections& out) {
  DetectionParams at_the_edge = params;
  at_the_edge.goal_post.white_y_min = params.goal_post.edge_white_y_min;
  at_the_edge.goal_post.min_rise_mm = params.goal_post.edge_min_rise_mm;
  at_the_edge.goal_post.narrow_column = true;
  for (const Box& window : post_windows_at_the_edge(boundary, image, at_the_edge)) {
    // White rising above a candidate that reaches the boundary there is
    // its own (a robot's shell, or a post the candidates' search saw).
    const int edge_v = window.v1 + params.goal_post.edge_probe_px;
    const bool on_a_candidate = std::any_of(candidates.begin(), candidates.end(),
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

}  // namespace

namespace internal {

void detect_posts(CandidatesLeft& candidates, const FieldBoundary& boundary, const core::CameraModel& camera,
                  const YuyvView& image, const DetectionParams& params, Detections& out) {
  // Goal posts: white columns of a post's width in candidates cutting the boundary.
  for (std::size_t i = 0; i < candidates.all.size(); ++i) {
    const auto& c = candidates.all[i];
    if (candidates.used[i] || !could_hold_posts(c, params)) continue;
    const auto hits = posts_in(box_of(c), image, camera, params);
    for (const auto& hit : hits) add_post(out, hit, camera, params);
    // A region holding a post is the goal (perhaps with the net), not a robot.
    if (!hits.empty()) candidates.used[i] = 1;
  }
  posts_at_the_edge(candidates.all, boundary, camera, image, params, out);
}

}  // namespace internal
}  // namespace slat::perception::detection
