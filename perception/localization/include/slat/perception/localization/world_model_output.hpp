#pragma once
// What the localizer reports: the WorldModel of its best hypothesis (own
// pose, odometry calibration, teammates, the tracks worth reporting, the
// ball, a summary of every hypothesis) and the filter statistics that the
// own keyframes feed.
#include "slat/core/time.hpp"
#include "slat/perception/localization/ball_tracker.hpp"
#include "slat/perception/localization/hypotheses.hpp"
#include "slat/perception/localization/teammates.hpp"
#include "slat/perception/world_model.hpp"

#include <array>
#include <vector>

namespace slat::perception::localization {

/// hypotheses: best first; mates: by player - 1; tracks below
/// report_min_log_odds are left out.
WorldModel make_world_model(core::Nanoseconds stamp, const std::vector<Hypothesis>& hypotheses,
                            const BallTracker& ball, const std::array<TeammateBook, WorldModel::kMaxTeammates>& mates,
                            const FilterStatistics& statistics, double report_min_log_odds);

/// An own keyframe's update, as the best hypothesis tallied it.
void count_keyframe(FilterStatistics& statistics, const UpdateTally& tally);

}  // namespace slat::perception::localization
