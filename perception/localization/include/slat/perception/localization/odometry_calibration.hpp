#pragma once
// The own odometry's calibration as the localizer keeps it (the filter's
// calibration block, augmented_ekf.hpp): it belongs to the robot, not to
// where it stands, so it outlives a new start; it changes slowly, so it
// takes a little noise every step; the teammates are told the odometry as
// it corrects it; and the world model reports it.
#include "slat/core/pose2d.hpp"
#include "slat/perception/localization/augmented_ekf.hpp"
#include "slat/perception/localization/hypotheses.hpp"
#include "slat/perception/localization/params.hpp"
#include "slat/perception/world_model.hpp"

#include <Eigen/Core>

#include <optional>
#include <vector>

namespace slat::perception::localization {

/// What a new start's filters begin with: the best hypothesis's
/// calibration (hypotheses best first, maybe none yet), or the prior
/// (nullopt: calibration off).
std::optional<OdometryCalibration> calibration_for_restart(const OdometryCalibrationParams& params,
                                                           const std::vector<Hypothesis>& hypotheses);

/// The calibration's random walk over dt.
Eigen::Matrix4d calibration_noise(const OdometryCalibrationParams& params, double dt);

/// The odometry as the filter's calibration corrects it (as it is: none).
core::OdometryDelta corrected_odometry(const AugmentedEkf& ekf, const core::OdometryDelta& delta);

/// The filter's calibration for the world model (left invalid: none).
void report_calibration(const AugmentedEkf& ekf, OdometryCalibrationEstimate& out);

}  // namespace slat::perception::localization
