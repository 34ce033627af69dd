#pragma once
// The field's features as association matches measurements to them: its
// points by LandmarkKind (corners with their directions, the centre circle,
// the penalty marks, the goal posts) and its lines.
#include "slat/core/field.hpp"
#include "slat/perception/representations.hpp"

#include <Eigen/Core>

#include <array>
#include <vector>

namespace slat::perception::localization {

struct PointFeature {
  Eigen::Vector2d position;
  bool has_direction = false;
  double direction = 0.0;
  double direction_period = 0.0;  // 2 pi, or pi/2 for an X
};

struct LineFeature {
  Eigen::Vector2d a, direction, normal;
  double length;
};

class LandmarkMap {
 public:
  explicit LandmarkMap(const core::FieldModel& field);

  const std::vector<PointFeature>& points(LandmarkKind kind) const {
    return points_[static_cast<std::size_t>(kind)];
  }
  const std::vector<LineFeature>& lines() const { return lines_; }

 private:
  std::array<std::vector<PointFeature>, 6> points_;  // by LandmarkKind
  std::vector<LineFeature> lines_;
};

}  // namespace slat::perception::localization
