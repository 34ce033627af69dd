#pragma once
// What a keyframe tells the teammates: its detections as range and bearing
// with covariance, the odometry since the previous message, and the own
// pose estimate (unknown, with a huge covariance, until localization lands).
#include <optional>

#include "slat/core/pose2d.hpp"
#include "slat/core/time.hpp"
#include "slat/net/team_measurement.hpp"
#include "slat/perception/representations.hpp"

namespace slat::perception {

/// Builds the outgoing team message of a keyframe. `odometry_since_last` is
/// the robot's motion since the previous message (nullopt: the first one).
net::TeamMeasurement team_message(const Detections& detections, core::Nanoseconds stamp_ns,
                                  const std::optional<core::OdometryDelta>& odometry_since_last,
                                  double entropy);

}  // namespace slat::perception
