#pragma once
// Monotonic time, shared by every process on a host: CLOCK_MONOTONIC is
// system-wide, so stamps written by one process compare with another's.
#include <cstdint>

namespace slat::core {

using Nanoseconds = std::int64_t;

inline constexpr Nanoseconds kNanosPerSecond = 1'000'000'000;
inline constexpr Nanoseconds kNanosPerMilli = 1'000'000;

/// Monotonic clock in nanoseconds (CLOCK_MONOTONIC).
Nanoseconds monotonic_ns() noexcept;

/// Wall clock in nanoseconds since the Unix epoch (for run folder names and logs).
Nanoseconds wall_ns() noexcept;

constexpr double to_seconds(Nanoseconds ns) noexcept { return static_cast<double>(ns) * 1e-9; }
constexpr Nanoseconds from_seconds(double s) noexcept {
  return static_cast<Nanoseconds>(s * 1e9);
}

}  // namespace slat::core
