#pragma once
// Kicks as the ball tracker's control input (BallParams::OwnKick): the own
// kick, when the ball lies in front of the kicking foot, and a teammate's
// reported kick, when our ball lay within its reach.
#include "slat/core/time.hpp"
#include "slat/net/team_measurement.hpp"
#include "slat/perception/localization/augmented_ekf.hpp"
#include "slat/perception/localization/ball_tracker.hpp"
#include "slat/perception/localization/params.hpp"

#include <optional>

namespace slat::perception::localization {

/// The own kick at `stamp` with the left or the right foot, by the own
/// pose of `ekf`: along its heading at the kick's speed; nullopt when the
/// ball does not lie in front of that foot.
std::optional<BallKick> own_kick_of(const AugmentedEkf& ekf, const BallTracker& ball, core::Nanoseconds stamp,
                                    bool left_foot, const BallParams::OwnKick& kick);

/// Whether our ball lay within reach of the robot in `slot` at a teammate's kick.
bool kicked_by(const AugmentedEkf& ekf, int slot, const BallTracker& ball, core::Nanoseconds kick_stamp,
               const BallParams::OwnKick& kick);

/// The kick a teammate's message reports, as it took it itself (its
/// velocity in the field).
BallKick reported_kick(const net::TeamMeasurement& m);

}  // namespace slat::perception::localization
