#pragma once
// Angles in radians. Every stored heading is kept in (-pi, pi] so that two
// poses that mean the same heading also compare equal.
#include <cmath>
#include <numbers>

namespace slat::core {

inline constexpr double kPi = std::numbers::pi;

/// Maps any angle to (-pi, pi]. std::remainder is exact, so repeated
/// normalisation never drifts; its -pi result is folded onto +pi.
inline double normalize_angle(double angle) noexcept {
  const double r = std::remainder(angle, 2.0 * kPi);
  return r <= -kPi ? r + 2.0 * kPi : r;
}

/// The signed shortest rotation from `from` to `to`, in (-pi, pi].
inline double angle_difference(double to, double from) noexcept {
  return normalize_angle(to - from);
}

constexpr double deg_to_rad(double degrees) noexcept { return degrees * kPi / 180.0; }
constexpr double rad_to_deg(double radians) noexcept { return radians * 180.0 / kPi; }

}  // namespace slat::core
