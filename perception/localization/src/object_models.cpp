#include "slat/perception/localization/object_models.hpp"

#include <Eigen/Cholesky>
#include <Eigen/LU>

#include <algorithm>
#include <cmath>

namespace slat::perception::localization {

double gaussian_log_likelihood(const Eigen::Vector2d& y, const Eigen::Matrix2d& S) {
  const Eigen::LLT<Eigen::Matrix2d> llt(S);
  return -0.5 * (y.dot(llt.solve(y)) + std::log(S.determinant()));
}

WhiteAccelerationNoise white_acceleration_noise(double dt, double accel_sigma) {
  const double q = accel_sigma * accel_sigma;  // mm^2/s^3: per second of dt
  return {q * dt * dt * dt / 3.0, q * dt * dt / 2.0, q * dt};
}

namespace {

double clamp_probability(double p, double min_probability) {
  return std::clamp(p, min_probability, 1.0 - min_probability);
}

}  // namespace

void predict_standing(double& p_moving, StandingEstimate& standing, const MovingEstimate& moving,
                      const ObjectModelParams& params) {
  const double s = params.switch_probability;
  const double predicted_standing = p_moving * s + (1.0 - p_moving) * (1.0 - s);
  // Of the objects that stand now, this share moved a step ago: the standing
  // estimate starts from theirs as much.
  const double from_moving = predicted_standing > 0.0 ? p_moving * s / predicted_standing : 0.0;
  const Eigen::Vector2d moving_position = moving.state.head<2>();
  const Eigen::Vector2d mixed = (1.0 - from_moving) * standing.position + from_moving * moving_position;
  const Eigen::Vector2d d_standing = standing.position - mixed;
  const Eigen::Vector2d d_moving = moving_position - mixed;
  standing.covariance = (1.0 - from_moving) * (standing.covariance + d_standing * d_standing.transpose()) +
                        from_moving * (moving.covariance.topLeftCorner<2, 2>() + d_moving * d_moving.transpose());
  standing.covariance += Eigen::Matrix2d::Identity() * params.stationary_variance;
  standing.position = mixed;
  p_moving = clamp_probability(1.0 - predicted_standing, params.min_probability);
}

void update_standing(double& p_moving, StandingEstimate& standing, const MovingEstimate& moving_predicted,
                     const Eigen::Vector2d& z, const Eigen::Matrix2d& R, double min_probability) {
  const Eigen::Matrix2d S_moving = moving_predicted.covariance.topLeftCorner<2, 2>() + R;
  const Eigen::Matrix2d S_standing = standing.covariance + R;
  const double ll_moving = gaussian_log_likelihood(z - moving_predicted.state.head<2>(), S_moving);
  const double ll_standing = gaussian_log_likelihood(z - standing.position, S_standing);
  const double odds_standing =
      (1.0 - p_moving) / p_moving * std::exp(std::clamp(ll_standing - ll_moving, -50.0, 50.0));
  p_moving = clamp_probability(1.0 / (1.0 + odds_standing), min_probability);

  const Eigen::Matrix2d K = standing.covariance * S_standing.inverse();
  standing.position += K * (z - standing.position);
  standing.covariance = (Eigen::Matrix2d::Identity() - K) * standing.covariance;
  standing.covariance = (0.5 * (standing.covariance + standing.covariance.transpose())).eval();
}

MovingEstimate combined_estimate(double p_moving, const StandingEstimate& standing, const MovingEstimate& moving) {
  const double p_standing = 1.0 - p_moving;
  const Eigen::Vector2d moving_position = moving.state.head<2>();
  MovingEstimate out = moving;
  const Eigen::Vector2d position = p_moving * moving_position + p_standing * standing.position;
  const Eigen::Vector2d d_moving = moving_position - position;
  const Eigen::Vector2d d_standing = standing.position - position;
  out.state.head<2>() = position;
  out.covariance.topLeftCorner<2, 2>() =
      p_moving * (moving.covariance.topLeftCorner<2, 2>() + d_moving * d_moving.transpose()) +
      p_standing * (standing.covariance + d_standing * d_standing.transpose());
  // The standing model has no velocity to correlate with: the cross terms
  // are the moving model's share.
  out.covariance.topRightCorner<2, 2>() = p_moving * moving.covariance.topRightCorner<2, 2>();
  out.covariance.bottomLeftCorner<2, 2>() = out.covariance.topRightCorner<2, 2>().transpose();
  return out;
}

}  // namespace slat::perception::localization
