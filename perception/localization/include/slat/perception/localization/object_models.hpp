#pragma once

// The two motion models of a moving object (an opponent, an unknown robot)
// as an interacting multiple model filter (IMM, Blom and Bar-Shalom 1988):
// each model keeps its own estimate, so that the constant-velocity one goes
// on learning the velocity while the object looks as if it stood, and the
// standing one goes on averaging while the object walks.
//
// The constant-velocity estimate is the object's block of the augmented EKF
// (correlated with the robots that saw it); the standing estimate is kept
// here, in the field frame. Mixing goes one way: the standing estimate takes
// in the constant-velocity one, not back, because moving the EKF's block
// would break its correlations with the robots.

#include <Eigen/Core>

namespace slat::perception::localization {

/// The standing model's estimate: a position with its covariance (field frame,
/// mm); its velocity is zero.
struct StandingEstimate {
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
  Eigen::Matrix2d covariance = Eigen::Matrix2d::Identity();
};

/// The constant-velocity model's estimate, as the EKF has it.
struct MovingEstimate {
  Eigen::Vector4d state = Eigen::Vector4d::Zero();  // x, y, vx, vy
  Eigen::Matrix4d covariance = Eigen::Matrix4d::Identity();
};

struct ObjectModelParams {
  double switch_probability = 0.0;   ///< of a model change over this step
  double stationary_variance = 0.0;  ///< standing: position jitter over this step, mm^2
  double min_probability = 0.02;     ///< neither model is ever ruled out
};

/// The IMM's prediction step for the standing model, before the EKF predicts
/// the moving one: the Markov switch of the moving model's probability
/// p_moving, the standing estimate mixed with the moving one by the odds that
/// the object, standing now, moved a step ago, and its jitter added.
void predict_standing(double& p_moving, StandingEstimate& standing, const MovingEstimate& moving,
                      const ObjectModelParams& params);

/// The IMM's update for a measurement of the object at field position z
/// (covariance R, the observer's uncertainty included), before the EKF
/// applies it to the moving model: each model's likelihood of z from its own
/// prediction weighs its probability p_moving; the standing estimate takes z
/// in (a Kalman update of its position).
void update_standing(double& p_moving, StandingEstimate& standing, const MovingEstimate& moving_predicted,
                     const Eigen::Vector2d& z, const Eigen::Matrix2d& R, double min_probability);

/// The IMM's output: the position of the models' estimates combined by their
/// probabilities (the spread between them included in the covariance); the
/// velocity is the moving model's, what the object does if it moves (the
/// combined one, p_moving v, would tell a walker's speed halved whenever the
/// models cannot be told apart, as at high frame rates).
MovingEstimate combined_estimate(double p_moving, const StandingEstimate& standing, const MovingEstimate& moving);

/// The process noise of constant velocity with continuous white
/// acceleration over dt, per axis: a in mm/s^2 is the acceleration's
/// strength (its spectral density a^2 per second: the velocity's sigma grows
/// by a in a second, whatever the step). The discrete per-step model
/// (dt^4/4, dt^3/2, dt^2) would scale with the step: at 30 Hz, 800 mm/s^2
/// let the velocity's sigma grow by only 150 mm/s in a second.
struct WhiteAccelerationNoise {
  double position = 0.0;  ///< mm^2
  double cross = 0.0;     ///< mm^2/s
  double velocity = 0.0;  ///< mm^2/s^2
};
WhiteAccelerationNoise white_acceleration_noise(double dt, double accel_sigma);

/// log N(y; 0, S) for a 2-d residual.
double gaussian_log_likelihood(const Eigen::Vector2d& y, const Eigen::Matrix2d& S);

}  // namespace slat::perception::localization
