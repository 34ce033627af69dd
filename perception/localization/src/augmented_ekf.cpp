#include "slat/perception/localization/augmented_ekf.hpp"

#include "slat/core/angle.hpp"
#include "slat/perception/localization/object_models.hpp"
#include "solved_innovation.hpp"

#include <Eigen/Cholesky>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace slat::perception::localization {

namespace {

/// The delta as the calibration `c` (OdometryCalibration's layout) corrects it.
core::OdometryDelta corrected_by(const Eigen::Vector4d& c, const core::OdometryDelta& delta) {
  using C = OdometryCalibration;
  const double walked_m = std::hypot(delta.x(), delta.y()) * 1e-3;
  return {delta.x() * (1.0 + c[C::kForwardScale]), delta.y() * (1.0 + c[C::kLateralScale]),
          delta.theta() * (1.0 + c[C::kTurnScale]) + c[C::kDriftRadPerM] * walked_m};
}

}  // namespace

core::OdometryDelta OdometryCalibration::corrected(const core::OdometryDelta& delta) const {
  return corrected_by(mean, delta);
}

Eigen::Vector2d polar_to_point(const Eigen::Vector2d& z) {
  return {z[0] * std::cos(z[1]), z[0] * std::sin(z[1])};
}

Eigen::Matrix2d polar_to_point_jacobian(const Eigen::Vector2d& z) {
  const double c = std::cos(z[1]);
  const double s = std::sin(z[1]);
  Eigen::Matrix2d J;
  J << c, -z[0] * s, s, z[0] * c;
  return J;
}

namespace {

Eigen::Matrix2d rotation(double theta) {
  const double c = std::cos(theta);
  const double s = std::sin(theta);
  Eigen::Matrix2d R;
  R << c, -s, s, c;
  return R;
}

/// d(rotation(theta) * v)/d theta.
Eigen::Vector2d rotation_derivative_times(double theta, const Eigen::Vector2d& v) {
  const double c = std::cos(theta);
  const double s = std::sin(theta);
  return {-s * v.x() - c * v.y(), c * v.x() - s * v.y()};
}

/// Inserts `rows` zero rows and columns at index `at`.
void insert_zero_block(Eigen::VectorXd& x, Eigen::MatrixXd& P, int at, int rows) {
  const int n = static_cast<int>(x.size());
  const int tail = n - at;
  Eigen::VectorXd nx(n + rows);
  nx << x.head(at), Eigen::VectorXd::Zero(rows), x.tail(tail);
  Eigen::MatrixXd nP = Eigen::MatrixXd::Zero(n + rows, n + rows);
  nP.topLeftCorner(at, at) = P.topLeftCorner(at, at);
  nP.topRightCorner(at, tail) = P.topRightCorner(at, tail);
  nP.bottomLeftCorner(tail, at) = P.bottomLeftCorner(tail, at);
  nP.bottomRightCorner(tail, tail) = P.bottomRightCorner(tail, tail);
  x = std::move(nx);
  P = std::move(nP);
}

/// P -= A B^T (A, B: n x m, m small) where A B^T is symmetric (both the
/// Kalman downdate K (P H^T)^T and C M C^T are): the lower triangle column
/// by column, then mirrored, so P stays exactly symmetric at about half the
/// flops. Eigen's general product costs more than the update itself at
/// these sizes.
template <int M>
void subtract_symmetric_outer_product(Eigen::MatrixXd& P, const Eigen::Matrix<double, Eigen::Dynamic, M>& A,
                                      const Eigen::Matrix<double, Eigen::Dynamic, M>& B) {
  const Eigen::Index n = P.cols();
  for (Eigen::Index j = 0; j < n; ++j) {
    P.col(j).tail(n - j).noalias() -= A.bottomRows(n - j) * B.row(j).transpose();
  }
  for (Eigen::Index j = 1; j < n; ++j) P.col(j).head(j) = P.row(j).head(j).transpose();
}

void erase_block(Eigen::VectorXd& x, Eigen::MatrixXd& P, int at, int rows) {
  const int n = static_cast<int>(x.size());
  const int tail = n - at - rows;
  Eigen::VectorXd nx(n - rows);
  nx << x.head(at), x.tail(tail);
  Eigen::MatrixXd nP(n - rows, n - rows);
  nP.topLeftCorner(at, at) = P.topLeftCorner(at, at);
  nP.topRightCorner(at, tail) = P.topRightCorner(at, tail);
  nP.bottomLeftCorner(tail, at) = P.bottomLeftCorner(tail, at);
  nP.bottomRightCorner(tail, tail) = P.bottomRightCorner(tail, tail);
  x = std::move(nx);
  P = std::move(nP);
}

}  // namespace

