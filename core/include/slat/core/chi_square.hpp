#pragma once
// Quantiles of the chi-square distribution that gates and consistency
// checks use, so that every module means the same bound.

namespace slat::core {

/// The 99 % quantile of chi-square with 3 degrees of freedom: a pose
/// (x, y, theta) whose squared Mahalanobis distance is below it lies within
/// the 99 % bound of its covariance.
inline constexpr double kChiSquare3Dof99 = 11.345;

/// The two-sided 99 % interval of chi-square with 3 degrees of freedom (the
/// 0.5 % and 99.5 % quantiles): a consistent filter's NEES lies inside it
/// in 99 % of the steps; below it, the covariance claims too little
/// confidence.
inline constexpr double kChiSquare3DofLow995 = 0.0717;
inline constexpr double kChiSquare3DofHigh995 = 12.838;

}  // namespace slat::core
