// Robots from the moving-object candidates: a standing NAO's height and
// width at its feet' distance, on the carpet, white shell, team from the
// jersey; regions of several robots split by their feet (robot_feet.cpp).
#include "robot_feet.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <string_view>

namespace slat::perception::detection {
namespace {

using internal::Box;
using internal::box_height;
using internal::box_of;
using internal::box_width;
using internal::camera_distance;
using internal::Feet;
using internal::feet_above_markings;
using internal::foot_row;
using internal::Markings;
using internal::markings_of;
using internal::split_by_feet;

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

/// Fragments of one robot (legs, jersey, arms as separate regions) find the
/// same feet: keep the first.
bool duplicate(const DetectedRobot& r, const Detections& out) {
  for (std::uint32_t i = 0; i < out.robot_count; ++i) {
    const double d = (out.robots[i].position.vec() - r.position.vec()).norm();
    if (d < 150.0 + 0.1 * r.position.norm()) return true;
  }
  return false;
}

}  // namespace

namespace internal {

void detect_robots(const CandidatesLeft& candidates, const core::CameraModel& camera, const YuyvView& image,
                   const DetectionParams& params, Detections& out) {
  const std::size_t n = candidates.all.size();
  out.robot_count = 0;
  const Markings markings = markings_of(out, params);
  for (std::size_t i = 0; i < n && out.robot_count < Detections::kMaxRobots; ++i) {
    if (candidates.used[i]) continue;
    const auto& c = candidates.all[i];
    const auto r = robot_from(c, camera, image, markings, params);
    if (r && !duplicate(*r, out)) out.robots[out.robot_count++] = *r;
    for (const auto& part : split_by_feet(c, camera, image, params)) {
      if (out.robot_count >= Detections::kMaxRobots) break;
      const auto behind = robot_from(part, camera, image, markings, params);
      if (behind && !duplicate(*behind, out)) out.robots[out.robot_count++] = *behind;
    }
  }
}

}  // namespace internal

std::string_view robot_rejection(const MovingObjectCandidate& candidate, const core::CameraModel& camera,
                                 const YuyvView& image, const Detections& field_features,
                                 const DetectionParams& params) {
  std::string_view why;
  return robot_from(candidate, camera, image, markings_of(field_features, params), params, &why) ? std::string_view{}
                                                                                                  : why;
}

}  // namespace slat::perception::detection