AugmentedEkf::AugmentedEkf(const core::RobotPose& own, const Eigen::Matrix3d& covariance) {
  add_robot(own, covariance);
}

const Eigen::VectorXd& AugmentedEkf::state() const {
  apply_pending();
  return x_;
}

const Eigen::MatrixXd& AugmentedEkf::covariance() const {
  apply_pending();
  return P_;
}

Eigen::VectorXd& AugmentedEkf::mutable_state() {
  apply_pending();
  return x_;
}

Eigen::MatrixXd& AugmentedEkf::mutable_covariance() {
  apply_pending();
  return P_;
}

Eigen::Vector3d AugmentedEkf::pose_now(int o) const {
  if (pending_.index == o) return pending_.x;
  apply_pending();
  return x_.segment<3>(o);
}

Eigen::Matrix3d AugmentedEkf::pose_covariance_now(int o) const {
  if (pending_.index == o) return pending_.P;
  apply_pending();
  return P_.block<3, 3>(o, o);
}

core::RobotPose AugmentedEkf::robot_pose(int robot) const {
  const Eigen::Vector3d p = pose_now(robot_index(robot));
  return {p[0], p[1], p[2]};
}

Eigen::Matrix3d AugmentedEkf::robot_covariance(int robot) const { return pose_covariance_now(robot_index(robot)); }

Eigen::Vector4d AugmentedEkf::object_state(int object) const {
  apply_pending();
  return x_.segment<4>(object_index(object));
}

Eigen::Matrix4d AugmentedEkf::object_covariance(int object) const {
  apply_pending();
  return P_.block<4, 4>(object_index(object), object_index(object));
}

void AugmentedEkf::apply_pending() const {
  if (pending_.index < 0) return;
  const int s = pending_.index;
  const Eigen::Matrix<double, Eigen::Dynamic, 3> C = P_.middleCols<3>(s);
  x_.noalias() += C * pending_.g;
  const Eigen::Matrix<double, Eigen::Dynamic, 3> CM = C * pending_.M;
  subtract_symmetric_outer_product<3>(P_, CM, C);
  // The block itself as the run computed it (equal up to rounding).
  x_.segment<3>(s) = pending_.x;
  P_.block<3, 3>(s, s) = pending_.P;
  pending_.index = -1;
  normalize_angles();
}

int AugmentedEkf::add_robot(const core::RobotPose& pose, const Eigen::Matrix3d& covariance) {
  apply_pending();
  const int at = kRobotDim * robots_;
  insert_zero_block(x_, P_, at, kRobotDim);
  x_.segment<3>(at) << pose.x(), pose.y(), pose.theta();
  P_.block<3, 3>(at, at) = covariance;
  return robots_++;
}

void AugmentedEkf::reset_robot(int robot, const core::RobotPose& pose, const Eigen::Matrix3d& covariance) {
  apply_pending();
  const int i = robot_index(robot);
  x_.segment<3>(i) << pose.x(), pose.y(), pose.theta();
  P_.middleRows(i, 3).setZero();
  P_.middleCols(i, 3).setZero();
  P_.block<3, 3>(i, i) = covariance;
}

