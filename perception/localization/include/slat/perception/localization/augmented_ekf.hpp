#pragma once
// The extended Kalman filter over MR-SLAT's augmented state (eq. 2.1):
//   X = [R_1 ... R_N, O_1 ... O_M],  R = (x, y, theta),  O = (x, y, vx, vy)
// in the field frame, with the full covariance so that the correlations
// between robots and objects are kept. Robot 0 is the own robot.
//
// Optionally the state ends with the own odometry's calibration C (see
// OdometryCalibration): a walk's systematic error (a NAO walks a few per
// cent further than it thinks, and turns as it walks) is a state the
// keyframes estimate, not noise. Odometry between keyframes is then
// corrected, instead of drifting the same way each time until the next one.
//
// Every measurement touches at most two blocks (observer and target), so the
// updates work on the few columns of P involved (O(n) for P H^T, O(n^2) for
// the rank-m downdate) instead of forming a dense Jacobian.
//
// A keyframe's map measurements (landmarks, lines) touch only the observer's
// pose, and most of a keyframe is map measurements. A run of them is applied
// to that pose's 3x3 block alone, and to the rest of the state in one rank-3
// pass when anything else reads or changes the filter: the same sequential
// EKF, linearised at the same points, at O(1) per measurement instead of
// O(n^2). The accessors hide this (they apply what is pending first).
#include "slat/core/pose2d.hpp"

#include <Eigen/Core>

#include <array>
#include <cstddef>
#include <optional>

namespace slat::perception::localization {

/// A range and bearing in the observer's frame with its 2x2 covariance.
struct PolarMeasurement {
  Eigen::Vector2d z = Eigen::Vector2d::Zero();  ///< range mm, bearing rad
  Eigen::Matrix2d R = Eigen::Matrix2d::Identity();
};

/// The point a polar measurement names, in the observer's frame.
Eigen::Vector2d polar_to_point(const Eigen::Vector2d& z);
/// d(point)/d(range, bearing).
Eigen::Matrix2d polar_to_point_jacobian(const Eigen::Vector2d& z);

/// The own odometry's systematic error, the calibration block of the state:
///   dx = dx_odo (1 + forward_scale),  dy = dy_odo (1 + lateral_scale),
///   dtheta = dtheta_odo (1 + turn_scale) + drift_rad_per_m |(dx_odo, dy_odo)| / 1000
struct OdometryCalibration {
  static constexpr int kForwardScale = 0;
  static constexpr int kLateralScale = 1;
  static constexpr int kTurnScale = 2;
  static constexpr int kDriftRadPerM = 3;
  Eigen::Vector4d mean = Eigen::Vector4d::Zero();
  Eigen::Matrix4d covariance = Eigen::Matrix4d::Identity();

  /// The delta as this calibration corrects it.
  core::OdometryDelta corrected(const core::OdometryDelta& delta) const;
};

/// The result of one measurement's innovation (before or after applying it).
struct Innovation {
  double nis = 0.0;           ///< y^T S^-1 y
  double log_det_ratio = 0.0; ///< log(det S / det R): the prediction's share of the spread
  int dof = 0;
  /// -0.5 (nis + log_det_ratio): the association's log-likelihood up to a
  /// constant shared by all hypotheses that explain the same measurement.
  double log_likelihood() const { return -0.5 * (nis + log_det_ratio); }
};

class AugmentedEkf {
 public:
  static constexpr int kRobotDim = 3;
  static constexpr int kObjectDim = 4;
  static constexpr int kCalibrationDim = 4;

  AugmentedEkf() = default;
  /// A filter holding only the own robot.
  AugmentedEkf(const core::RobotPose& own, const Eigen::Matrix3d& covariance);

  int robot_count() const { return robots_; }
  int object_count() const { return objects_; }
  int dim() const { return static_cast<int>(x_.size()); }
  int robot_index(int robot) const { return kRobotDim * robot; }
  int object_index(int object) const { return kRobotDim * robots_ + kObjectDim * object; }
  /// The calibration block's first index (meaningful when calibrated()).
  int calibration_index() const { return kRobotDim * robots_ + kObjectDim * objects_; }

  const Eigen::VectorXd& state() const;
  const Eigen::MatrixXd& covariance() const;
  Eigen::VectorXd& mutable_state();
  Eigen::MatrixXd& mutable_covariance();

  core::RobotPose robot_pose(int robot) const;
  Eigen::Matrix3d robot_covariance(int robot) const;
  Eigen::Vector4d object_state(int object) const;
  Eigen::Matrix4d object_covariance(int object) const;

