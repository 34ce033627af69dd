#pragma once
// What a keyframe tells the teammates: its detections as range and bearing
// with covariance, the odometry since the previous message, and the own
// pose estimate of localization (unknown, with a huge covariance, while it
// has none).
#include <optional>

#include "slat/core/pose2d.hpp"
#include "slat/core/time.hpp"
#include "slat/net/team_measurement.hpp"
#include "slat/perception/localization/ball_tracker.hpp"
#include "slat/perception/localization/view_cone.hpp"
#include "slat/perception/representations.hpp"
#include "slat/perception/world_model.hpp"

namespace slat::perception {

/// Builds the outgoing team message of a keyframe. `odometry_since_last` is
/// the robot's motion since the previous message (nullopt: the first one);
/// `own` the pose localization gives for the keyframe (invalid: unknown).
net::TeamMeasurement team_message(const Detections& detections, core::Nanoseconds stamp_ns,
                                  const std::optional<core::OdometryDelta>& odometry_since_last,
                                  double entropy, const PoseEstimate& own = {});

/// Tells the teammates of the own kick: when, and the velocity (field
/// frame) the ball left with, with its covariance.
void add_kick(net::TeamMeasurement& m, const localization::BallKick& kick);

/// Tells the teammates what the keyframe's camera covered, so that their
/// tracks there which none of its robot measurements hit count a miss.
void add_view(net::TeamMeasurement& m, const localization::ViewCone& view);

}  // namespace slat::perception