int AugmentedEkf::add_object(int observer, const PolarMeasurement& m, double velocity_variance) {
  apply_pending();
  const int o = robot_index(observer);
  const double theta = x_[o + 2];
  const Eigen::Vector2d local = polar_to_point(m.z);
  const Eigen::Matrix2d rot = rotation(theta);
  const Eigen::Vector2d position = x_.segment<2>(o) + rot * local;
  Eigen::Matrix<double, 2, 3> G_r;
  G_r << 1.0, 0.0, 0.0, 0.0, 1.0, 0.0;
  G_r.col(2) = rotation_derivative_times(theta, local);
  const Eigen::Matrix2d G_z = rot * polar_to_point_jacobian(m.z);
  const Eigen::Matrix2d block = G_r * P_.block<3, 3>(o, o) * G_r.transpose() + G_z * m.R * G_z.transpose();

  // After the last object, before the calibration block.
  const int at = calibration_index();
  insert_zero_block(x_, P_, at, kObjectDim);
  const Eigen::MatrixXd cross = G_r * P_.middleRows(o, 3);  // 2 x n, zero over the new block
  x_.segment<4>(at) << position, 0.0, 0.0;
  P_.middleRows(at, 2) = cross;
  P_.middleCols(at, 2) = cross.transpose();
  P_.block<2, 2>(at, at) = block;
  P_(at + 2, at + 2) = velocity_variance;
  P_(at + 3, at + 3) = velocity_variance;
  return objects_++;
}

void AugmentedEkf::add_odometry_calibration(const OdometryCalibration& prior) {
  if (calibrated_) throw std::logic_error("AugmentedEkf: the odometry calibration is already there");
  apply_pending();
  const int at = dim();
  insert_zero_block(x_, P_, at, kCalibrationDim);
  x_.segment<4>(at) = prior.mean;
  P_.block<4, 4>(at, at) = prior.covariance;
  calibrated_ = true;
}

OdometryCalibration AugmentedEkf::odometry_calibration() const {
  OdometryCalibration c;
  c.covariance.setZero();
  if (!calibrated_) return c;
  apply_pending();
  const int k = calibration_index();
  c.mean = x_.segment<4>(k);
  c.covariance = P_.block<4, 4>(k, k);
  return c;
}

void AugmentedEkf::add_calibration_noise(const Eigen::Matrix4d& Q) {
  if (!calibrated_) return;
  apply_pending();
  const int k = calibration_index();
  P_.block<4, 4>(k, k) += Q;
}

void AugmentedEkf::remove_robot(int robot) {
  apply_pending();
  erase_block(x_, P_, robot_index(robot), kRobotDim);
  --robots_;
}

void AugmentedEkf::remove_object(int object) {
  apply_pending();
  erase_block(x_, P_, object_index(object), kObjectDim);
  --objects_;
}

void AugmentedEkf::predict_odometry(int robot, const core::OdometryDelta& delta, const Eigen::Matrix3d& Q) {
  apply_pending();
  const int i = robot_index(robot);
  const bool corrected = robot == 0 && calibrated_;
  const int k = calibration_index();
  const core::OdometryDelta step = corrected ? corrected_by(x_.segment<4>(k), delta) : delta;
  const double theta = x_[i + 2];
  const double c = std::cos(theta);
  const double s = std::sin(theta);
  const double dx = step.x();
  const double dy = step.y();
  x_[i] += c * dx - s * dy;
  x_[i + 1] += s * dx + c * dy;
  x_[i + 2] = core::normalize_angle(theta + step.theta());

  // P' = F P F^T with F the identity but for column 2 of the robot's block
  // (x and y depend on theta) and, corrected, the calibration's columns:
  // row and column updates, O(n). Rows x and y read theta's row before it
  // changes, and so do the columns.
  const double f02 = -s * dx - c * dy;
  const double f12 = c * dx - s * dy;
  // d(x, y)/d scales = rotation(theta) (dx_odo, 0) and (0, dy_odo);
  // d theta / d(turn scale, drift) = dtheta_odo, |d_odo| / 1000.
  const double walked_m = std::hypot(delta.x(), delta.y()) * 1e-3;
  const auto apply_F = [&](auto line) {  // line(j): row j (F P) or column j ((F P) F^T)
    line(i) += f02 * line(i + 2);
    line(i + 1) += f12 * line(i + 2);
    if (!corrected) return;
    line(i) += c * delta.x() * line(k) - s * delta.y() * line(k + 1);
    line(i + 1) += s * delta.x() * line(k) + c * delta.y() * line(k + 1);
    line(i + 2) += delta.theta() * line(k + 2) + walked_m * line(k + 3);
  };
  apply_F([&](int j) { return P_.row(j); });
  apply_F([&](int j) { return P_.col(j); });
  Eigen::Matrix3d G = Eigen::Matrix3d::Identity();
  G.topLeftCorner<2, 2>() = rotation(theta);
  P_.block<3, 3>(i, i) += G * Q * G.transpose();
}

