#include "slat/perception/localization/goal_clutter.hpp"

#include <Eigen/Eigenvalues>

#include <cmath>

namespace slat::perception::localization {

bool in_clutter(const core::FieldModel& field, const Eigen::Vector2d& at, const GoalClutterZone& zone) {
  const auto area = field.field_area();
  const double m = zone.beyond_field_mm;
  if (at.x() < area.x_min - m || at.x() > area.x_max + m || at.y() < area.y_min - m || at.y() > area.y_max + m) {
    return true;
  }
  const auto& posts = field.goal_posts();
  for (const auto& post : posts) {
    if (std::hypot(at.x() - post.position.x, at.y() - post.position.y) < zone.post_radius_mm) return true;
  }
  // In a goal behind its line, its frame included (a keeper in front of it stays).
  const double goal_half_width = std::abs(posts[0].position.y) + field.dimensions().goal_post_diameter;
  return std::abs(at.x()) > area.x_max + zone.behind_goal_line_mm && std::abs(at.y()) < goal_half_width;
}

/// A far detection's foot point is uncertain along the ray (a goal's net
/// seen from the other half lands half a metre in front of the goal line):
/// the goal's zone grows by twice its spread.
bool may_be_a_robot(const core::FieldModel& field, const BallMeasurement& at, const GoalClutterZone& clutter) {
  const double spread = 2.0 * std::sqrt(Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(at.covariance).eigenvalues().maxCoeff());
  GoalClutterZone zone = clutter;
  zone.post_radius_mm += spread;
  zone.behind_goal_line_mm -= spread;
  return !in_clutter(field, at.position, zone);
}

/// Lines and corners where the goal's frame lies are not the field's lines
/// (goal posts are measured: they are on the map). Nor is a line with an
/// end in a goal or beyond the field: detection joined a field line with the
/// net behind it (the net's white, projected to the ground, lies farther
/// out along the ray). Only its middle is checked against the posts: a goal
/// line seen up to a post is still the goal line.
bool on_the_map(const core::FieldModel& field, const GoalClutterZone& zone, const AugmentedEkf& ekf,
                const Observation& o) {
  const bool line_or_corner =
      o.kind == Observation::Kind::line || (o.kind == Observation::Kind::landmark && is_corner(o.landmark));
  if (!line_or_corner) return true;
  const Eigen::Vector2d a = on_field(ekf, o.observer, o.points[0]).position;
  if (o.point_count < 2) return !in_clutter(field, a, zone);
  const Eigen::Vector2d b = on_field(ekf, o.observer, o.points[1]).position;
  GoalClutterZone ends = zone;
  ends.post_radius_mm = 0.0;
  return !in_clutter(field, 0.5 * (a + b), zone) && !in_clutter(field, a, ends) && !in_clutter(field, b, ends);
}

}  // namespace slat::perception::localization
