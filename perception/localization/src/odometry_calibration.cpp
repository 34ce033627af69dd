#include "slat/perception/localization/odometry_calibration.hpp"

#include <cmath>
#include <cstddef>

namespace slat::perception::localization {

std::optional<OdometryCalibration> calibration_for_restart(const OdometryCalibrationParams& cp,
                                                           const std::vector<Hypothesis>& hypotheses) {
  if (!cp.enabled) return std::nullopt;
  if (!hypotheses.empty() && hypotheses.front().ekf.calibrated()) return hypotheses.front().ekf.odometry_calibration();
  OdometryCalibration prior;
  const double scale = cp.scale_sigma * cp.scale_sigma;
  prior.covariance.diagonal() << scale, scale, scale, cp.drift_sigma_rad_per_m * cp.drift_sigma_rad_per_m;
  return prior;
}

Eigen::Matrix4d calibration_noise(const OdometryCalibrationParams& cp, double dt) {
  const double change = cp.change_per_sqrt_s;
  return Eigen::Matrix4d::Identity() * (change * change * dt);
}

core::OdometryDelta corrected_odometry(const AugmentedEkf& ekf, const core::OdometryDelta& delta) {
  return ekf.calibrated() ? ekf.odometry_calibration().corrected(delta) : delta;
}

void report_calibration(const AugmentedEkf& ekf, OdometryCalibrationEstimate& out) {
  if (!ekf.calibrated()) return;
  const OdometryCalibration c = ekf.odometry_calibration();
  out.valid = 1;
  out.forward_scale = static_cast<float>(c.mean[OdometryCalibration::kForwardScale]);
  out.lateral_scale = static_cast<float>(c.mean[OdometryCalibration::kLateralScale]);
  out.turn_scale = static_cast<float>(c.mean[OdometryCalibration::kTurnScale]);
  out.drift_rad_per_m = static_cast<float>(c.mean[OdometryCalibration::kDriftRadPerM]);
  for (int i = 0; i < 4; ++i) out.sigma[static_cast<std::size_t>(i)] = static_cast<float>(std::sqrt(c.covariance(i, i)));
}

}  // namespace slat::perception::localization
