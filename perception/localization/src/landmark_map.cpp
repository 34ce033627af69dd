#include "slat/perception/localization/landmark_map.hpp"

#include "slat/core/angle.hpp"

namespace slat::perception::localization {

namespace {

LandmarkKind kind_of(core::CornerType t) {
  switch (t) {
    case core::CornerType::L: return LandmarkKind::l_corner;
    case core::CornerType::T: return LandmarkKind::t_corner;
    case core::CornerType::X: return LandmarkKind::x_corner;
  }
  return LandmarkKind::l_corner;
}

}  // namespace

LandmarkMap::LandmarkMap(const core::FieldModel& field) {
  for (const auto& c : field.corners()) {
    const double period = c.type == core::CornerType::X ? core::kPi / 2.0 : 2.0 * core::kPi;
    points_[static_cast<std::size_t>(kind_of(c.type))].push_back({c.position.vec(), true, c.direction, period});
    // A T whose stem detection saw run on past the bar (into a goal's net,
    // seen from inside the goal) is detected as an X: an X may be a T, its
    // direction then known up to quarter turns like an X's.
    if (c.type == core::CornerType::T) {
      points_[static_cast<std::size_t>(LandmarkKind::x_corner)].push_back(
          {c.position.vec(), true, c.direction, core::kPi / 2.0});
    }
  }
  points_[static_cast<std::size_t>(LandmarkKind::centre_circle)].push_back(
      {field.centre_circle().centre.vec(), false, 0.0, 0.0});
  for (const auto& m : field.penalty_marks()) {
    points_[static_cast<std::size_t>(LandmarkKind::penalty_mark)].push_back({m.vec(), false, 0.0, 0.0});
  }
  for (const auto& p : field.goal_posts()) {
    points_[static_cast<std::size_t>(LandmarkKind::goal_post)].push_back({p.position.vec(), false, 0.0, 0.0});
  }
  for (const auto& l : field.lines()) {
    const Eigen::Vector2d d = l.segment.direction();
    lines_.push_back({l.segment.a.vec(), d, Eigen::Vector2d(-d.y(), d.x()), l.segment.length()});
  }
}

}  // namespace slat::perception::localization