void AugmentedEkf::add_robot_noise(int robot, const Eigen::Matrix3d& Q) {
  apply_pending();
  const int i = robot_index(robot);
  P_.block<3, 3>(i, i) += Q;
}

void AugmentedEkf::predict_object(int object, double dt, double accel_sigma) {
  // Constant velocity with white acceleration: F is the identity but for
  // position += dt velocity, so the cross terms with the rest of the state
  // take two row and two column updates, and the block gets Q on top.
  apply_pending();
  const int i = object_index(object);
  x_[i] += dt * x_[i + 2];
  x_[i + 1] += dt * x_[i + 3];
  P_.row(i) += dt * P_.row(i + 2);
  P_.row(i + 1) += dt * P_.row(i + 3);
  P_.col(i) += dt * P_.col(i + 2);
  P_.col(i + 1) += dt * P_.col(i + 3);
  const WhiteAccelerationNoise q = white_acceleration_noise(dt, accel_sigma);
  for (int a = 0; a < 2; ++a) {
    P_(i + a, i + a) += q.position;
    P_(i + a, i + a + 2) += q.cross;
    P_(i + a + 2, i + a) += q.cross;
    P_(i + a + 2, i + a + 2) += q.velocity;
  }
}

Innovation AugmentedEkf::pose_and_point_update(const std::array<int, 5>& idx, const Eigen::Matrix<double, 2, 5>& H,
                                               const Eigen::Vector2d& y, const Eigen::Matrix2d& R, bool apply) {
  // S needs only the 5 x 5 block of P over the touched indices (gating asks
  // for nothing more); P H^T (n x 2) only when the update is applied.
  apply_pending();
  Eigen::Matrix<double, 5, 5> P_sub;
  for (std::size_t a = 0; a < 5; ++a) {
    for (std::size_t b = 0; b < 5; ++b) P_sub(static_cast<Eigen::Index>(a), static_cast<Eigen::Index>(b)) = P_(idx[a], idx[b]);
  }
  const SolvedInnovation<2> solved(H * P_sub * H.transpose() + R, y, R);
  if (apply && solved.solved()) {
    const int n = dim();
    Eigen::Matrix<double, Eigen::Dynamic, 2> PHt = Eigen::Matrix<double, Eigen::Dynamic, 2>::Zero(n, 2);
    for (std::size_t c = 0; c < 5; ++c) PHt.noalias() += P_.col(idx[c]) * H.col(static_cast<Eigen::Index>(c)).transpose();
    // K = P H^T S^-1; P -= K (P H^T)^T.
    const Eigen::Matrix<double, Eigen::Dynamic, 2> K = PHt * solved.llt.solve(Eigen::Matrix2d::Identity());
    x_.noalias() += K * y;
    subtract_symmetric_outer_product<2>(P_, K, PHt);
    normalize_angles();
  }
  return solved.innovation;
}

