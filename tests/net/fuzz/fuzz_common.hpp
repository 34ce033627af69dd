#pragma once
// What every fuzz target checks of a message a decoder accepted: validation
// runs on it without trouble, and a message validation passes never carries
// a value outside the protocol's ranges.
#include <cmath>
#include <cstdlib>

#include "slat/net/validate.hpp"

namespace slat::net::fuzz {

constexpr std::int64_t kNow = 3'600'000'000'000;

inline void require(bool ok) {
  if (!ok) std::abort();
}

inline void check_accepted(const TeamMeasurement& m) {
  const Identity self{m.team, 1, 7};
  const auto reason = check_message(m, self, StampLimits{}, kNow);
  if (reason) return;
  require(std::isfinite(m.pose_x_mm) && std::abs(m.pose_x_mm) <= kMaxCoordinateMm);
  require(m.landmark_count <= TeamMeasurement::kMaxLandmarks && m.robot_count <= TeamMeasurement::kMaxRobots &&
          m.moving_object_count <= TeamMeasurement::kMaxMovingObjects && m.ball_count <= TeamMeasurement::kMaxBalls);
  require(m.player >= 2 && m.player <= kMaxPlayers);
}

}  // namespace slat::net::fuzz
