#include "slat/perception/localization/ball_tracker.hpp"

#include "slat/perception/localization/object_models.hpp"
#include "solved_innovation.hpp"

#include <Eigen/Cholesky>

#include <algorithm>
#include <array>
#include <cmath>

namespace slat::perception::localization {

BallMeasurement ball_in_field(core::Nanoseconds stamp, const core::RobotPose& observer,
                              const Eigen::Matrix3d& observer_covariance, const PolarMeasurement& m) {
  const Eigen::Vector2d local = polar_to_point(m.z);
  const double c = std::cos(observer.theta());
  const double s = std::sin(observer.theta());
  Eigen::Matrix2d rot;
  rot << c, -s, s, c;
  Eigen::Matrix<double, 2, 3> G_r;
  G_r << 1.0, 0.0, -s * local.x() - c * local.y(), 0.0, 1.0, c * local.x() - s * local.y();
  const Eigen::Matrix2d G_z = rot * polar_to_point_jacobian(m.z);
  BallMeasurement out;
  out.stamp = stamp;
  out.position = observer.translation() + rot * local;
  out.covariance = G_r * observer_covariance * G_r.transpose() + G_z * m.R * G_z.transpose();
  return out;
}

core::FieldRect ball_area(const core::FieldModel& field) {
  const core::FieldRect carpet = field.carpet_area();
  const double r = field.dimensions().ball_diameter / 2.0;
  return {carpet.x_min + r, carpet.x_max - r, carpet.y_min + r, carpet.y_max - r};
}

namespace {

bool inside(const core::FieldRect& area, const Eigen::Vector4d& x) {
  return x[0] >= area.x_min && x[0] <= area.x_max && x[1] >= area.y_min && x[1] <= area.y_max;
}

/// Sub-steps of a prediction that reaches the carpet's edge: the bounce
/// happens at most this long after the impact, so that a replay that
/// predicts a second at once ends where frame-by-frame prediction does.
constexpr double kBounceStepS = 1.0 / 60.0;

}  // namespace

void BallTracker::predict_estimate(Estimate& e, core::Nanoseconds to) const {
  if (!e.valid || to <= e.stamp) {
    e.stamp = std::max(e.stamp, to);
    return;
  }
  const double dt = core::to_seconds(to - e.stamp);
  e.stamp = to;
  const Eigen::Vector4d x_before = e.x;
  const Eigen::Matrix4d P_before = e.P;
  roll(e, dt);
  if (!inside(area_, e.x)) {
    e.x = x_before;
    e.P = P_before;
    const int steps = static_cast<int>(std::ceil(dt / kBounceStepS));
    for (int i = 0; i < steps; ++i) {
      roll(e, dt / steps);
      bounce_off_the_edge(e);
    }
  }
  const double walk = params_.rest_sigma_mm_per_sqrt_s;
  e.rest_P += Eigen::Matrix2d::Identity() * walk * walk * dt;
  if (e.rolling) {
    // Unseen, it rolls on until the friction stops it, and rests there.
    e.rest = e.x.head<2>();
    e.rest_P = e.P.topLeftCorner<2, 2>();
    e.rolling = e.x.tail<2>().norm() >= params_.min_rolling_speed_mm_s;
  }
}

void BallTracker::roll(Estimate& e, double dt) const {
  const Eigen::Vector2d v = e.x.tail<2>();
  const double speed = v.norm();
  // Rolling friction: the speed falls by a * t until the ball stops.
  double travel_time = dt;
  double speed_factor = 1.0;
  const double a = params_.friction_deceleration_mm_s2;
  if (speed > 1e-6 && a > 0.0) {
    const double t_stop = speed / a;
    const double tau = std::min(dt, t_stop);
    travel_time = (speed * tau - 0.5 * a * tau * tau) / speed;
    speed_factor = (speed - a * tau) / speed;
  }
  Eigen::Matrix4d F = Eigen::Matrix4d::Identity();
  F(0, 2) = F(1, 3) = travel_time;
  F(2, 2) = F(3, 3) = speed_factor;
  Eigen::Matrix4d Q = Eigen::Matrix4d::Zero();
  const WhiteAccelerationNoise q = white_acceleration_noise(dt, params_.accel_sigma_mm_s2);
  for (int i = 0; i < 2; ++i) {
    Q(i, i) = q.position;
    Q(i, i + 2) = Q(i + 2, i) = q.cross;
    Q(i + 2, i + 2) = q.velocity;
  }
  e.x = F * e.x;
  e.P = F * e.P * F.transpose() + Q;
}

namespace {

/// One model's view of a measurement: innovation, its covariance's
/// factorisation and the squared Mahalanobis distance.
struct ModelInnovation {
  Eigen::Vector2d y;
  SolvedInnovation<2> solved;
  double nis = 0.0;
  bool inside = false;

