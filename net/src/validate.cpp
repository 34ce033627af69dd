#include "slat/net/validate.hpp"

#include <cmath>
#include <limits>
#include <numbers>
#include <span>

namespace slat::net {

namespace {

bool within(double v, double limit) { return std::isfinite(v) && std::abs(v) <= limit; }
bool variance_ok(double v) { return std::isfinite(v) && v >= 0 && v <= kMaxVariance; }
constexpr double kAngleLimit = 2 * std::numbers::pi;

/// a - b without overflow: a stamp from the wire may be any 64-bit number.
std::int64_t saturating_difference(std::int64_t a, std::int64_t b) {
  std::int64_t d = 0;
  if (__builtin_sub_overflow(a, b, &d)) {
    return a > b ? std::numeric_limits<std::int64_t>::max() : std::numeric_limits<std::int64_t>::min();
  }
  return d;
}

bool measurement_valid(const RangeBearing& r) {
  return r.kind <= kMaxMeasurementKind && std::isfinite(r.range_mm) && r.range_mm >= 0 &&
         r.range_mm <= kMaxRangeMm && within(r.bearing_rad, std::numbers::pi + 1e-3) &&
         variance_ok(r.covariance[0]) && within(r.covariance[1], kMaxVariance) && variance_ok(r.covariance[2]);
}

bool measurements_valid(std::span<const RangeBearing> all, std::uint32_t count) {
  if (count > all.size()) return false;
  for (std::uint32_t i = 0; i < count; ++i) {
    if (!measurement_valid(all[i])) return false;
  }
  return true;
}

bool pose_valid(const TeamMeasurement& m) {
  if (!within(m.pose_x_mm, kMaxCoordinateMm) || !within(m.pose_y_mm, kMaxCoordinateMm) ||
      !within(m.pose_theta_rad, kAngleLimit)) {
    return false;
  }
  for (std::size_t i = 0; i < 3; ++i) {
    if (!variance_ok(m.pose_covariance[i * 4])) return false;
  }
  for (const double c : m.pose_covariance) {
    if (!within(c, kMaxVariance)) return false;
  }
  return true;
}

bool odometry_valid(const TeamMeasurement& m) {
  return within(m.odom_dx_mm, kMaxOdometryStepMm) && within(m.odom_dy_mm, kMaxOdometryStepMm) &&
         within(m.odom_dtheta_rad, 4 * std::numbers::pi);
}

/// No kick, or one before the message (by at most kMaxKickAgeNs) at a
/// ball's speed with a covariance.
bool kick_valid(const TeamMeasurement& m) {
  if (m.kick_stamp_ns == 0) return true;
  const std::int64_t age = saturating_difference(m.stamp_ns, m.kick_stamp_ns);
  const auto& c = m.kick_velocity_covariance;
  return age >= 0 && age <= kMaxKickAgeNs && within(m.kick_vx_mm_s, kMaxKickSpeedMmS) &&
         within(m.kick_vy_mm_s, kMaxKickSpeedMmS) && variance_ok(c[0]) && within(c[1], kMaxVariance) &&
         variance_ok(c[2]);
}

/// No view (range 0), or a cone of at most a half turn each side, out to at
/// most a measurement's range.
bool view_valid(const TeamMeasurement& m) {
  if (m.view_range_mm == 0) return true;
  return std::isfinite(m.view_range_mm) && m.view_range_mm > 0 && m.view_range_mm <= kMaxRangeMm &&
         within(m.view_bearing_rad, kAngleLimit) && std::isfinite(m.view_half_angle_rad) &&
         m.view_half_angle_rad >= 0 && m.view_half_angle_rad <= std::numbers::pi;
}

}  // namespace

bool values_valid(const TeamMeasurement& m) {
  return pose_valid(m) && odometry_valid(m) && m.keyframe <= 1 && std::isfinite(m.entropy) &&
         m.entropy >= 0 && m.entropy <= kMaxEntropy && measurements_valid(m.landmarks, m.landmark_count) &&
         measurements_valid(m.robots, m.robot_count) &&
         measurements_valid(m.moving_objects, m.moving_object_count) &&
         measurements_valid(m.ball, m.ball_count) && kick_valid(m) && view_valid(m);
}

std::optional<RejectReason> check_message(const TeamMeasurement& m, const Identity& self,
                                          const StampLimits& limits, std::int64_t now_ns) {
  if (m.team != self.team) return RejectReason::foreign_team;
  if (m.player == self.player) return RejectReason::own_echo;
  if (m.player < 1 || m.player > self.players || m.player > kMaxPlayers) return RejectReason::unknown_player;
  if (!values_valid(m)) return RejectReason::invalid_value;
  const std::int64_t ahead_ns = saturating_difference(m.stamp_ns, now_ns);
  if (ahead_ns > limits.max_future_ns) return RejectReason::from_future;
  if (ahead_ns < -limits.max_age_ns) return RejectReason::too_old;
  return std::nullopt;
}

}  // namespace slat::net
