// Where a robot's feet are in the image: the row where it meets the carpet
// (above a field marking it stands on), and the feet of several robots one
// behind the other in one region.
#include "robot_feet.hpp"

#include "slat/core/segment.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

namespace slat::perception::detection::internal {
namespace {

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

}  // namespace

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

Markings markings_of(const Detections& found, const DetectionParams& params) {
  Markings m;
  m.lines = std::span<const DetectedLine>(found.lines.data(), std::min<std::size_t>(found.line_count, Detections::kMaxLines));
  for (std::uint32_t i = 0; i < std::min<std::size_t>(found.landmark_count, Detections::kMaxLandmarks); ++i) {
    if (found.landmarks[i].kind == LandmarkKind::centre_circle) m.circle_centre = found.landmarks[i].position;
  }
  m.circle_radius_mm = params.circle.radius_mm;
  return m;
}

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

}  // namespace slat::perception::detection::internal
