#pragma once
// A goal (its posts, and the net behind them) looks like robots to
// detection: upright and not green; its frame on the ground looks like
// lines. The world beyond the field border has no robots in play and no
// field lines. These say which measurements come from there.
#include "slat/core/field.hpp"
#include "slat/perception/localization/augmented_ekf.hpp"
#include "slat/perception/localization/ball_tracker.hpp"
#include "slat/perception/localization/observations.hpp"
#include "slat/perception/localization/params.hpp"

#include <Eigen/Core>

namespace slat::perception::localization {

/// Whether a field point lies in a goal's zone or beyond the field's.
bool in_clutter(const core::FieldModel& field, const Eigen::Vector2d& at, const GoalClutterZone& zone);

/// Whether a robot detection placed on the field may be a robot, not the
/// goal (the zone grows with the detection's spread).
bool may_be_a_robot(const core::FieldModel& field, const BallMeasurement& at, const GoalClutterZone& zone);

/// Whether a line or corner, seen from the observer of hypothesis `ekf`, may
/// be on the field's map (other observations are).
bool on_the_map(const core::FieldModel& field, const GoalClutterZone& zone, const AugmentedEkf& ekf,
                const Observation& o);

}  // namespace slat::perception::localization
