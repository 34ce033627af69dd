#pragma once
// A hypothesis's moving-object tracks (opponents, robots of unknown team):
// each an IMM of a standing and a constant-velocity model (object_models.hpp)
// whose moving estimate is the track's block of the EKF, with log-odds of
// being real. Started by a robot detection that no robot or track explains,
// hit by the detections associated with it, missed when in a view that did
// not see it, and removed when they fall too low or are gone.
#include "slat/core/field.hpp"
#include "slat/core/time.hpp"
#include "slat/perception/localization/hypotheses.hpp"
#include "slat/perception/localization/object_models.hpp"
#include "slat/perception/localization/observations.hpp"
#include "slat/perception/localization/params.hpp"
#include "slat/perception/localization/view_cone.hpp"

#include <Eigen/Core>

#include <cstddef>
#include <cstdint>

namespace slat::perception::localization {

/// A track's moving model: its block of the EKF.
MovingEstimate moving_model(const AugmentedEkf& ekf, int object);
/// A track's two models combined (what it tells: the output, its place).
MovingEstimate track_estimate(const Hypothesis& h, std::size_t track);

/// Every track's two models over dt: the standing one's step, then the EKF's
/// constant-velocity prediction.
void predict_tracks(Hypothesis& h, double dt, const ObjectModelParams& standing_step, double accel_sigma);

/// Removes the tracks that are gone after a prediction over dt: below even
/// odds for too long, unhit for too long, too uncertain, off the carpet, or
/// a stale duplicate of a fresher track (within `gate`). Returns how many.
std::size_t remove_lost_tracks(Hypothesis& h, double dt, const TrackParams& params, double gate,
                               const core::FieldRect& carpet);

/// Tracks in the view of robot `observer` (0: this one) that this update
/// did not hit lose log-odds.
void miss_unseen_tracks(Hypothesis& h, int observer, const ViewCone& view, const TrackParams& params);

/// Whether a track lies within min_distance_mm of field point `at`.
bool next_to_a_track(const Hypothesis& h, const Eigen::Vector2d& at, double min_distance_mm);

/// A new track `id` from robot observation `o` (not of the own team).
void start_track(Hypothesis& h, const Observation& o, std::uint32_t id, core::Nanoseconds stamp,
                 const TrackParams& tracks, const MovingObjectParams& moving);

/// Track t was hit by a detection at `stamp`.
void count_hit(Track& t, core::Nanoseconds stamp, const TrackParams& params);

}  // namespace slat::perception::localization
