// The filter on synthetic runs: consistency (NEES, NIS) also with a camera
// error correlated in time, the odometry's noise and calibration,
// convergence and relocalization when lost.
#include "walk.hpp"

#include <gtest/gtest.h>

namespace slat::perception::localization {
namespace {

using testing::Walk;
using testing::kFrame;
using testing::kOwnJersey;
using testing::walk_motion;

TEST(Localizer, NeesWithinChiSquareBoundsOnASyntheticRun) {
  const core::RobotPose start(-2500.0, -1000.0, 0.2);
  Walk run(11, start);
  // The prior is drawn from the covariance it claims.
  const Eigen::Matrix3d P0 = pose_covariance(100.0, 100.0, 0.05);
  const core::RobotPose guess(start.x() + run.world.gauss(100.0), start.y() + run.world.gauss(100.0),
                              start.theta() + run.world.gauss(0.05));
  run.localizer.reset({{guess, P0}}, run.stamp);
  // Chi-square, 3 dof, two-sided 99%.
  constexpr double kLow = 0.0717;
  constexpr double kHigh = 12.838;
  std::size_t steps = 0;
  std::size_t inside = 0;
  for (std::size_t i = 0; i < 1800; ++i) {  // 60 s
    run.step(walk_motion(i));
    if (i % 3 != 2) continue;
    const auto& ekf = run.localizer.best().ekf;
    const double e = testing::nees(run.truth, ekf.robot_pose(0), ekf.robot_covariance(0));
    ++steps;
    inside += (e >= kLow && e <= kHigh) ? 1 : 0;
  }
  const double share = static_cast<double>(inside) / static_cast<double>(steps);
  RecordProperty("nees_inside_share", std::to_string(share));
  EXPECT_GE(share, 0.9) << inside << " of " << steps << " keyframes";
  EXPECT_LT(run.position_error(), 150.0);
  const auto stats = run.localizer.statistics();
  EXPECT_EQ(stats.keyframes, steps);
  EXPECT_GT(stats.measurements, 3 * steps);
  EXPECT_NEAR(stats.nis_per_dof_mean, 1.0, 0.5);
}

// The camera's orientation error is shared by a frame's measurements and
// changes slowly (0.3 s, as the sim's and a walking NAO's): frames close in
// time carry nearly the same error. Taken as independent, 30 frames a second
// make the filter sure of what one error put there. (The synthetic world's
// camera errs as the filter's model says, association.camera_error.)
struct Consistency {
  double nees_mean = 0;
  double above_bound = 0;  // share of frames with NEES above the two-sided 99 % bound
  double position_rmse = 0;
};

Consistency consistency_with_camera_sway(double correlation_s, std::size_t keyframe_every, unsigned seed) {
  const core::RobotPose start(-2500.0, -1000.0, 0.2);
  LocalizationParams p;
  Walk run(seed, start, p);  // the world's sway: the filter's default model
  p.association.camera_error.correlation_s = correlation_s;
  run.localizer = Localizer(p, run.world.field(), 1, kOwnJersey);
  run.localizer.reset({{start, pose_covariance(30.0, 30.0, 0.02)}}, run.stamp);
  constexpr double kHigh = 12.838;  // chi-square, 3 dof, two-sided 99 %
  Consistency c;
  double squared = 0;
  std::size_t frames = 0;
  for (std::size_t i = 0; i < 1800; ++i) {  // 60 s
    run.step(walk_motion(i), keyframe_every);
    if (i < 90) continue;
    const auto& ekf = run.localizer.best().ekf;
    const double e = testing::nees(run.truth, ekf.robot_pose(0), ekf.robot_covariance(0));
    c.nees_mean += e;
    c.above_bound += e > kHigh ? 1.0 : 0.0;
    squared += std::pow(run.position_error(), 2);
    ++frames;
  }
  c.nees_mean /= static_cast<double>(frames);
  c.above_bound /= static_cast<double>(frames);
  c.position_rmse = std::sqrt(squared / static_cast<double>(frames));
  return c;
}

TEST(Localizer, ACameraErrorCorrelatedInTimeDoesNotMakeTheFilterOverconfident) {
  for (unsigned seed : {1u, 2u, 3u, 4u}) {
    SCOPED_TRACE(seed);
    // Every frame a keyframe: taken as independent, NEES means of 5-9 and
    // 5-22 % of the frames above the bound; modelled, the mean falls by a
    // third or more and the share above the bound by 2.8x or more, and the
    // error does not grow. (What keeps the mean above 3 is the error shared
    // within a frame, which the filter does not model.)
    const Consistency independent = consistency_with_camera_sway(0.0, 1, seed);
    const Consistency correlated = consistency_with_camera_sway(0.3, 1, seed);
    std::printf("[ nees     ] seed %u, every frame: independent mean %.2f, above %.1f %%, %.1f mm; correlated %.2f, "
                "%.1f %%, %.1f mm\n",
                seed, independent.nees_mean, 100 * independent.above_bound, independent.position_rmse,
                correlated.nees_mean, 100 * correlated.above_bound, correlated.position_rmse);
    EXPECT_LT(correlated.nees_mean, 0.75 * independent.nees_mean);
    EXPECT_GT(correlated.nees_mean, 2.0);  // and not far the other way either
    EXPECT_LT(correlated.above_bound, 0.5 * independent.above_bound);
    EXPECT_LT(correlated.above_bound, 0.07);
    EXPECT_LT(correlated.position_rmse, 1.05 * independent.position_rmse);
    // A keyframe every 0.5 s: the error has mostly changed by the next one,
    // and the filter is nearly as it was.
    const Consistency sparse_independent = consistency_with_camera_sway(0.0, 15, seed);
    const Consistency sparse_correlated = consistency_with_camera_sway(0.3, 15, seed);
    EXPECT_NEAR(sparse_correlated.nees_mean / sparse_independent.nees_mean, 1.0, 0.1);
  }
}

// A blind turn (facing a goal's net, nothing to see) predicted in many
// frames must be as uncertain as the same turn in a few: a sigma in
// proportion to each step made a half turn in 100 frames ten times surer
// than in one, and the filter sure of a heading 0.11 rad off.
TEST(Localizer, OdometryNoiseGrowsWithTheTurnNotWithTheNumberOfPredictions) {
  const auto field = core::FieldModel::from_dimensions({});
  LocalizationParams params;
  params.odometry.calibration.enabled = false;  // its turn scale adds (pi sigma)^2, however split
  const auto heading_variance_after_half_turn = [&](int steps) {
    Localizer localizer(params, field, 1, kOwnJersey);
    localizer.reset({{core::RobotPose(-2000.0, 0.0, 0.0), pose_covariance(20.0, 20.0, 0.01)}}, kFrame);
    const core::Nanoseconds total = 3 * core::kNanosPerSecond;
    for (int i = 1; i <= steps; ++i) {
      localizer.predict(kFrame + total * i / steps, core::OdometryDelta(0.0, 0.0, core::kPi / steps));
    }
    return localizer.best().ekf.robot_covariance(0)(2, 2);
  };
  const double few = heading_variance_after_half_turn(10);
  const double many = heading_variance_after_half_turn(100);
  EXPECT_NEAR(many, few, 1e-9 * few);
  const auto& n = params.odometry;
  const double expected = 0.01 * 0.01 + n.rotation_per_sqrt_rad * n.rotation_per_sqrt_rad * core::kPi +
                          n.rotation_per_second_rad * n.rotation_per_second_rad * 3.0;
  EXPECT_NEAR(many, expected, 1e-9 * expected);
}

// A NAO walks further than its odometry says, and turns as it walks. The
// filter learns that from keyframes, and the odometry between keyframes
// then follows the truth instead of drifting the same way every time.
TEST(Localizer, LearnsTheOdometrysSystematicErrorFromItsKeyframes) {
  const core::RobotPose start(-2500.0, -1000.0, 0.2);
  struct Outcome {
    OdometryCalibration learnt;
    double blind_error_mm = 0;  // of the motion estimated over a blind 2 s walk
    core::OdometryDelta corrected;  // 1 m forward as the teammates are told it
  };
  const auto walk = [&](bool calibrated) {
    LocalizationParams p;
    p.odometry.calibration.enabled = calibrated;
    // Little random noise (the sim's, drawn from this model too), so that
    // the systematic error is what the blind walk shows.
    p.odometry.translation_per_sqrt_mm = 0.3;
    p.odometry.rotation_per_sqrt_mm = 0.0003;
    p.odometry.rotation_per_sqrt_rad = 0.01;
    Walk run(5, start, p);
    run.walk_error.mean << 0.06, 0.0, -0.04, 0.05;
    run.localizer.reset({{start, pose_covariance(50.0, 50.0, 0.02)}}, run.stamp);
    std::size_t i = 0;
    for (; i < 1800; ++i) run.step(walk_motion(i), 15);  // 60 s, a keyframe every 0.5 s
    const core::RobotPose truth_before = run.truth;
    const core::RobotPose estimate_before = run.localizer.best().ekf.robot_pose(0);
    for (const std::size_t end = i + 60; i < end; ++i) run.move(walk_motion(i + 150), 1000);  // walking and turning
    const auto truth_motion = relative_pose(truth_before, run.truth);
    const auto estimated_motion = relative_pose(estimate_before, run.localizer.best().ekf.robot_pose(0));
    return Outcome{run.localizer.best().ekf.odometry_calibration(),
                   core::distance(truth_motion.position(), estimated_motion.position()),
                   run.localizer.corrected_odometry({1000.0, 0.0, 0.0})};
  };
  const Outcome with = walk(true);
  const Outcome without = walk(false);
  RecordProperty("blind_error_calibrated_mm", std::to_string(with.blind_error_mm));
  RecordProperty("blind_error_uncalibrated_mm", std::to_string(without.blind_error_mm));
  EXPECT_NEAR(with.learnt.mean[OdometryCalibration::kForwardScale], 0.06, 0.015);
  EXPECT_NEAR(with.learnt.mean[OdometryCalibration::kTurnScale], -0.04, 0.02);
  EXPECT_NEAR(with.learnt.mean[OdometryCalibration::kDriftRadPerM], 0.05, 0.015);
  EXPECT_GT(without.blind_error_mm, 15.0);  // 6 % of 400 mm, and the drift
  EXPECT_LT(with.blind_error_mm, 0.4 * without.blind_error_mm);
  // The teammates are told the corrected odometry.
  EXPECT_NEAR(with.corrected.x(), 1000.0 * (1.0 + with.learnt.mean[OdometryCalibration::kForwardScale]), 1e-9);
  EXPECT_NEAR(with.corrected.theta(), with.learnt.mean[OdometryCalibration::kDriftRadPerM], 1e-12);
  EXPECT_EQ(without.corrected.x(), 1000.0);
  // Off, the filter has no calibration block at all.
  EXPECT_EQ(without.learnt.covariance.norm(), 0.0);
}

TEST(Localizer, ConvergesFromAWrongInitialPose) {
  const core::RobotPose start(-2000.0, 800.0, -0.4);
  Walk run(5, start);
  const core::RobotPose wrong(start.x() + 700.0, start.y() - 500.0, start.theta() + 0.4);
  run.localizer.reset({{wrong, pose_covariance(800.0, 800.0, 0.5)}}, run.stamp);
  for (std::size_t i = 0; i < 450; ++i) run.step(walk_motion(i));  // 15 s
  EXPECT_LT(run.position_error(), 150.0);
  EXPECT_LT(run.heading_error(), core::deg_to_rad(5.0));
}

TEST(Localizer, RelocalizesWhenItsPoseIsLost) {
  // The robot is carried 2 m away while the filter believes it stands still
  // with a tight covariance: nothing it sees associates any more.
  const core::RobotPose start(-1800.0, -600.0, 0.5);
  Walk run(21, start);
  run.localizer.reset({{start, pose_covariance(50.0, 50.0, 0.03)}}, run.stamp);
  for (std::size_t i = 0; i < 60; ++i) run.step(walk_motion(i));
  run.truth = core::RobotPose(run.truth.x() + 900.0, run.truth.y() + 700.0, run.truth.theta() - 0.4);
  for (std::size_t i = 60; i < 600; ++i) run.step(walk_motion(i));
  EXPECT_GE(run.localizer.statistics().relocalizations, 1u);
  EXPECT_LT(run.position_error(), 200.0);
  EXPECT_LT(run.heading_error(), core::deg_to_rad(6.0));
}

TEST(Localizer, RelocalizesOnTheGoalLineWhereACornerHasTwoExplanations) {
  // The striker stands on the goal line looking along it and sees little
  // (2 m): a T corner, the line, now and then a post. Pushed 1 m along the
  // line and turned 0.2 rad, it is lost. Before, two things went wrong:
  // its keyframes held one or two field measurements, too few to count
  // towards being lost, so it stood 1 m off with a 15 mm sigma for good; and
  // once lost, the one widened Gaussian took the T for the next one along
  // the line, 900 mm on (11 of 20 seeds ended 1.6 m off). The frame's
  // explanations near the estimate are now hypotheses of their own.
  for (unsigned seed = 1; seed <= 10; ++seed) {
    Walk run(seed, core::RobotPose(4600.0, 300.0, -core::kPi / 2));
    run.localizer.reset({{run.truth, pose_covariance(30.0, 30.0, 0.02)}}, run.stamp);
    double worst_late = 0.0;
    for (std::size_t i = 0; i < 450; ++i) {  // 15 s, pushed after 2 s
      if (i == 60) run.truth = core::RobotPose(run.truth.x(), run.truth.y() + 1000.0, run.truth.theta() + 0.2);
      if (!run.move({})) continue;
      ViewCone v = run.view();
      v.max_range_mm = 2000.0;
      run.localizer.update_keyframe(run.stamp, run.world.see(run.truth, v), v);
      if (i >= 300) worst_late = std::max(worst_late, run.position_error());
    }
    EXPECT_GE(run.localizer.statistics().relocalizations, 1u) << "seed " << seed;
    EXPECT_LT(worst_late, 150.0) << "seed " << seed;
    EXPECT_LT(run.heading_error(), core::deg_to_rad(3.0)) << "seed " << seed;
  }
}

}  // namespace
}  // namespace slat::perception::localization
