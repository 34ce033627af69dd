// The augmented EKF's updates against the textbook EKF: a dense 2 x n
// Jacobian, K = P H^T S^-1, x += K y, P = (I - K H) P. A run of map
// measurements is applied to the observer's block first and to the rest of
// the state later (augmented_ekf.hpp); that must not change the filter.
#include "synthetic.hpp"

#include "slat/core/angle.hpp"
#include "slat/perception/localization/augmented_ekf.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

namespace slat::perception::localization {
namespace {

PolarMeasurement polar(double range_mm, double bearing_rad) {
  PolarMeasurement m;
  m.z << range_mm, bearing_rad;
  m.R = Eigen::Vector2d(400.0 + 1e-4 * range_mm * range_mm, 2e-3).asDiagonal();
  return m;
}

/// Own robot, two teammates and two objects, correlated by the robots'
/// sightings of each other and of the objects.
AugmentedEkf correlated_filter() {
  AugmentedEkf ekf({-1500.0, 200.0, 0.3}, Eigen::Vector3d(6e4, 4e4, 0.02).asDiagonal());
  ekf.add_robot({-500.0, 1500.0, -1.0}, Eigen::Vector3d(3e4, 5e4, 0.05).asDiagonal());
  ekf.add_robot({1000.0, -800.0, 2.5}, Eigen::Vector3d(8e4, 2e4, 0.01).asDiagonal());
  ekf.add_object(0, polar(1800.0, 0.2), 1e5);
  ekf.add_object(1, polar(2200.0, -0.6), 1e5);
  ekf.range_bearing(0, ekf.robot_index(1), Eigen::Vector2d::Zero(), polar(1700.0, 0.65), true);
  ekf.range_bearing(2, ekf.robot_index(0), Eigen::Vector2d::Zero(), polar(2700.0, 0.6), true);
  ekf.range_bearing(1, ekf.object_index(0), Eigen::Vector2d::Zero(), polar(1900.0, -0.9), true);
  ekf.predict_object(0, 0.1, 500.0);
  return ekf;
}

struct MapSighting {
  Eigen::Vector2d point;
  PolarMeasurement m;
};

/// Landmarks seen from robot 0, each a little off what its estimate predicts.
std::vector<MapSighting> sightings(const AugmentedEkf& ekf) {
  const core::RobotPose own = ekf.robot_pose(0);
  std::vector<MapSighting> out;
  const std::vector<Eigen::Vector2d> points{{0.0, 0.0}, {-3000.0, 1100.0}, {-4500.0, -3000.0}, {-2400.0, -700.0}};
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector2d d = points[i] - own.translation();
    const double bearing = core::angle_difference(std::atan2(d.y(), d.x()), own.theta());
    out.push_back({points[i], polar(d.norm() + 60.0 * (i % 2 == 0 ? 1.0 : -1.0), bearing + 0.03)});
  }
  return out;
}

void expect_near(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, double relative) {
  ASSERT_EQ(a.rows(), b.rows());
  ASSERT_EQ(a.cols(), b.cols());
  EXPECT_LE((a - b).norm(), relative * b.norm()) << "got\n" << a << "\nexpected\n" << b;
}

TEST(AugmentedEkf, ARunOfMapMeasurementsIsTheTextbookSequentialUpdate) {
  AugmentedEkf ekf = correlated_filter();
  Eigen::VectorXd x = ekf.state();
  Eigen::MatrixXd P = ekf.covariance();
  for (const MapSighting& s : sightings(ekf)) {
    const auto gated = ekf.range_bearing(0, -1, s.point, s.m, false);
    ASSERT_TRUE(gated);
    EXPECT_TRUE(std::isfinite(gated->nis));
    ekf.range_bearing(0, -1, s.point, s.m, true);
    testing::textbook_map_update(x, P, s.point, s.m);
    // The observer's pose reads as updated while the rest waits.
    const core::RobotPose own = ekf.robot_pose(0);
    EXPECT_NEAR(own.x(), x[0], 1e-6);
    EXPECT_NEAR(own.y(), x[1], 1e-6);
    EXPECT_NEAR(own.theta(), x[2], 1e-9);
  }
  expect_near(ekf.state(), x, 1e-12);
  expect_near(ekf.covariance(), P, 1e-10);
  // The teammates and objects moved with the own pose through the correlations.
  EXPECT_GT((ekf.state().segment<3>(3) - correlated_filter().state().segment<3>(3)).norm(), 1.0);
}

TEST(AugmentedEkf, GatingAndOtherUpdatesBetweenMapMeasurementsSeeTheUpdatedFilter) {
  AugmentedEkf deferred = correlated_filter();
  AugmentedEkf at_once = correlated_filter();  // reads the whole state after every update
  const auto seen = sightings(deferred);
  const Eigen::Vector2d line_point(-3000.0, 0.0);
  const Eigen::Vector2d normal(1.0, 0.0);
  const std::vector<PolarMeasurement> line{polar(1500.0, 0.6), polar(1700.0, -0.3)};
  auto step = [&](AugmentedEkf& ekf, int k, bool read_all) {
    switch (k) {
      case 0:
      case 1:
        ekf.range_bearing(0, -1, seen[static_cast<std::size_t>(k)].point, seen[static_cast<std::size_t>(k)].m, true);
        break;
      case 2:
        ekf.points_on_line(0, line.data(), 2, line_point, normal, true);
        break;
      case 3:
        // A robot measurement needs the whole state: what is pending goes in first.
        ekf.range_bearing(0, ekf.object_index(1), Eigen::Vector2d::Zero(), polar(2900.0, 0.1), true);
        break;
      case 4:
        ekf.points_on_line(0, line.data(), 1, line_point, normal, true);
        break;
      case 5:
        // Another observer's map measurement.
        ekf.range_bearing(1, -1, seen[2].point, seen[2].m, true);
        break;
      default:
        ekf.range_bearing(0, -1, seen[3].point, seen[3].m, true);
    }
    if (read_all) (void)ekf.covariance();
  };
  for (int k = 0; k < 7; ++k) {
    step(deferred, k, false);
    step(at_once, k, true);
    const auto a = deferred.range_bearing(0, -1, seen[3].point, seen[3].m, false);
    const auto b = at_once.range_bearing(0, -1, seen[3].point, seen[3].m, false);
    ASSERT_TRUE(a && b);
    EXPECT_NEAR(a->nis, b->nis, 1e-9 * (1.0 + b->nis)) << "after step " << k;
    EXPECT_NEAR(a->log_det_ratio, b->log_det_ratio, 1e-9) << "after step " << k;
  }
  expect_near(deferred.state(), at_once.state(), 1e-12);
  expect_near(deferred.covariance(), at_once.covariance(), 1e-10);
  // A copy carries what is pending with it.
  AugmentedEkf copy = correlated_filter();
  copy.range_bearing(0, -1, seen[0].point, seen[0].m, true);
  const AugmentedEkf copied = copy;
  expect_near(copied.covariance(), copy.covariance(), 0.0);
}

/// The correlated filter with a calibration that the own robot's
/// sightings have correlated with the rest of the state.
AugmentedEkf calibrated_filter() {
  AugmentedEkf ekf = correlated_filter();
  OdometryCalibration prior;
  prior.mean << 0.05, -0.08, 0.03, 0.04;
  prior.covariance = Eigen::Vector4d(0.01, 0.012, 0.008, 0.01).asDiagonal();
  ekf.add_odometry_calibration(prior);
  ekf.predict_odometry(0, {250.0, 60.0, 0.4}, Eigen::Vector3d(30.0, 30.0, 1e-4).asDiagonal());
  for (const MapSighting& s : sightings(ekf)) ekf.range_bearing(0, -1, s.point, s.m, true);
  ekf.range_bearing(0, ekf.robot_index(2), Eigen::Vector2d::Zero(), polar(2500.0, -0.4), true);
  return ekf;
}

/// The own pose after the calibrated motion model, from the whole state.
Eigen::VectorXd calibrated_motion(const Eigen::VectorXd& x, int k, const core::OdometryDelta& delta) {
  const OdometryCalibration c{x.segment<4>(k), Eigen::Matrix4d::Zero()};
  const core::RobotPose moved = core::RobotPose(x[0], x[1], x[2]) * c.corrected(delta);
  Eigen::VectorXd out = x;
  out.head<3>() << moved.x(), moved.y(), moved.theta();
  return out;
}

TEST(AugmentedEkf, TheCalibratedOdometryIsTheLinearisedMotionModel) {
  AugmentedEkf ekf = calibrated_filter();
  const int k = ekf.calibration_index();
  ASSERT_EQ(k, ekf.dim() - AugmentedEkf::kCalibrationDim);
  const Eigen::VectorXd x = ekf.state();
  const Eigen::MatrixXd P = ekf.covariance();
  ASSERT_GT((P.block<3, 4>(0, k).norm()), 0.0) << "the sightings did not correlate pose and calibration";
  const core::OdometryDelta delta(180.0, -40.0, 0.25);
  const Eigen::Matrix3d Q = Eigen::Vector3d(50.0, 40.0, 2e-4).asDiagonal();
  ekf.predict_odometry(0, delta, Q);

  // F by central differences of the motion over the whole state.
  const int n = ekf.dim();
  Eigen::MatrixXd F(n, n);
  for (int j = 0; j < n; ++j) {
    const double h = j == 2 || j >= k ? 1e-6 : 1e-3;
    Eigen::VectorXd plus = x, minus = x;
    plus[j] += h;
    minus[j] -= h;
    F.col(j) = (calibrated_motion(plus, k, delta) - calibrated_motion(minus, k, delta)) / (2.0 * h);
  }
  Eigen::Matrix3d G = Eigen::Matrix3d::Identity();
  G.topLeftCorner<2, 2>() << std::cos(x[2]), -std::sin(x[2]), std::sin(x[2]), std::cos(x[2]);
  Eigen::MatrixXd expected = F * P * F.transpose();
  expected.topLeftCorner<3, 3>() += G * Q * G.transpose();
  expect_near(ekf.state(), calibrated_motion(x, k, delta), 1e-12);
  // Normalised by the variances: the mm^2 entries would otherwise hide an
  // error in the heading's and the calibration's (rad^2, 1e-3).
  const Eigen::VectorXd inv_sigma = expected.diagonal().cwiseSqrt().cwiseInverse();
  const Eigen::MatrixXd scaled_error = inv_sigma.asDiagonal() * (ekf.covariance() - expected) * inv_sigma.asDiagonal();
  EXPECT_LE(scaled_error.cwiseAbs().maxCoeff(), 1e-6) << scaled_error;
  // The calibration turned the pose by its turn scale and drift.
  EXPECT_NEAR(core::angle_difference(ekf.state()[2], x[2]), 0.25 * (1.0 + x[k + 2]) + x[k + 3] * std::hypot(180.0, -40.0) * 1e-3, 1e-12);
  EXPECT_GT(std::abs(x[k + 2]), 0.01);
  // A teammate's odometry is its own: the calibration leaves it alone.
  AugmentedEkf mate = calibrated_filter();
  const core::RobotPose before = mate.robot_pose(1);
  mate.predict_odometry(1, delta, Q);
  const core::RobotPose after = before * delta;
  EXPECT_NEAR(mate.robot_pose(1).x(), after.x(), 1e-9);
  EXPECT_NEAR(mate.robot_pose(1).theta(), after.theta(), 1e-12);
}

TEST(AugmentedEkf, TheCalibrationStaysTheLastBlockThroughObjectsAndRobotsComingAndGoing) {
  AugmentedEkf ekf = calibrated_filter();
  const OdometryCalibration before = ekf.odometry_calibration();
  const Eigen::MatrixXd P = ekf.covariance();
  const int k = ekf.calibration_index();
  const Eigen::Matrix<double, 3, 4> own_cross = P.block<3, 4>(0, k);

  const int object = ekf.add_object(0, polar(1500.0, 0.3), 1e5);
  ASSERT_EQ(ekf.calibration_index(), k + AugmentedEkf::kObjectDim);
  expect_near(ekf.odometry_calibration().mean, before.mean, 0.0);
  expect_near(ekf.odometry_calibration().covariance, before.covariance, 0.0);
  expect_near(ekf.covariance().block<3, 4>(0, ekf.calibration_index()), own_cross, 0.0);
  // The new object is correlated with the calibration through the own pose.
  const Eigen::MatrixXd Pn = ekf.covariance();
  EXPECT_GT((Pn.block<2, 4>(ekf.object_index(object), ekf.calibration_index()).norm()), 0.0);
  expect_near(Pn, Pn.transpose(), 1e-12);

  ekf.remove_robot(1);
  ekf.remove_object(0);
  ASSERT_EQ(ekf.calibration_index(), ekf.dim() - AugmentedEkf::kCalibrationDim);
  expect_near(ekf.odometry_calibration().mean, before.mean, 0.0);
  expect_near(ekf.covariance().block<3, 4>(0, ekf.calibration_index()), own_cross, 0.0);
  EXPECT_THROW(ekf.add_odometry_calibration({}), std::logic_error);
}

}  // namespace
}  // namespace slat::perception::localization
