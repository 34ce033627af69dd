// MR-SLAT localization and tracking on synthetic runs built from the field
// model (synthetic.hpp): consistency, convergence, the mirror hypothesis,
// tracks, teammates' messages (duplicates, order, lateness).
#include "synthetic.hpp"

#include "slat/perception/localization/localizer.hpp"
#include "slat/perception/localization/pose_from_one_frame.hpp"
#include "slat/perception/team/team_message.hpp"
#include "slat/perception/world_model.hpp"
#include "slat/shm/schema.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <set>

namespace slat::perception::localization {
namespace {

using testing::kFrame;
using testing::SeenRobot;
using testing::SyntheticWorld;

constexpr std::uint8_t kOwnJersey = 1;
constexpr std::uint8_t kOpponentJersey = 2;

/// A walking robot: the truth, what it perceives, and its filter.
struct Walk {
  SyntheticWorld world;
  LocalizationParams params;
  Localizer localizer;
  core::RobotPose truth;
  core::Nanoseconds stamp = kFrame;
  std::size_t frame = 0;
  bool head_scans = true;
  // The walk's systematic error: the truth moves by the odometry as this
  // corrects it (none by default).
  OdometryCalibration walk_error{Eigen::Vector4d::Zero(), Eigen::Matrix4d::Zero()};

  Walk(unsigned seed, const core::RobotPose& start, const LocalizationParams& p = {}, int player = 1)
      : world(seed, p), params(p), localizer(p, world.field(), player, kOwnJersey), truth(start) {}

  ViewCone view() const {
    ViewCone v = localizer.default_view();
    // The head turns left and right every 4 s, as a searching NAO's does.
    if (head_scans) v.centre_bearing_rad = 0.9 * std::sin(2.0 * core::kPi * static_cast<double>(frame) / 120.0);
    return v;
  }

  /// One frame: move by `motion` (robot frame) and predict; whether this
  /// is a keyframe (every `keyframe_every`-th frame), for tests that make
  /// its detections themselves.
  bool move(const core::OdometryDelta& motion, std::size_t keyframe_every = 3) {
    truth = truth * walk_error.corrected(motion);
    stamp += kFrame;
    ++frame;
    localizer.predict(stamp, world.odometry(motion, core::to_seconds(kFrame)));
    world.sway(core::to_seconds(kFrame), motion.x() != 0.0 || motion.y() != 0.0 || motion.theta() != 0.0);
    return frame % keyframe_every == 0;
  }

  /// One frame, and on keyframes an update with what the camera sees.
  void step(const core::OdometryDelta& motion, std::size_t keyframe_every = 3,
            const std::vector<SeenRobot>& robots = {}, std::optional<core::Point2<core::FieldFrame>> ball = {}) {
    if (!move(motion, keyframe_every)) return;
    const ViewCone v = view();
    localizer.update_keyframe(stamp, world.see(truth, v, robots, ball), v);
  }