  /// Appends a robot (uncorrelated with the rest); returns its index.
  int add_robot(const core::RobotPose& pose, const Eigen::Matrix3d& covariance);
  /// Replaces a robot's block, dropping its correlations (a re-anchor).
  void reset_robot(int robot, const core::RobotPose& pose, const Eigen::Matrix3d& covariance);
  /// Appends a moving object seen by robot `observer` at polar z: its
  /// position and covariance follow from the observer's, correlated with it.
  int add_object(int observer, const PolarMeasurement& m, double velocity_variance);
  /// Marginalises a robot out (not the own one, slot 0): its rows and
  /// columns are dropped, the robots after it move down a slot.
  void remove_robot(int robot);
  /// Marginalises the object out: its rows and columns are dropped.
  void remove_object(int object);

  /// Appends the own odometry's calibration block (uncorrelated with the
  /// rest). Once only; it stays through every other change of the state.
  void add_odometry_calibration(const OdometryCalibration& prior);
  bool calibrated() const { return calibrated_; }
  /// The calibration's mean and covariance (a zero mean and covariance
  /// when the filter has none).
  OdometryCalibration odometry_calibration() const;
  /// The calibration changes slowly (worn joints, another carpet): noise on its block.
  void add_calibration_noise(const Eigen::Matrix4d& Q);

  /// Odometry motion model (eq. 2.2-2.3): R' = R (+) o, with o's covariance
  /// Q (in the robot frame of the step's start). The own robot's delta is
  /// corrected by the calibration when the filter has one, and the
  /// calibration's uncertainty enters the pose's.
  void predict_odometry(int robot, const core::OdometryDelta& delta, const Eigen::Matrix3d& Q);
  /// Adds noise to a robot's block (unknown motion).
  void add_robot_noise(int robot, const Eigen::Matrix3d& Q);
  /// Constant-velocity prediction of a moving object over dt (continuous
  /// white acceleration of strength accel_sigma, mm/s^2): the IMM's moving
  /// model (object_models.hpp keeps the standing one).
  void predict_object(int object, double dt, double accel_sigma);

  /// Range/bearing of target point (a robot's or object's position block at
  /// target_index, or a fixed map point when target_index < 0) from robot
  /// `observer`: eq. 2.4-2.5. Returns nullopt if the target is too close for
  /// a bearing. apply=false only computes the innovation (gating).
  std::optional<Innovation> range_bearing(int observer, int target_index, const Eigen::Vector2d& map_point,
                                          const PolarMeasurement& m, bool apply);
  /// Points measured by `observer` that lie on the field line through
  /// line_point with unit normal: residual n . (p_field - line_point) = 0,
  /// one scalar per point.
  Innovation points_on_line(int observer, const PolarMeasurement* points, int count,
                            const Eigen::Vector2d& line_point, const Eigen::Vector2d& normal, bool apply);

  /// Forces P symmetric (after many sequential updates).
  void symmetrize();

 private:
  /// A range and bearing between the observer's pose and a point of the
  /// state: H is 2 x 5 over the state indices idx.
  Innovation pose_and_point_update(const std::array<int, 5>& idx, const Eigen::Matrix<double, 2, 5>& H,
                                   const Eigen::Vector2d& y, const Eigen::Matrix2d& R, bool apply);
  /// A map measurement: H (m x 3) over robot block o's pose alone.
  template <int M>
  Innovation pose_update(int o, const Eigen::Matrix<double, M, 3>& H, const Eigen::Matrix<double, M, 1>& y,
                         const Eigen::Matrix<double, M, M>& R, bool apply);
  /// Robot block o's pose and covariance as they are now (pending included).
  Eigen::Vector3d pose_now(int o) const;
  Eigen::Matrix3d pose_covariance_now(int o) const;
  /// Applies the pending map measurements to the whole state.
  void apply_pending() const;
  void normalize_angles() const;

  /// Map measurements applied so far to one robot block only. With C the
  /// block's columns of P when the run began (P_ and x_ are still as then):
  /// P = P_ - C M C^T, x = x_ + C g, P[:, block] = C B.
  struct PendingPoseUpdates {
    int index = -1;  ///< the robot block's first index; -1: nothing pending
    Eigen::Vector3d x;
    Eigen::Matrix3d P;
    Eigen::Matrix3d B;
    Eigen::Matrix3d M;
    Eigen::Vector3d g;
  };

  // mutable: a const read applies what is pending; the filter it describes
  // does not change.
  mutable Eigen::VectorXd x_;
  mutable Eigen::MatrixXd P_;
  mutable PendingPoseUpdates pending_;
  int robots_ = 0;
  int objects_ = 0;
  bool calibrated_ = false;
};

}  // namespace slat::perception::localization
