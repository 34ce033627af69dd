#pragma once
// A rate limit shared by the walk and the motion engine.
#include <algorithm>

namespace slat::motion::internal {

/// current moved towards target by at most max_change.
inline double approach(double current, double target, double max_change) {
  return current + std::clamp(target - current, -max_change, max_change);
}

}  // namespace slat::motion::internal
