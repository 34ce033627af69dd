#pragma once
// Where the robot stands anew: the hypotheses of a (re)start from pose
// guesses, whether the estimate already stands at one of them, and, when
// the robot fell, was moved or lost track, the best estimate widened (and
// mirrored) with the poses near it that explain the keyframe as hypotheses
// of their own.
#include "slat/core/field.hpp"
#include "slat/perception/localization/augmented_ekf.hpp"
#include "slat/perception/localization/hypotheses.hpp"
#include "slat/perception/localization/initial_poses.hpp"
#include "slat/perception/localization/params.hpp"
#include "slat/perception/localization/view_cone.hpp"
#include "slat/perception/representations.hpp"

#include <cstddef>
#include <optional>
#include <vector>

namespace slat::perception::localization {

/// One hypothesis per guess (and per mirrored guess, with_mirror) of the own
/// robot `own_player` alone, each with the calibration if there is one; at
/// most max_hypotheses.
std::vector<Hypothesis> start_hypotheses(const std::vector<PoseGuess>& guesses, bool with_mirror,
                                         const std::optional<OdometryCalibration>& calibration, int own_player,
                                         std::size_t max_hypotheses);

/// Whether the own pose of `ekf` lies at one of the guesses (its error
/// within their 99 % bound).
bool stands_at_one_of(const AugmentedEkf& ekf, const std::vector<PoseGuess>& guesses);

/// The hypothesis `best` widened (relocalize_sigma_*), its weight and lost
/// streak reset; with_mirror, its mirror too.
std::vector<Hypothesis> widened(Hypothesis best, bool with_mirror, const AssociationParams& params);

/// Appends to `hypotheses` (front: the widened estimate) the poses near the
/// front one that explain the keyframe's detections, up to max_hypotheses.
void add_explanations_nearby(std::vector<Hypothesis>& hypotheses, const Detections& d, const ViewCone& view,
                             const LocalizationParams& params, const core::FieldModel& field,
                             const core::FieldRect& carpet);

}  // namespace slat::perception::localization
