#pragma once
// Quantiles of the chi-square distribution that gates and consistency
// checks use, so that every module means the same bound.

namespace slat::core {

/// The 99 % quantile of chi-square with 3 degrees of freedom: a pose
/// (x, y, theta) whose squared Mahalanobis distance is below it lies within
/// the 99 % bound of its covariance.
inline constexpr double kChiSquare3Dof99 = 11.345;

}  // namespace slat::core