template <int M>
Innovation AugmentedEkf::pose_update(int o, const Eigen::Matrix<double, M, 3>& H, const Eigen::Matrix<double, M, 1>& y,
                                     const Eigen::Matrix<double, M, M>& R, bool apply) {
  if (pending_.index >= 0 && pending_.index != o) apply_pending();
  const Eigen::Matrix3d P = pose_covariance_now(o);
  const SolvedInnovation<M> solved(H * P * H.transpose() + R, y, R);
  if (!apply || !solved.solved()) return solved.innovation;
  if (pending_.index < 0) {
    pending_.index = o;
    pending_.x = x_.segment<3>(o);
    pending_.P = P;
    pending_.B.setIdentity();
    pending_.M.setZero();
    pending_.g.setZero();
  }
  // The sequential update on the block (K = P H^T S^-1), and what it does to
  // the rest of the state through C = P[:, block] (see PendingPoseUpdates).
  const Eigen::Matrix3d A = H.transpose() * solved.llt.solve(H);  // H^T S^-1 H
  const Eigen::Vector3d Ht_Sinv_y = H.transpose() * solved.Sinv_y;
  pending_.g.noalias() += pending_.B * Ht_Sinv_y;
  pending_.M.noalias() += pending_.B * A * pending_.B.transpose();
  pending_.B = (pending_.B * (Eigen::Matrix3d::Identity() - A * P)).eval();
  pending_.x.noalias() += P * Ht_Sinv_y;
  pending_.x[2] = core::normalize_angle(pending_.x[2]);
  pending_.P.noalias() -= P * A * P;
  return solved.innovation;
}

std::optional<Innovation> AugmentedEkf::range_bearing(int observer, int target_index,
                                                      const Eigen::Vector2d& map_point,
                                                      const PolarMeasurement& m, bool apply) {
  const int o = robot_index(observer);
  if (target_index == o) return std::nullopt;
  const bool map = target_index < 0;
  const Eigen::Vector3d pose = pose_now(o);
  const Eigen::Vector2d target = map ? map_point : Eigen::Vector2d(state().segment<2>(target_index));
  const double dx = target.x() - pose[0];
  const double dy = target.y() - pose[1];
  const double q = dx * dx + dy * dy;
  const double r = std::sqrt(q);
  if (r < 1.0) return std::nullopt;
  Eigen::Vector2d y;
  y << m.z[0] - r, core::angle_difference(m.z[1], std::atan2(dy, dx) - pose[2]);
  Eigen::Matrix<double, 2, 5> H;
  H.row(0) << -dx / r, -dy / r, 0.0, dx / r, dy / r;
  H.row(1) << dy / q, -dx / q, -1.0, -dy / q, dx / q;
  if (map) return pose_update<2>(o, H.leftCols<3>(), y, m.R, apply);
  return pose_and_point_update({o, o + 1, o + 2, target_index, target_index + 1}, H, y, m.R, apply);
}

Innovation AugmentedEkf::points_on_line(int observer, const PolarMeasurement* points, int count,
                                        const Eigen::Vector2d& line_point, const Eigen::Vector2d& normal,
                                        bool apply) {
  const int o = robot_index(observer);
  const Eigen::Vector3d pose = pose_now(o);
  const double theta = pose[2];
  const Eigen::Matrix2d rot = rotation(theta);
  auto row = [&](const PolarMeasurement& m, double& residual, auto H, double& var) {
    const Eigen::Vector2d local = polar_to_point(m.z);
    const Eigen::Vector2d p = pose.head<2>() + rot * local;
    residual = -normal.dot(p - line_point);
    H << normal.x(), normal.y(), normal.dot(rotation_derivative_times(theta, local));
    const Eigen::RowVector2d g = normal.transpose() * rot * polar_to_point_jacobian(m.z);
    var = g * m.R * g.transpose();
  };
  if (count == 1) {
    Eigen::Matrix<double, 1, 1> y, R;
    Eigen::Matrix<double, 1, 3> H;
    row(points[0], y(0), H.row(0), R(0));
    return pose_update<1>(o, H, y, R, apply);
  }
  Eigen::Matrix<double, 2, 1> y;
  Eigen::Matrix<double, 2, 2> R = Eigen::Matrix2d::Zero();
  Eigen::Matrix<double, 2, 3> H;
  for (int i = 0; i < 2; ++i) row(points[i], y(i), H.row(i), R(i, i));
  return pose_update<2>(o, H, y, R, apply);
}

void AugmentedEkf::symmetrize() {
  apply_pending();
  P_ = (0.5 * (P_ + P_.transpose())).eval();
}

void AugmentedEkf::normalize_angles() const {
  for (int r = 0; r < robots_; ++r) x_[robot_index(r) + 2] = core::normalize_angle(x_[robot_index(r) + 2]);
}

}  // namespace slat::perception::localization