  ModelInnovation(const Eigen::Vector2d& predicted, const Eigen::Matrix2d& P, const BallMeasurement& m, double gate)
      : y(m.position - predicted), solved(P + m.covariance, y, m.covariance) {
    nis = solved.innovation.nis;
    inside = solved.solved() && nis <= gate;
  }
};

/// The Kalman update of a state whose first two entries are measured.
template <int N>
void kalman_update(Eigen::Matrix<double, N, 1>& x, Eigen::Matrix<double, N, N>& P, const ModelInnovation& in) {
  const Eigen::Matrix<double, N, 2> PHt = P.template leftCols<2>();
  const Eigen::Matrix<double, N, 2> K = in.solved.llt.solve(PHt.transpose()).transpose();
  x += K * in.y;
  P -= K * PHt.transpose();
  P = (0.5 * (P + P.transpose())).eval();
}

}  // namespace

void BallTracker::start(Estimate& e, const BallMeasurement& m) const {
  e.valid = true;
  e.stamp = m.stamp;
  e.x << m.position, 0.0, 0.0;
  e.P.setZero();
  e.P.topLeftCorner<2, 2>() = m.covariance;
  const double v = params_.initial_velocity_sigma_mm_s;
  e.P(2, 2) = e.P(3, 3) = v * v;
  e.rest = m.position;
  e.rest_P = m.covariance;
  e.rolling = false;
  e.misses = 0;
  e.last_seen = m.stamp;
  e.last_nis = 0.0;
}

void BallTracker::apply(Estimate& e, const BallMeasurement& m) const {
  if (!e.valid) {
    start(e, m);
    return;
  }
  predict_estimate(e, m.stamp);
  const ModelInnovation rolling_fit(e.x.head<2>(), e.P.topLeftCorner<2, 2>(), m, params_.gate);
  const ModelInnovation resting_fit(e.rest, e.rest_P, m, params_.gate);
  if (!rolling_fit.inside && !resting_fit.inside) {
    // Kicked, or a false detection: after a few in a row, the ball is there.
    if (++e.misses >= params_.reset_after_misses) start(e, m);
    return;
  }
  if (rolling_fit.inside) {
    kalman_update<4>(e.x, e.P, rolling_fit);
    const double speed = e.x.tail<2>().norm();
    if (speed > params_.max_speed_mm_s) e.x.tail<2>() *= params_.max_speed_mm_s / speed;
  }
  // While it rolls (or was kicked off the resting estimate) the resting
  // model goes along, so that it is where the ball stops.
  e.rolling = rolls(e);
  if (e.rolling || !resting_fit.inside) {
    e.rest = e.x.head<2>();
    e.rest_P = e.P.topLeftCorner<2, 2>();
  } else {
    kalman_update<2>(e.rest, e.rest_P, resting_fit);
  }
  e.misses = 0;
  e.last_seen = std::max(e.last_seen, m.stamp);
  e.last_nis = e.rolling ? rolling_fit.nis : resting_fit.nis;
}

void BallTracker::bounce_off_the_edge(Estimate& e) const {
  // Per axis: the way beyond the edge comes back shortened by the
  // restitution, and the velocity turns with it. The covariance: where
  // the ball lies is as uncertain as before (not shrunk by r), and the
  // velocity's spread takes that of the restitution on top (boards differ;
  // with r = 0 the velocity would otherwise be certain).
  const double r = params_.edge_restitution;
  constexpr double kRestitutionSigma = 0.2;
  const std::array<std::array<double, 2>, 2> bounds{{{area_.x_min, area_.x_max}, {area_.y_min, area_.y_max}}};
  for (int axis = 0; axis < 2; ++axis) {
    const auto [lo, hi] = bounds[static_cast<std::size_t>(axis)];
    const double p = e.x[axis];
    if (p >= lo && p <= hi) continue;
    const double edge = p < lo ? lo : hi;
    const double v = e.x[axis + 2];
    e.x[axis] = std::clamp(edge - r * (p - edge), lo, hi);
    e.x[axis + 2] = -r * v;
    Eigen::Matrix4d J = Eigen::Matrix4d::Identity();
    J(axis, axis) = -1.0;
    J(axis + 2, axis + 2) = -r;
    e.P = (J * e.P * J.transpose()).eval();
    e.P(axis + 2, axis + 2) += kRestitutionSigma * kRestitutionSigma * v * v;
  }
}

bool BallTracker::rolls(const Estimate& e) const {
  // After a measurement: the rolling model's velocity differs from zero
  // beyond its uncertainty, and noticeably.
  const Eigen::Vector2d v = e.x.tail<2>();
  if (v.norm() < params_.min_rolling_speed_mm_s) return false;
  const Eigen::LLT<Eigen::Matrix2d> llt(e.P.bottomRightCorner<2, 2>());
  return llt.info() != Eigen::Success || v.dot(llt.solve(v)) > params_.rolling_chi2;
}

Eigen::Vector4d BallTracker::state() const {
  if (!resting()) return current_.x;
  Eigen::Vector4d x;
  x << current_.rest, 0.0, 0.0;
  return x;
}

Eigen::Matrix4d BallTracker::covariance() const {
  if (!resting()) return current_.P;
  Eigen::Matrix4d P = Eigen::Matrix4d::Zero();
  P.topLeftCorner<2, 2>() = current_.rest_P;
  P.bottomRightCorner<2, 2>() = current_.P.bottomRightCorner<2, 2>();
  return P;
}

std::optional<std::pair<Eigen::Vector2d, Eigen::Matrix2d>> BallTracker::position_at(core::Nanoseconds stamp) const {
  // The estimate after the last event before the stamp, predicted to it.
  const auto after = std::upper_bound(events_.begin(), events_.end(), stamp,
                                      [](core::Nanoseconds s, const Event& b) { return s < stamp_of(b); });
  if (after == events_.begin()) return std::nullopt;
  Estimate e = after_[static_cast<std::size_t>(after - events_.begin()) - 1];
  if (!e.valid) return std::nullopt;
  predict_estimate(e, stamp);
  if (e.rolling) return std::pair{Eigen::Vector2d(e.x.head<2>()), Eigen::Matrix2d(e.P.topLeftCorner<2, 2>())};
  return std::pair{e.rest, e.rest_P};
}

void BallTracker::predict(core::Nanoseconds now) {
  if (now <= now_) return;
  now_ = now;
  predict_estimate(current_, now);
}

core::Nanoseconds BallTracker::stamp_of(const Event& event) {
  return std::visit([](const auto& e) { return e.stamp; }, event);
}

void BallTracker::apply(Estimate& e, const Event& event) const {
  std::visit([&](const auto& x) { apply(e, x); }, event);
}

void BallTracker::apply(Estimate& e, const BallKick& k) const {
  if (!e.valid) return;
  predict_estimate(e, k.stamp);
  // It leaves from where it lay (or, kicked on the roll, from where it was).
  const Eigen::Vector2d from = e.rolling ? Eigen::Vector2d(e.x.head<2>()) : e.rest;
  const Eigen::Matrix2d from_P = e.rolling ? Eigen::Matrix2d(e.P.topLeftCorner<2, 2>()) : e.rest_P;
  e.x << from, k.velocity;
  e.P.setZero();
  e.P.topLeftCorner<2, 2>() = from_P;
  e.P.bottomRightCorner<2, 2>() = k.velocity_covariance;
  e.rolling = true;
  e.rest = from;
  e.rest_P = from_P;
  e.misses = 0;
}

bool BallTracker::update(const BallMeasurement& m) { return insert(m); }

bool BallTracker::kick(const BallKick& k) {
  if (!current_.valid) return false;
  return insert(k);
}

bool BallTracker::insert(const Event& event) {
  const core::Nanoseconds stamp = stamp_of(event);
  const core::Nanoseconds horizon = std::max(now_, stamp) - core::from_seconds(params_.history_s);
  if (stamp < horizon) return false;
  if (events_.empty() || stamp >= stamp_of(events_.back())) {
    // In order (the common case): from the current estimate, or from the
    // last event's if the estimate has been predicted past this one already.
    Estimate e = stamp >= now_ ? current_ : (after_.empty() ? Estimate{} : after_.back());
    apply(e, event);
    events_.push_back(event);
    after_.push_back(e);
    now_ = std::max(now_, stamp);
    predict_estimate(e, now_);
    current_ = e;
  } else {
    // Late: restore the estimate before it, re-apply it and everything after.
    const auto pos = std::upper_bound(events_.begin(), events_.end(), stamp,
                                      [](core::Nanoseconds s, const Event& b) { return s < stamp_of(b); });
    const auto index = static_cast<std::size_t>(pos - events_.begin());
    Estimate e = index == 0 ? Estimate{} : after_[index - 1];
    events_.insert(pos, event);
    after_.resize(index);
    for (std::size_t i = index; i < events_.size(); ++i) {
      apply(e, events_[i]);
      after_.push_back(e);
    }
    predict_estimate(e, now_);
    current_ = e;
  }
  forget_before(horizon);
  return true;
}

void BallTracker::forget_before(core::Nanoseconds stamp) {
  // Keep one measurement older than the horizon: its estimate is where a
  // re-application starts from.
  while (events_.size() > 1 && stamp_of(events_[1]) < stamp) {
    events_.pop_front();
    after_.pop_front();
  }
}

void BallTracker::reset() {
  current_ = Estimate{};
  current_.stamp = now_;
  events_.clear();
  after_.clear();
}

}  // namespace slat::perception::localization