  double position_error() const { return core::distance(truth.position(), localizer.best().ekf.robot_pose(0).position()); }
  double heading_error() const {
    return std::abs(core::angle_difference(truth.theta(), localizer.best().ekf.robot_pose(0).theta()));
  }
};

/// Walks a rounded rectangle through both halves.
core::OdometryDelta walk_motion(std::size_t frame) {
  const double speed = 200.0 / 30.0;                              // mm per frame
  const double turn = (frame / 150) % 2 == 1 ? 0.4 / 30.0 : 0.0;  // turns every other 5 s
  return {speed, 0.0, turn};
}

/// A teammate's message as slat-perception and slat-net build it.
net::TeamMeasurement teammate_message(SyntheticWorld& world, int player, std::uint32_t sequence,
                                      core::Nanoseconds stamp, const core::RobotPose& pose,
                                      const core::OdometryDelta& odometry, const std::vector<SeenRobot>& robots,
                                      const ViewCone& view) {
  const Detections d = world.see(pose, view, robots);
  net::TeamMeasurement m = team_message(d, stamp, odometry, 0.5);
  add_view(m, view);
  m.team = 1;
  m.player = player;
  m.sequence = sequence;
  m.pose_x_mm = pose.x() + world.gauss(30.0);
  m.pose_y_mm = pose.y() + world.gauss(30.0);
  m.pose_theta_rad = pose.theta() + world.gauss(0.02);
  m.pose_covariance = {900.0, 0, 0, 0, 900.0, 0, 0, 0, 4e-4};
  return m;
}

// --- representations and parameters ---------------------------------------

TEST(WorldModel, IsABoardRepresentation) {
  static_assert(shm::Representation<WorldModel>);
  static_assert(shm::Representation<TrackEstimate>);
  const auto info = shm::describe<WorldModel>();
  EXPECT_EQ(info.name, "WorldModel");
  EXPECT_EQ(info.size, sizeof(WorldModel));
}

TEST(LocalizationParams, LoadsTheShippedConfig) {
  const auto p = LocalizationParams::load(std::string(SLAT_SOURCE_DIR) + "/config");
  EXPECT_EQ(p.association.max_hypotheses, 8u);
  EXPECT_GT(p.association.gate, 0.0);
  EXPECT_EQ(p.initial_poses.kickoff.size(), 5u);
  EXPECT_EQ(p.association.camera_error.correlation_s, 0.3);
}

TEST(LocalizationParams, BadValuesNameFileLineAndKey) {
  try {
    LocalizationParams::from_config(core::ConfigNode::parse("association:\n  gate: -1\n", "loc.yaml"));
    FAIL() << "accepted a negative gate";
  } catch (const core::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("loc.yaml:2: association.gate"), std::string::npos) << e.what();
  }
  EXPECT_THROW(LocalizationParams::from_config(core::ConfigNode::parse("tracks:\n  max_track: 3\n", "loc.yaml")),
               core::ConfigError);
  try {
    LocalizationParams::from_config(
        core::ConfigNode::parse("association:\n  camera_error:\n    correlation_s: -0.3\n", "loc.yaml"));
    FAIL() << "accepted a negative correlation time";
  } catch (const core::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("loc.yaml:3: association.camera_error.correlation_s"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(LocalizationParams::from_config(
                   core::ConfigNode::parse("association:\n  camera_error:\n    max_scale: 0.5\n", "loc.yaml")),
               core::ConfigError);
  // The per-step sigmas of before are gone: an old config says so, it is not read with other units.
  EXPECT_THROW(LocalizationParams::from_config(
                   core::ConfigNode::parse("odometry:\n  translation_ratio: 0.1\n", "loc.yaml")),
               core::ConfigError);
  EXPECT_THROW(LocalizationParams::from_config(
                   core::ConfigNode::parse("odometry:\n  rotation_per_sqrt_rad: -0.1\n", "loc.yaml")),
               core::ConfigError);
  EXPECT_THROW(LocalizationParams::from_config(
                   core::ConfigNode::parse("initial_poses:\n  kickoff: [[1, 2]]\n", "loc.yaml")),
               core::ConfigError);
  try {
    LocalizationParams::from_config(core::ConfigNode::parse(
        "ball:\n  own_kick:\n    ahead_min_mm: 300\n    ahead_max_mm: 200\n", "loc.yaml"));
    FAIL() << "accepted a reach that ends before it starts";
  } catch (const core::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("ball.own_kick.ahead_max_mm"), std::string::npos) << e.what();
  }
}

TEST(InitialPoses, ComeFromTheGameState) {
  const auto field = core::FieldModel::from_dimensions({});
  const InitialPoseParams p;
  const auto ready = initial_poses(StartSituation::ready_sidelines, 2, p, field);
  ASSERT_EQ(ready.size(), 2 * p.sideline_x_mm.size());
  for (const auto& g : ready) {
    EXPECT_LE(g.pose.x(), 0.0);  // own half
    EXPECT_DOUBLE_EQ(std::abs(g.pose.y()), 3000.0);
    EXPECT_NEAR(g.pose.theta(), g.pose.y() > 0 ? -core::kPi / 2 : core::kPi / 2, 1e-12);  // facing in
  }
  const auto kickoff = initial_poses(StartSituation::kickoff_positions, 1, p, field);
  ASSERT_EQ(kickoff.size(), 1u);
  EXPECT_DOUBLE_EQ(kickoff[0].pose.x(), p.kickoff[0][0]);
  EXPECT_EQ(initial_poses(StartSituation::penalty_return, 3, p, field).size(), 2u);
  EXPECT_THROW(initial_poses(StartSituation::kickoff_positions, 9, p, field), std::invalid_argument);
  EXPECT_TRUE(mirrored(mirrored(core::RobotPose(1, 2, 0.3))).is_approx(core::RobotPose(1, 2, 0.3)));
}

// READY after INITIAL: a robot already localized on its sideline keeps its
// estimate (a restart would report the first keyframe's favourite of the
// sideline hypotheses); one that is somewhere else restarts from them.
TEST(Localizer, AGameStateRestartKeepsAnEstimateThatIsAlreadyThere) {
  const auto field = core::FieldModel::from_dimensions({});
  const LocalizationParams params;
  Localizer localizer(params, field, 2, kOwnJersey);
  const core::RobotPose on_sideline(-2200, -3010, core::kPi / 2 + 0.02);
  localizer.reset({{on_sideline, pose_covariance(50.0, 50.0, 0.03)}}, kFrame);
  EXPECT_FALSE(localizer.restart_unless_there(StartSituation::ready_sidelines, 2 * kFrame));
  EXPECT_EQ(localizer.hypotheses().size(), 1u);
  EXPECT_TRUE(localizer.best().ekf.robot_pose(0).is_approx(on_sideline));
  const core::RobotPose mid_field(1500, 200, 0.0);
  localizer.reset({{mid_field, pose_covariance(50.0, 50.0, 0.03)}}, kFrame);
  EXPECT_TRUE(localizer.restart_unless_there(StartSituation::ready_sidelines, 2 * kFrame));
  EXPECT_EQ(localizer.hypotheses().size(), initial_poses(StartSituation::ready_sidelines, 2, params.initial_poses,
                                                         field).size());
  // The mirror of a sideline pose (the opponent half) is not there either.
  localizer.reset({{mirrored(on_sideline), pose_covariance(50.0, 50.0, 0.03)}}, kFrame);
  EXPECT_TRUE(localizer.restart_unless_there(StartSituation::ready_sidelines, 2 * kFrame));
}

// --- the filter -------------------------------------------------------------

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

/// What detection also reports in front of a goal: its frame on the ground
/// (the back bar 500 mm behind the line, the side bars, their corners) and
/// goal-area lines that run on into the net behind the goal line.
void add_goal_clutter(SyntheticWorld& world, const core::RobotPose& truth, const ViewCone& view, Detections& d) {
  using P = core::Point2<core::FieldFrame>;
  const auto to_robot = truth.inverse();
  const auto add_line = [&](const P& a, const P& b) {
    const auto la = to_robot * a, lb = to_robot * b;
    if (!SyntheticWorld::in_view(la, view) || !SyntheticWorld::in_view(lb, view) || d.line_count >= Detections::kMaxLines) {
      return;
    }
    auto& l = d.lines[d.line_count++];
    l.a = SyntheticWorld::point(world.measure(la, world.landmark_noise));
    l.b = SyntheticWorld::point(world.measure(lb, world.landmark_noise));
    l.closest = world.measure(core::Segment2<core::RobotFrame>{la, lb}.closest_point({0.0, 0.0}), world.landmark_noise);
    l.support = 20;
  };
  const auto add_corner = [&](LandmarkKind kind, const P& at) {
    const auto local = to_robot * at;
    if (!SyntheticWorld::in_view(local, view) || d.landmark_count >= Detections::kMaxLandmarks) return;
    auto& l = d.landmarks[d.landmark_count++];
    l.kind = kind;
    l.measurement = world.measure(local, world.landmark_noise);
    l.position = SyntheticWorld::point(l.measurement);
    l.score = 1.0f;
  };
  add_line({5000.0, -750.0}, {5000.0, 750.0});
  for (const double side : {-1.0, 1.0}) {
    add_line({4550.0, side * 800.0}, {4980.0, side * 800.0});
    add_line({4000.0, side * 1100.0}, {5150.0, side * 1240.0});
    add_corner(LandmarkKind::l_corner, {5000.0, side * 800.0});
    add_corner(LandmarkKind::t_corner, {4500.0, side * 790.0});
  }
}

struct GoalWalk {
  double worst_error_mm = 0.0;
  std::size_t unassociated = 0;  // measurements, over all keyframes
  std::size_t keyframes = 0;
};

/// Walks sideways in front of the opponent goal, looking at it.
GoalWalk walk_past_the_goal(Walk& run, const GoalClutterZone& map_clutter) {
  run.params.association.map_clutter = map_clutter;
  run.localizer = Localizer(run.params, run.world.field(), 1, kOwnJersey);
  run.localizer.reset({{run.truth, pose_covariance(30.0, 30.0, 0.02)}}, run.stamp);
  GoalWalk out;
  for (std::size_t i = 0; i < 300; ++i) {  // 10 s, 900 mm
    if (!run.move({0.0, 3.0, 0.0})) continue;
    ViewCone v = run.view();
    v.max_range_mm = 2000.0;  // close to the goal the camera sees little of the field's lines
    Detections d = run.world.see(run.truth, v);
    add_goal_clutter(run.world, run.truth, v, d);
    run.localizer.update_keyframe(run.stamp, d, v);
    out.worst_error_mm = std::max(out.worst_error_mm, run.position_error());
    out.unassociated += run.localizer.statistics().last_keyframe_unassociated;
    ++out.keyframes;
  }
  return out;
}

TEST(Localizer, TheGoalsFrameOnTheGroundIsNotTakenForFieldLines) {
  const core::RobotPose start(3500.0, -450.0, 0.0);
  Walk run(31, start);
  const GoalWalk walk = walk_past_the_goal(run, LocalizationParams{}.association.map_clutter);
  EXPECT_LT(walk.worst_error_mm, 100.0);
  EXPECT_EQ(run.localizer.statistics().relocalizations, 0u);
  // Unassociated measurements are what makes a filter believe it is lost;
  // the goal's frame gives about three per keyframe unless it is excluded.
  Walk blind(31, start);
  const GoalWalk counted = walk_past_the_goal(blind, GoalClutterZone{0.0, 1e9, 1e9});
  EXPECT_GE(counted.unassociated, 2 * counted.keyframes);
  EXPECT_LE(walk.unassociated, walk.keyframes / 10);
}

TEST(Localizer, ARobotPushedInTheGoalRelocalizesOnTheCarpet) {
  // The default game's striker walked into the goal (x 4.8 m, the carpet
  // ends at 5.2 m). The net's lines did not associate, it believed itself
  // lost and searched the frame's explanations within 1.6 m: it took one
  // 1.5 m behind the goal, off the carpet, for 1.1 s. The search is now
  // clipped to the carpet. Here a push makes it lost in the same place,
  // with the goal's clutter counted; these synthetic frames are cleaner
  // than the game's (no net lines), and found no off-carpet explanation
  // before the clip either.
  for (unsigned seed = 1; seed <= 6; ++seed) {
    Walk run(seed, core::RobotPose(4850.0, -400.0, 2.7));
    run.params.association.map_clutter = GoalClutterZone{0.0, 1e9, 1e9};
    run.localizer = Localizer(run.params, run.world.field(), 1, kOwnJersey);
    run.localizer.reset({{run.truth, pose_covariance(30.0, 30.0, 0.02)}}, run.stamp);
    const auto carpet = run.world.field().carpet_area();
    double worst_off_carpet = 0.0;
    for (std::size_t i = 0; i < 240; ++i) {  // 8 s, pushed after 1 s
      if (i == 30) run.truth = core::RobotPose(run.truth.x() + 250.0, run.truth.y() + 500.0, run.truth.theta() + 0.3);
      if (!run.move({})) continue;
      ViewCone v = run.view();
      v.max_range_mm = 3000.0;
      Detections d = run.world.see(run.truth, v);
      add_goal_clutter(run.world, run.truth, v, d);
      run.localizer.update_keyframe(run.stamp, d, v);
      for (const auto& h : run.localizer.hypotheses()) {
        const auto p = h.ekf.robot_pose(0).position();
        const double off = std::max({carpet.x_min - p.x, p.x - carpet.x_max, carpet.y_min - p.y, p.y - carpet.y_max, 0.0});
        worst_off_carpet = std::max(worst_off_carpet, off);
      }
    }
    EXPECT_GE(run.localizer.statistics().relocalizations, 1u) << "seed " << seed;
    EXPECT_LT(worst_off_carpet, 100.0) << "seed " << seed;
    EXPECT_LT(run.position_error(), 150.0) << "seed " << seed;
  }
}

TEST(Localizer, TCornersSeenAsXFromInsideTheGoalStillLocalize) {
  // From inside the goal a T's stem runs on, for detection, past the goal
  // line into the net: the default game's striker saw both T corners of the
  // goal area and the penalty area as X corners, nothing explained them, it
  // believed itself lost and snapped 1 m off. An X may be a T (without
  // that, these seeds relocalized 5-6 times each).
  for (unsigned seed = 1; seed <= 6; ++seed) {
    Walk run(seed, core::RobotPose(4800.0, -600.0, 1.6));
    run.localizer.reset({{run.truth, pose_covariance(30.0, 30.0, 0.02)}}, run.stamp);
    std::size_t x_corners = 0;
    for (std::size_t i = 0; i < 240; ++i) {  // 8 s, turning slowly
      if (!run.move({0.0, 0.0, 0.002})) continue;
      ViewCone v = run.view();
      v.max_range_mm = 3000.0;
      Detections d = run.world.see(run.truth, v);
      // What the striker's keyframes held: the corners as X, no post (seen
      // from behind, a post's foot is the net's).
      std::uint32_t corners = 0;
      for (std::uint32_t k = 0; k < d.landmark_count; ++k) {
        if (d.landmarks[k].kind != LandmarkKind::t_corner) continue;
        d.landmarks[corners] = d.landmarks[k];
        d.landmarks[corners++].kind = LandmarkKind::x_corner;
        ++x_corners;
      }
      d.landmark_count = corners;
      // The stems that ran on into the net are clutter to the localizer:
      // of the lines only the goal line is left.
      std::uint32_t kept = 0;
      for (std::uint32_t k = 0; k < d.line_count; ++k) {
        const auto a = run.truth * core::Point2<core::RobotFrame>(d.lines[k].a.x, d.lines[k].a.y);
        const auto b = run.truth * core::Point2<core::RobotFrame>(d.lines[k].b.x, d.lines[k].b.y);
        if (a.x > 4300.0 && b.x > 4300.0) d.lines[kept++] = d.lines[k];
      }
      d.line_count = kept;
      run.localizer.update_keyframe(run.stamp, d, v);
    }
    EXPECT_GT(x_corners, 40u) << "seed " << seed;
    EXPECT_EQ(run.localizer.statistics().relocalizations, 0u) << "seed " << seed;
    EXPECT_LT(run.position_error(), 100.0) << "seed " << seed;
  }
}

TEST(Localizer, FindsAPoseFromOneFrameWithOnlyTheFieldHalfAsPrior) {
  SyntheticWorld world(41);
  const LocalizationParams params;
  for (const core::RobotPose truth : {core::RobotPose(2000.0, 500.0, core::kPi), core::RobotPose(3000.0, -1000.0, 2.6),
                                      core::RobotPose(1300.0, 1200.0, -2.36), core::RobotPose(800.0, -2200.0, 1.2)}) {
    SCOPED_TRACE(std::to_string(truth.x()) + ", " + std::to_string(truth.y()));
    ViewCone view;
    view.half_angle_rad = 0.53;  // a NAO camera's
    const auto found = pose_from_one_frame(params, world.field(), world.see(truth, view), view);
    ASSERT_TRUE(found);
    // One frame's noise (about 0.1 m at 3 m) stays in the pose, within its covariance.
    const double error = core::distance(found->pose.position(), truth.position());
    const double sigma = std::sqrt(found->covariance(0, 0) + found->covariance(1, 1));
    EXPECT_LT(error, 300.0);
    EXPECT_LT(error, 3.0 * sigma);
    EXPECT_LT(std::abs(core::angle_difference(found->pose.theta(), truth.theta())), 0.15);
  }
}

TEST(Localizer, KeepsTheMirrorAsAHypothesisUntilATeammateBreaksTheSymmetry) {
  const core::RobotPose start(-2200.0, 900.0, -0.3);
  Walk run(7, start);
  // Only the mirror pose given: the filter keeps both (the field is symmetric).
  run.localizer.reset({{mirrored(start), pose_covariance(100.0, 100.0, 0.05)}}, run.stamp, true);
  for (std::size_t i = 0; i < 150; ++i) run.step(walk_motion(i));
  ASSERT_GE(run.localizer.hypotheses().size(), 2u) << "landmarks alone cannot tell the mirror";
  auto near = [&](const core::RobotPose& p, const core::RobotPose& q) { return core::distance(p.position(), q.position()) < 300.0; };
  bool true_kept = false;
  bool mirror_kept = false;
  for (const auto& h : run.localizer.hypotheses()) {
    true_kept = true_kept || near(h.ekf.robot_pose(0), run.truth);
    mirror_kept = mirror_kept || near(h.ekf.robot_pose(0), mirrored(run.truth));
  }
  EXPECT_TRUE(true_kept);
  EXPECT_TRUE(mirror_kept);

  // A teammate that knows where it is sees this robot.
  const core::RobotPose mate(-500.0, 1500.0, core::kPi);
  std::uint32_t seq = 1;
  for (std::size_t i = 150; i < 300; ++i) {
    run.step(walk_motion(i));
    if (i % 12 == 0) {
      const ViewCone wide{0.0, 1.2, 5000.0};
      const auto m = teammate_message(run.world, 2, seq++, run.stamp, mate, {}, {{run.truth.position(), kOwnJersey}}, wide);
      EXPECT_EQ(run.localizer.add_teammate_message(m), MessageResult::applied);
    }
  }
  EXPECT_LT(run.position_error(), 150.0);
  EXPECT_LT(run.heading_error(), core::deg_to_rad(5.0));
  const WorldModel w = run.localizer.world_model();
  EXPECT_GT(w.hypotheses[0].weight, 0.9f);
  EXPECT_EQ(w.teammates[1].valid, 1);
  EXPECT_LT(core::distance(w.teammates[1].pose.position(), mate.position()), 200.0);
}

// --- tracks -----------------------------------------------------------------

TEST(Tracks, ARobotWalkingThroughTheViewGetsOneTrackThatIsDeletedAfterItLeaves) {
  Walk run(3, core::RobotPose(0.0, 0.0, 0.0));
  run.head_scans = false;
  run.localizer.reset({{run.truth, pose_covariance(30.0, 30.0, 0.02)}}, run.stamp);
  core::Point2<core::FieldFrame> opponent(2000.0, -2000.0);
  std::set<std::uint32_t> ids_while_visible;
  for (std::size_t i = 0; i < 30 * 25; ++i) {  // 25 s: walks 6 m across, then stays away
    if (opponent.y < 4000.0) opponent.y += 400.0 / 30.0;
    run.step({}, 2, {{opponent, kOpponentJersey}});
    const auto w = run.localizer.world_model();
    if (std::abs(opponent.y) < 900.0 && i % 2 == 1) {
      ASSERT_EQ(w.track_count, 1u) << "frame " << i;
      ids_while_visible.insert(w.tracks[0].id);
      EXPECT_LT(core::distance(w.tracks[0].position, opponent), 250.0);
    }
    if (std::abs(opponent.y) < 500.0 && i % 2 == 1) {
      EXPECT_NEAR(w.tracks[0].vy, 400.0, 200.0);
    }
  }
  EXPECT_EQ(ids_while_visible.size(), 1u);
  const auto end = run.localizer.world_model();
  EXPECT_EQ(end.track_count, 0u) << "track at " << end.tracks[0].position.x << ", " << end.tracks[0].position.y
                                 << " var " << end.tracks[0].position_covariance[0] << " log-odds "
                                 << end.tracks[0].log_odds << " p_cv " << end.tracks[0].moving_probability;
  EXPECT_EQ(run.localizer.statistics().tracks_created, 1u);
  EXPECT_GE(run.localizer.statistics().tracks_removed, 1u);
}

TEST(Tracks, ARobotNoOneSeesAnyMoreIsForgotten) {
  // Seen for 2 s, then the robot turns its back on it: no miss lowers the
  // track's log-odds out of view, so only the time since anyone saw it can.
  Walk run(6, core::RobotPose(0.0, 0.0, 0.0));
  run.head_scans = false;
  run.localizer.reset({{run.truth, pose_covariance(30.0, 30.0, 0.02)}}, run.stamp);
  const core::Point2<core::FieldFrame> opponent(1500.0, 300.0);
  for (std::size_t i = 0; i < 60; ++i) run.step({}, 2, {{opponent, kOpponentJersey}});
  ASSERT_EQ(run.localizer.world_model().track_count, 1u);
  for (std::size_t i = 0; i < 30; ++i) run.step({0.0, 0.0, core::kPi / 30.0}, 2, {{opponent, kOpponentJersey}});
  const double forget_s = run.params.tracks.forget_after_s;
  std::size_t frames = 0;
  for (; frames < 300 && run.localizer.world_model().track_count > 0; ++frames) {
    run.step({}, 2, {{opponent, kOpponentJersey}});
  }
  const double gone_after_s = static_cast<double>(frames) / 30.0 + 1.0;  // + the turn
  EXPECT_EQ(run.localizer.world_model().track_count, 0u);
  EXPECT_NEAR(gone_after_s, forget_s, 0.5);
}

TEST(Tracks, ARobotHiddenBehindANearerOneIsNotTakenForItsDuplicate) {
  // Two stand in view, the far one 0.45 m straight behind the near one:
  // seen for 2 s (as if beside it), then for 3 s only the near one is. The
  // far one's track is then unseen and, its range uncertain, within the
  // gate of one seen since (what the duplicate test removes); but it is
  // hidden behind it. The view ends between them for those 3 s, so that no
  // miss lowers its log-odds either: this checks the duplicate rule alone.
  // (In a real crossing the hidden one lies in view and is missed, as
  // occlusion is not modelled in the misses; the process test
  // TwoOpponentsCrossingInFrontOfAWatcherKeepTheirTracks covers that.)
  const core::Point2<core::FieldFrame> near(2000.0, 0.0), far(2450.0, 20.0);
  const auto tracks_after_3s_hidden = [&](const LocalizationParams& params) {
    Walk run(7, core::RobotPose(0.0, 0.0, 0.0), params);
    run.localizer.reset({{run.truth, pose_covariance(30.0, 30.0, 0.02)}}, run.stamp);
    const auto see = [&](const std::vector<SeenRobot>& robots, double max_range_mm) {
      ViewCone view = run.localizer.default_view();
      view.max_range_mm = max_range_mm;
      if (run.move({}, 2)) run.localizer.update_keyframe(run.stamp, run.world.see(run.truth, view, robots), view);
    };
    for (std::size_t i = 0; i < 60; ++i) see({{near, kOpponentJersey}, {far, kOpponentJersey}}, 4500.0);
    EXPECT_EQ(run.localizer.world_model().track_count, 2u);
    for (std::size_t i = 0; i < 90; ++i) see({{near, kOpponentJersey}}, 2300.0);
    return run.localizer.world_model().track_count;
  };
  EXPECT_EQ(tracks_after_3s_hidden({}), 2u);
  // Without the occlusion test, it is a duplicate and goes.
  LocalizationParams blind;
  blind.tracks.occlusion_min_depth_mm = 1e6;
  EXPECT_EQ(tracks_after_3s_hidden(blind), 1u);
}

TEST(Tracks, AFalseDetectionSeenOnceIsRemoved) {
  Walk run(4, core::RobotPose(0.0, 0.0, 0.0));
  run.head_scans = false;
  run.localizer.reset({{run.truth, pose_covariance(30.0, 30.0, 0.02)}}, run.stamp);
  run.step({}, 1, {{{2500.0, 300.0}, kOpponentJersey}});
  ASSERT_EQ(run.localizer.world_model().track_count, 1u);
  for (std::size_t i = 0; i < 90; ++i) run.step({}, 1);  // 3 s in view, never seen again
  EXPECT_EQ(run.localizer.world_model().track_count, 0u);
}

TEST(Tracks, ATrackMissedBelowEvenOddsIsKeptButNotReported) {
  // Seen once, then missed twice in view: less likely to exist than not,
  // so the world model does not show it (in the default game such tracks,
  // born of false detections beside a robot, were 600-900 mm off it), but
  // the filter keeps it for removal_time_s: seen again, it is back with its id.
  Walk run(4, core::RobotPose(0.0, 0.0, 0.0));
  run.head_scans = false;
  run.localizer.reset({{run.truth, pose_covariance(30.0, 30.0, 0.02)}}, run.stamp);
  const SeenRobot robot{{2500.0, 300.0}, kOpponentJersey};
  run.step({}, 1, {robot});
  ASSERT_EQ(run.localizer.world_model().track_count, 1u);
  const std::uint32_t id = run.localizer.world_model().tracks[0].id;
  for (std::size_t i = 0; i < 2; ++i) run.step({}, 1);
  EXPECT_EQ(run.localizer.world_model().track_count, 0u);
  EXPECT_EQ(run.localizer.best().tracks.size(), 1u);
  EXPECT_LT(run.localizer.best().tracks[0].log_odds, run.params.tracks.report_min_log_odds);
  run.step({}, 1, {robot});
  const auto w = run.localizer.world_model();
  ASSERT_EQ(w.track_count, 1u);
  EXPECT_EQ(w.tracks[0].id, id);
}

TEST(Tracks, TwoCrossingRobotsKeepTheirIdentities) {
  std::size_t kept = 0;
  constexpr std::size_t kCrossings = 10;
  for (std::size_t c = 0; c < kCrossings; ++c) {
    Walk run(100 + static_cast<unsigned>(c), core::RobotPose(0.0, 0.0, 0.0));
    run.head_scans = false;
    run.localizer.reset({{run.truth, pose_covariance(30.0, 30.0, 0.02)}}, run.stamp);
    // A and B walk at 300 mm/s on crossing paths and meet halfway.
    const double angle = 0.3 + 0.08 * static_cast<double>(c);
    const Eigen::Vector2d centre(2200.0, 0.0);
    const Eigen::Vector2d dir_a(std::sin(angle), std::cos(angle));
    const Eigen::Vector2d dir_b(std::sin(angle), -std::cos(angle));
    Eigen::Vector2d a = centre - 1000.0 * dir_a;
    Eigen::Vector2d b = centre - 1000.0 * dir_b;
    const Eigen::Vector2d va = 300.0 * dir_a;
    const Eigen::Vector2d vb = 300.0 * dir_b;
    std::uint32_t id_a = 0;
    std::uint32_t id_b = 0;
    for (std::size_t i = 0; i < 200; ++i) {  // 6.7 s, crossing after 3.3 s
      a += va / 30.0;
      b += vb / 30.0;
      run.step({}, 2, {{core::Point2<core::FieldFrame>(a), kOpponentJersey}, {core::Point2<core::FieldFrame>(b), kOpponentJersey}});
      if (i == 30) {
        const auto w = run.localizer.world_model();
        ASSERT_EQ(w.track_count, 2u);
        const bool first_is_a = core::distance(w.tracks[0].position, core::Point2<core::FieldFrame>(a)) <
                                core::distance(w.tracks[1].position, core::Point2<core::FieldFrame>(a));
        id_a = w.tracks[first_is_a ? 0 : 1].id;
        id_b = w.tracks[first_is_a ? 1 : 0].id;
      }
    }
    const auto w = run.localizer.world_model();
    bool ok = w.track_count == 2;
    for (std::uint32_t t = 0; t < w.track_count; ++t) {
      const auto& tr = w.tracks[t];
      const auto truth = core::Point2<core::FieldFrame>(tr.id == id_a ? a : b);
      ok = ok && (tr.id == id_a || tr.id == id_b) && core::distance(tr.position, truth) < 300.0;
    }
    kept += ok ? 1 : 0;
  }
  EXPECT_GE(kept, 9u) << kept << " of " << kCrossings << " crossings kept both identities";
}

TEST(Tracks, AStandingRobotIsTakenForStandingAndAveraged) {
  // The standing model's estimate averages every measurement; the moving
  // one's would follow their noise (about 150 mm at 2.5 m).
  Walk run(8, core::RobotPose(0.0, 0.0, 0.0));
  run.head_scans = false;
  run.localizer.reset({{run.truth, pose_covariance(30.0, 30.0, 0.02)}}, run.stamp);
  const core::Point2<core::FieldFrame> opponent(2500.0, 400.0);
  double worst_late = 0.0;
  for (std::size_t i = 0; i < 30 * 8; ++i) {
    run.step({}, 2, {{opponent, kOpponentJersey}});
    const auto w = run.localizer.world_model();
    if (i == 0) continue;  // the first keyframe is at frame 1
    ASSERT_EQ(w.track_count, 1u) << "frame " << i;
    if (i >= 30 * 4) worst_late = std::max(worst_late, core::distance(w.tracks[0].position, opponent));
  }
  const auto w = run.localizer.world_model();
  EXPECT_LT(w.tracks[0].moving_probability, 0.5f);
  EXPECT_LT(worst_late, 100.0) << "after 4 s, the track's worst error";
}

TEST(Tracks, AWalkerSeenOnceASecondIsPredictedAlongItsPath) {
  // Keyframes a second apart, as the gate takes them when nothing else
  // changes: between them the track must walk on (a track that stood still
  // would be 300 mm behind by the next keyframe).
  Walk run(9, core::RobotPose(0.0, 0.0, 0.0));
  run.head_scans = false;
  run.localizer.reset({{run.truth, pose_covariance(30.0, 30.0, 0.02)}}, run.stamp);
  core::Point2<core::FieldFrame> opponent(2200.0, -1500.0);
  std::vector<double> before_keyframe;
  for (std::size_t i = 0; i < 30 * 10; ++i) {  // 300 mm/s for 10 s: y from -1500 to 1500
    opponent.y += 300.0 / 30.0;
    if (i >= 90 && (i + 2) % 30 == 0) {  // the frame before the next keyframe
      const auto w = run.localizer.world_model();
      ASSERT_EQ(w.track_count, 1u) << "frame " << i;
      before_keyframe.push_back(core::distance(w.tracks[0].position, opponent));
      EXPECT_NEAR(w.tracks[0].vy, 300.0, 120.0) << "frame " << i;
    }
    run.step({}, 30, {{opponent, kOpponentJersey}});
  }
  ASSERT_FALSE(before_keyframe.empty());
  double sum = 0.0;
  for (const double e : before_keyframe) sum += e * e;
  EXPECT_LT(std::sqrt(sum / static_cast<double>(before_keyframe.size())), 200.0)
      << "RMSE a second after the last measurement, " << before_keyframe.size() << " keyframes";
  EXPECT_GT(run.localizer.world_model().tracks[0].moving_probability, 0.5f);
}

// --- the ball ------------------------------------------------------------------

TEST(Ball, TheOwnKickSetsTheBallRollingWhenItLiesInFrontOfTheKickingFoot) {
  const core::RobotPose start(-1000.0, 500.0, 0.5);
  Walk run(12, start);
  run.head_scans = false;
  run.localizer.reset({{start, pose_covariance(30.0, 30.0, 0.02)}}, run.stamp);
  // Seen from 620 mm, then walked up to (below the camera from 300 mm on),
  // it lies 220 mm ahead of the robot's centre before the left foot.
  const auto ball = start * core::Point2<core::RobotFrame>(620.0, 140.0);
  for (std::size_t i = 0; i < 60; ++i) run.step({400.0 / 60.0, 0.0, 0.0}, 1, {}, ball);
  ASSERT_TRUE(run.localizer.ball().valid());
  ASSERT_LT(core::distance(run.localizer.world_model().ball.position, ball), 40.0);
  ASSERT_TRUE(run.localizer.ball().resting());
  EXPECT_FALSE(run.localizer.own_kick(run.stamp, false)) << "the right foot swings 190 mm beside it";
  EXPECT_TRUE(run.localizer.ball().resting());
  ASSERT_TRUE(run.localizer.own_kick(run.stamp, true));
  EXPECT_FALSE(run.localizer.ball().resting());
  // It leaves along the heading at the kick's speed.
  const Eigen::Vector2d v = run.localizer.ball().state().tail<2>();
  const double speed = run.params.ball.own_kick.speed_mm_s;
  EXPECT_NEAR(v.norm(), speed, 1.0);
  EXPECT_NEAR(std::atan2(v.y(), v.x()), run.localizer.best().ekf.robot_pose(0).theta(), 1e-6);
  run.step({}, 100);  // 33 ms later, unseen: the ball is on its way
  const auto w = run.localizer.world_model();
  EXPECT_NEAR(core::distance(w.ball.position, ball), speed / 30.0, 10.0);
}

// --- teammates' messages -----------------------------------------------------

struct TeamRun {
  Walk run;
  SyntheticWorld mate_world{77};  // what the teammate sees (its own noise)
  core::RobotPose mate{-500.0, 1500.0, -2.0};
  explicit TeamRun(const LocalizationParams& params = {}) : run(31, core::RobotPose(-1500.0, 0.0, 0.0), params) {
    run.head_scans = false;
    run.localizer.reset({{run.truth, pose_covariance(50.0, 50.0, 0.03)}}, run.stamp);
    for (std::size_t i = 0; i < 3; ++i) run.step({}, 1);
  }
  net::TeamMeasurement message(std::uint32_t seq, core::Nanoseconds stamp) {
    return teammate_message(mate_world, 3, seq, stamp, mate, {}, {{run.truth.position(), kOwnJersey}}, {0.0, 1.2, 5000.0});
  }
};

bool same_estimate(const WorldModel& a, const WorldModel& b, double tolerance = 1e-6) {
  if (!a.own.pose.is_approx(b.own.pose, tolerance, tolerance)) return false;
  for (std::size_t i = 0; i < 9; ++i) {
    if (std::abs(a.own.covariance[i] - b.own.covariance[i]) > tolerance * (1.0 + std::abs(a.own.covariance[i]))) return false;
  }
  return a.teammates[2].valid == b.teammates[2].valid &&
         a.teammates[2].pose.is_approx(b.teammates[2].pose, tolerance, tolerance);
}

TEST(TeammateMessages, DuplicatedAndOutOfOrderOnesAreIgnored) {
  TeamRun t;
  auto& loc = t.run.localizer;
  const auto m5 = t.message(5, t.run.stamp);
  EXPECT_EQ(loc.add_teammate_message(m5), MessageResult::applied);
  const WorldModel after_first = loc.world_model();
  EXPECT_EQ(loc.add_teammate_message(m5), MessageResult::duplicate);
  EXPECT_EQ(loc.add_teammate_message(t.message(4, t.run.stamp - kFrame)), MessageResult::duplicate);
  EXPECT_EQ(loc.add_teammate_message(t.message(6, t.run.stamp - kFrame)), MessageResult::duplicate)
      << "a newer sequence with an older stamp is out of order";
  EXPECT_TRUE(same_estimate(after_first, loc.world_model()));
  EXPECT_EQ(loc.statistics().dropped_duplicates, 3u);
  EXPECT_EQ(loc.statistics().teammate_messages, 1u);
  // A teammate whose messages were lost still works.
  t.run.step({}, 1);
  EXPECT_EQ(loc.add_teammate_message(t.message(20, t.run.stamp)), MessageResult::applied);
  EXPECT_EQ(loc.add_teammate_message(t.message(3, t.run.stamp - 1)), MessageResult::duplicate);
  // Own messages and impossible players are not teammates.
  auto own = t.message(30, t.run.stamp);
  own.player = 1;
  EXPECT_EQ(loc.add_teammate_message(own), MessageResult::ignored);
}

TEST(TeammateMessages, ATeammatesKickSetsOurBallRolling) {
  // We watch the ball lie 1.5 m ahead; the teammate kicks it (it tells in
  // its next message, 0.2 s later) while it is out of our view.
  TeamRun t;
  auto& loc = t.run.localizer;
  const core::Point2<core::FieldFrame> ball(0.0, 300.0);
  for (std::size_t i = 0; i < 30; ++i) t.run.step({}, 1, {}, ball);
  for (std::size_t i = 0; i < 9; ++i) t.run.step({}, 1);  // 0.3 s out of view
  ASSERT_TRUE(loc.ball().resting());
  auto kick_message = [&](std::uint32_t sequence) {
    auto m = t.message(sequence, t.run.stamp);
    m.kick_stamp_ns = t.run.stamp - 200'000'000;
    m.kick_vx_mm_s = 1500.0;
    m.kick_vy_mm_s = 0.0;
    m.kick_velocity_covariance = {300.0 * 300.0, 0.0, 100.0 * 100.0};
    return m;
  };
  // From 1.3 m away it cannot have been our ball: ours stays.
  ASSERT_EQ(loc.add_teammate_message(kick_message(1)), MessageResult::applied);
  EXPECT_TRUE(loc.ball().resting()) << "a kick out of reach of our ball";
  // From just behind it, it was.
  t.mate = core::RobotPose(-200.0, 300.0, 0.0);
  loc.teammate_carried(3);  // (it went there faster than its messages say)
  t.run.step({}, 1);
  ASSERT_EQ(loc.add_teammate_message(t.message(2, t.run.stamp)), MessageResult::applied);
  t.run.step({}, 1);
  ASSERT_EQ(loc.add_teammate_message(kick_message(3)), MessageResult::applied);
  EXPECT_FALSE(loc.ball().resting());
  // Where it has rolled in those 0.2 s (the friction takes a little off).
  const auto w = loc.world_model();
  EXPECT_NEAR(w.ball.position.x, 1500.0 * 0.2, 30.0);
  EXPECT_NEAR(w.ball.position.y, 300.0, 30.0);
  EXPECT_NEAR(w.ball.vx, 1500.0 - 0.2 * t.run.params.ball.friction_deceleration_mm_s2, 20.0);
}

TEST(TeammateMessages, ALateKickStillCountsWhenWeSawTheBallRollAwayMeanwhile) {
  // The teammate stands behind the ball 1.5 m ahead of us and kicks it; its
  // message comes 0.5 s later. Meanwhile we saw the ball four times rolling
  // away, and took it for a ball that had been moved: our estimate left the
  // teammate's feet, but the ball lay there when it kicked.
  TeamRun t;
  auto& loc = t.run.localizer;
  const core::Point2<core::FieldFrame> lying(0.0, 300.0);
  t.mate = core::RobotPose(-200.0, 300.0, 0.0);
  loc.teammate_carried(3);
  for (std::uint32_t i = 0; i < 30; ++i) {
    t.run.step({}, 1, {}, lying);
    if (i % 10 == 0) {
      ASSERT_EQ(loc.add_teammate_message(t.message(i + 1, t.run.stamp)), MessageResult::applied);
    }
  }
  ASSERT_TRUE(loc.ball().resting());
  const double speed = 1500.0, friction = t.run.params.ball.friction_deceleration_mm_s2;
  const core::Nanoseconds kick_stamp = t.run.stamp;
  const auto rolled = [&](core::Nanoseconds stamp) {
    const double s = core::to_seconds(stamp - kick_stamp);
    return speed * s - 0.5 * friction * s * s;
  };
  for (std::size_t i = 1; i <= 15; ++i) {
    if (i % 3 == 1 && i > 1) {
      t.run.step({}, 1, {}, core::Point2<core::FieldFrame>(rolled(t.run.stamp + kFrame), 300.0));
    } else {
      t.run.step({}, 1);
    }
  }
  auto m = t.message(40, t.run.stamp);
  m.kick_stamp_ns = kick_stamp;
  m.kick_vx_mm_s = speed;
  m.kick_vy_mm_s = 0.0;
  m.kick_velocity_covariance = {300.0 * 300.0, 0.0, 100.0 * 100.0};
  ASSERT_EQ(loc.add_teammate_message(m), MessageResult::applied);
  const auto w = loc.world_model();
  EXPECT_FALSE(loc.ball().resting());
  EXPECT_NEAR(w.ball.position.x, rolled(t.run.stamp), 60.0);
  EXPECT_NEAR(w.ball.vx, speed - friction * core::to_seconds(t.run.stamp - kick_stamp), 150.0);
}

TEST(TeammateMessages, ATrackInATeammatesViewThatItDoesNotSeeIsRemoved) {
  // We saw a robot 1.5 m ahead, then turned away, and it left. The teammate
  // facing the spot sees nobody there: the track should have been seen and
  // was not. A teammate looking elsewhere says nothing about it, and the
  // track stays until no one has seen it for forget_after_s.
  auto seconds_until_gone = [](double mate_view_bearing) {
    TeamRun t;
    t.mate = core::RobotPose(1500.0, 300.0, core::kPi);
    auto& loc = t.run.localizer;
    const core::Point2<core::FieldFrame> opponent(0.0, 300.0);
    for (std::size_t i = 0; i < 30; ++i) t.run.step({}, 1, {{opponent, kOpponentJersey}});
    EXPECT_EQ(loc.world_model().track_count, 1u);
    for (std::size_t i = 0; i < 15; ++i) t.run.step({0.0, 0.0, core::kPi / 15.0}, 1);
    EXPECT_EQ(loc.world_model().track_count, 1u) << "the own misses while turning do not remove it";
    const ViewCone view{mate_view_bearing, 0.5, 4500.0};
    for (std::uint32_t i = 1; i <= 100; ++i) {
      t.run.step({}, 1);
      if (i % 3 == 0) {
        const auto m = teammate_message(t.mate_world, 3, i, t.run.stamp, t.mate, {}, {}, view);
        EXPECT_EQ(loc.add_teammate_message(m), MessageResult::applied);
      }
      if (loc.best().tracks.empty()) return static_cast<double>(i) / 30.0;  // removed, not only unreported
    }
    return std::numeric_limits<double>::infinity();
  };
  const double looking = seconds_until_gone(0.0);
  EXPECT_LT(looking, 2.5) << "the teammate looked at it for " << looking << " s";
  EXPECT_EQ(seconds_until_gone(core::kPi / 2.0), std::numeric_limits<double>::infinity())
      << "a teammate looking away removed it";
}

TEST(TeammateMessages, ATrackBesideOneThatIsSeenWhileItIsNotIsADuplicate) {
  // The teammate reports two robots 600 mm apart once (a robot and a false
  // detection beside it), then only the one. We look the other way and the
  // teammate sends no view, so no miss counts against the other: it would
  // stay until no one had seen it for forget_after_s. Within the gate of
  // the track that is seen, it is a duplicate, and goes after
  // duplicate_after_s.
  auto seconds_until_one_track = [](double duplicate_after_s) {
    LocalizationParams p;
    p.tracks.duplicate_after_s = duplicate_after_s;
    TeamRun t(p);
    t.mate = core::RobotPose(-1500.0, 500.0, core::kPi / 2);
    auto& loc = t.run.localizer;
    const SeenRobot seen{{-1500.0, 2500.0}, kOpponentJersey};
    const SeenRobot beside{{-900.0, 2500.0}, kOpponentJersey};
    const ViewCone view{0.0, 0.5, 4500.0};
    auto send = [&](std::uint32_t sequence, const std::vector<SeenRobot>& robots) {
      auto m = teammate_message(t.mate_world, 3, sequence, t.run.stamp, t.mate, {}, robots, view);
      m.view_range_mm = 0;  // no view: its misses do not count
      EXPECT_EQ(loc.add_teammate_message(m), MessageResult::applied);
    };
    send(1, {});  // anchors the teammate
    t.run.step({}, 1);
    send(2, {seen, beside});
    EXPECT_EQ(loc.world_model().track_count, 2u);
    for (std::uint32_t i = 1; i <= 150; ++i) {
      t.run.step({}, 1);
      if (i % 3 == 0) send(2 + i, {seen});
      if (loc.best().tracks.size() == 1) {
        const auto w = loc.world_model();
        EXPECT_EQ(w.track_count, 1u);
        if (w.track_count == 1) {
          EXPECT_LT(core::distance(w.tracks[0].position, seen.position), 250.0) << "the seen one stays";
        }
        return static_cast<double>(i) / 30.0;
      }
    }
    return std::numeric_limits<double>::infinity();
  };
  const double with_rule = seconds_until_one_track(1.0);
  const double without = seconds_until_one_track(100.0);
  EXPECT_LT(with_rule, 1.5);
  EXPECT_GT(without, 3.5) << "forget_after_s removes it";
}

TEST(TeammateMessages, ACarriedTeammateLeavesTheStateUntilItsNextMessage) {
  // A penalty: the referee carries the teammate 4 m away. Our estimate of it
  // would stand where it was taken off until a message re-anchored it.
  TeamRun t;
  auto& loc = t.run.localizer;
  ASSERT_EQ(loc.add_teammate_message(t.message(1, t.run.stamp)), MessageResult::applied);
  ASSERT_EQ(loc.world_model().teammates[2].valid, 1);
  loc.teammate_carried(3);
  for (std::size_t i = 0; i < 5; ++i) t.run.step({}, 1);
  EXPECT_EQ(loc.world_model().teammates[2].valid, 0) << "while carried, we know nothing of it";
  EXPECT_EQ(loc.best().ekf.robot_count(), 1);
  loc.teammate_carried(1);  // the own robot is never removed
  EXPECT_EQ(loc.best().ekf.robot_count(), 1);
  t.mate = core::RobotPose(-3200.0, -3000.0, core::kPi / 2);
  ASSERT_EQ(loc.add_teammate_message(t.message(2, t.run.stamp)), MessageResult::applied);
  const auto w = loc.world_model();
  ASSERT_EQ(w.teammates[2].valid, 1);
  EXPECT_LT(core::distance(w.teammates[2].pose.position(), t.mate.position()), 150.0);
}

TEST(TeammateMessages, LateOnesAreAppliedAtTheirStamp) {
  // Two identical robots (same seed, same inputs); one hears the teammate
  // at once, the other 0.3 s later, after more frames and keyframes. Applied
  // at its stamp, the late message leaves both with the same estimate.
  TeamRun on_time;
  TeamRun late;
  std::vector<net::TeamMeasurement> messages;
  std::uint32_t seq = 1;
  for (std::size_t i = 0; i < 60; ++i) {
    const core::OdometryDelta motion(5.0, 0.0, 0.01);
    on_time.run.step(motion, 3);
    late.run.step(motion, 3);
    if (i % 12 == 4) {
      const auto m = on_time.message(seq++, on_time.run.stamp);
      EXPECT_EQ(on_time.run.localizer.add_teammate_message(m), MessageResult::applied);
      messages.push_back(m);
    }
    // Nine frames (0.3 s) later the other one hears it.
    if (i % 12 == 1 && !messages.empty() && i > 4) {
      EXPECT_EQ(late.run.localizer.add_teammate_message(messages.front()), MessageResult::applied_late);
      messages.erase(messages.begin());
    }
  }
  for (const auto& m : messages) late.run.localizer.add_teammate_message(m);
  for (std::size_t i = 0; i < 12; ++i) {
    on_time.run.step({}, 3);
    late.run.step({}, 3);
  }
  EXPECT_GE(late.run.localizer.statistics().late_messages, 3u);
  EXPECT_TRUE(same_estimate(on_time.run.localizer.world_model(), late.run.localizer.world_model(), 1e-6));
}

TEST(TeammateMessages, LateOnesBetweenFramesSplitTheOdometryStep) {
  TeamRun t;
  for (std::size_t i = 0; i < 9; ++i) t.run.step({10.0, 0.0, 0.0}, 3);
  const auto before = t.run.localizer.world_model();
  // Stamped between two frames 0.15 s ago.
  const auto m = t.message(1, t.run.stamp - 4 * kFrame - kFrame / 2);
  EXPECT_EQ(t.run.localizer.add_teammate_message(m), MessageResult::applied_late);
  const auto after = t.run.localizer.world_model();
  EXPECT_EQ(after.teammates[2].valid, 1);
  EXPECT_FALSE(same_estimate(before, after));
  // Far older than the history: dropped.
  EXPECT_EQ(t.run.localizer.add_teammate_message(t.message(2, t.run.stamp - core::from_seconds(5.0))),
            MessageResult::duplicate);  // older stamp than the last one
  EXPECT_EQ(t.run.localizer.statistics().late_messages, 1u);
}

TEST(TeammateMessages, TooOldOnesAreDropped) {
  TeamRun t;
  for (std::size_t i = 0; i < 90; ++i) t.run.step({}, 3);
  EXPECT_EQ(t.run.localizer.add_teammate_message(t.message(1, t.run.stamp - core::from_seconds(2.5))),
            MessageResult::too_old);
  EXPECT_EQ(t.run.localizer.statistics().dropped_too_old, 1u);
}

}  // namespace
}  // namespace slat::perception::localization
