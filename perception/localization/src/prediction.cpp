#include "slat/perception/localization/prediction.hpp"

#include "slat/perception/localization/initial_poses.hpp"
#include "slat/perception/localization/odometry_calibration.hpp"
#include "slat/perception/localization/tracks.hpp"

#include <cmath>

namespace slat::perception::localization {

Eigen::Matrix3d odometry_noise(const OdometryNoise& noise, const core::OdometryDelta& delta, double dt) {
  const auto sigma = odometry_sigma(noise, delta, dt);
  return pose_covariance(sigma.translation_mm, sigma.translation_mm, sigma.rotation_rad);
}

PredictionStep prediction_step(const LocalizationParams& params, const core::OdometryDelta& delta, double dt) {
  const auto& mo = params.moving_objects;
  const auto& tm = params.teammates;
  PredictionStep step;
  step.delta = delta;
  step.dt = dt;
  step.own_noise = odometry_noise(params.odometry, delta, dt);
  step.teammate_walk = pose_covariance(tm.walk_sigma_mm_per_sqrt_s, tm.walk_sigma_mm_per_sqrt_s,
                                       tm.turn_sigma_rad_per_sqrt_s) * dt;
  step.standing.switch_probability = 1.0 - std::exp(-mo.switch_rate_per_s * dt);
  step.standing.stationary_variance = mo.stationary_sigma_mm_per_sqrt_s * mo.stationary_sigma_mm_per_sqrt_s * dt;
  step.standing.min_probability = mo.min_model_probability;
  step.accel_sigma = mo.accel_sigma_mm_s2;
  step.calibration_noise = calibration_noise(params.odometry.calibration, dt);
  return step;
}

void predict_hypothesis(Hypothesis& h, const PredictionStep& step) {
  h.ekf.predict_odometry(0, step.delta, step.own_noise);
  h.ekf.add_calibration_noise(step.calibration_noise);
  for (int r = 1; r < h.ekf.robot_count(); ++r) h.ekf.add_robot_noise(r, step.teammate_walk);
  predict_tracks(h, step.dt, step.standing, step.accel_sigma);
}

}  // namespace slat::perception::localization
