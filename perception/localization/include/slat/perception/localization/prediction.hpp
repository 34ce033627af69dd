#pragma once
// Every frame's prediction of every hypothesis by the odometry since the
// previous frame: the own robot by the odometry (its calibration taking a
// little noise), the teammates by a random walk (their own odometry comes
// with their messages), the tracks by their two motion models.
#include "slat/core/pose2d.hpp"
#include "slat/perception/localization/hypotheses.hpp"
#include "slat/perception/localization/object_models.hpp"
#include "slat/perception/localization/params.hpp"

#include <Eigen/Core>

namespace slat::perception::localization {

/// The odometry's noise over a step of dt seconds (robot frame).
Eigen::Matrix3d odometry_noise(const OdometryNoise& noise, const core::OdometryDelta& delta, double dt);

/// One step's prediction, the same for every hypothesis.
struct PredictionStep {
  core::OdometryDelta delta;
  double dt = 0.0;
  Eigen::Matrix3d own_noise;       // of the own odometry
  Eigen::Matrix3d teammate_walk;   // a teammate's motion we do not know
  ObjectModelParams standing;      // the tracks' standing model
  double accel_sigma = 0.0;        // the tracks' constant-velocity model
  Eigen::Matrix4d calibration_noise;
};

PredictionStep prediction_step(const LocalizationParams& params, const core::OdometryDelta& delta, double dt);

void predict_hypothesis(Hypothesis& h, const PredictionStep& step);

}  // namespace slat::perception::localization
