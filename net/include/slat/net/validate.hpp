#pragma once
// Checks of an incoming team message before it may reach the team board.
#include <cstdint>
#include <optional>

#include "slat/net/board.hpp"

namespace slat::net {

struct Identity {
  std::int32_t team = 1;
  std::int32_t player = 1;
  std::int32_t players = 5;  // teammates are 1..players
};

struct StampLimits {
  std::int64_t max_age_ns = 2'000'000'000;
  std::int64_t max_future_ns = 200'000'000;
};

/// Values a message must keep to (a field of 9 x 6 m plus its surroundings).
inline constexpr double kMaxCoordinateMm = 8000;
inline constexpr double kMaxRangeMm = 15000;
inline constexpr double kMaxOdometryStepMm = 5000;
inline constexpr double kMaxVariance = 1e8;
inline constexpr double kMaxEntropy = 1000;
inline constexpr double kMaxKickSpeedMmS = 10000;
inline constexpr std::int64_t kMaxKickAgeNs = 2'500'000'000;  // a kick before its message, at most this

/// True when every number is finite and in range and every count within its bound.
bool values_valid(const TeamMeasurement& m);
/// The reason to reject `m` received at `now_ns`, or nullopt if it may pass
/// (duplicates are the tracker's business).
std::optional<RejectReason> check_message(const TeamMeasurement& m, const Identity& self,
                                          const StampLimits& limits, std::int64_t now_ns);

}  // namespace slat::net
