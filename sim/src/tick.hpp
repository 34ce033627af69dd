#pragma once
// The world's tick: 100 Hz of sim time (motion's rate without LoLA).
#include "slat/core/time.hpp"

namespace slat::sim {

inline constexpr double kTickHz = 100;
inline constexpr double kTick_s = 1.0 / kTickHz;
inline constexpr auto kTickNs = static_cast<core::Nanoseconds>(1e9 / kTickHz);

}  // namespace slat::sim
