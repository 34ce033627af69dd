// The ball tracker: rolling (constant velocity with friction) and resting
// models, own and teammates' measurements, late ones applied at their stamp.
#include "slat/perception/localization/ball_tracker.hpp"

#include "synthetic.hpp"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>

#include <algorithm>
#include <array>
#include <random>
#include <set>

namespace slat::perception::localization {
namespace {

using testing::kFrame;

/// A ball rolling from the centre, slowed by friction until it stops.
/// On the carpet, it bounces off its edge as the sim's ball does (stops
/// there, and half its speed turns back).
struct RollingBall {
  BallParams params;
  core::FieldRect area = ball_area(core::FieldModel::from_dimensions({}));
  Eigen::Vector2d position{0.0, 0.0};
  Eigen::Vector2d velocity{1500.0, 500.0};
  std::mt19937 rng{9};

  void roll(double dt) {
    const double speed = velocity.norm();
    if (speed <= 0.0) return;
    const double a = params.friction_deceleration_mm_s2;
    const double tau = std::min(dt, speed / a);
    position += velocity / speed * (speed * tau - 0.5 * a * tau * tau);
    velocity *= std::max(speed - a * tau, 0.0) / speed;
    const std::array<std::array<double, 2>, 2> bounds{{{area.x_min, area.x_max}, {area.y_min, area.y_max}}};
    for (int axis = 0; axis < 2; ++axis) {
      const auto [lo, hi] = bounds[static_cast<std::size_t>(axis)];
      if (position[axis] >= lo && position[axis] <= hi) continue;
      position[axis] = std::clamp(position[axis], lo, hi);
      velocity[axis] *= -0.5;
    }
  }
  BallMeasurement measure(core::Nanoseconds stamp, double sigma = 30.0) {
    std::normal_distribution<double> n(0.0, sigma);
    BallMeasurement m;
    m.stamp = stamp;
    m.position = position + Eigen::Vector2d(n(rng), n(rng));
    m.covariance = Eigen::Matrix2d::Identity() * sigma * sigma;
    return m;
  }
};

/// Sees the ball roll on for `frames` frames after t; returns the last stamp.
core::Nanoseconds watch(BallTracker& tracker, RollingBall& ball, core::Nanoseconds t, int frames,
                        double sigma = 30.0) {
  for (int i = 0; i < frames; ++i) {
    t += kFrame;
    ball.roll(core::to_seconds(kFrame));
    tracker.predict(t);
    tracker.update(ball.measure(t, sigma));
  }
  return t;
}

TEST(BallTracker, FollowsARollingBallUntilItStops) {
  RollingBall ball;
  BallTracker tracker(ball.params, ball.area);
  EXPECT_FALSE(tracker.valid());
  core::Nanoseconds t = 0;
  for (int i = 0; i < 60; ++i) {  // 2 s, seen every frame
    t += kFrame;
    ball.roll(core::to_seconds(kFrame));
    tracker.predict(t);
    ASSERT_TRUE(tracker.update(ball.measure(t)));
  }
  ASSERT_TRUE(tracker.valid());
  EXPECT_LT((tracker.state().head<2>() - ball.position).norm(), 60.0);
  EXPECT_LT((tracker.state().tail<2>() - ball.velocity).norm(), 200.0);
  // Unseen for 1.5 s: the prediction rolls on with the friction.
  for (int i = 0; i < 45; ++i) {
    t += kFrame;
    ball.roll(core::to_seconds(kFrame));
    tracker.predict(t);
  }
  EXPECT_LT((tracker.state().head<2>() - ball.position).norm(), 200.0);
  // And stops where the ball stops.
  for (int i = 0; i < 300; ++i) {
    t += kFrame;
    ball.roll(core::to_seconds(kFrame));
    tracker.predict(t);
  }
  EXPECT_DOUBLE_EQ(ball.velocity.norm(), 0.0);
  EXPECT_LT(tracker.state().tail<2>().norm(), 1.0);
  EXPECT_LT((tracker.state().head<2>() - ball.position).norm(), 400.0);
}

TEST(BallTracker, AStillBallKeepsItsCloseSightingAgainstFarRoughOnes) {
  // A striker saw the ball lie still 400 mm ahead (10 mm), then walked up
  // to it and lost it below its camera; after 1.5 s a teammate 2.5 m away
  // sees it 150 mm off (within its 250 mm), three times a second. The
  // estimate stays at the close sighting: the kick needs it.
  RollingBall ball;
  ball.velocity.setZero();
  BallTracker tracker(ball.params, ball.area);
  core::Nanoseconds t = watch(tracker, ball, 0, 30, 10.0);
  for (int i = 0; i < 135; ++i) {  // 1.5 s unseen, then 3 s of the teammate
    t += kFrame;
    tracker.predict(t);
    if (i >= 45 && i % 10 == 0) {
      BallMeasurement far = ball.measure(t, 1.0);
      far.position += Eigen::Vector2d(-150.0, -50.0);
      far.covariance = Eigen::Matrix2d::Identity() * 250.0 * 250.0;
      ASSERT_TRUE(tracker.update(far));
    }
  }
  EXPECT_TRUE(tracker.resting());
  EXPECT_LT((tracker.state().head<2>() - ball.position).norm(), 50.0);
  EXPECT_EQ(tracker.state().tail<2>().norm(), 0.0);
  // Kicked: the rolling model takes over and follows it.
  ball.velocity = Eigen::Vector2d(1800.0, 0.0);
  t = watch(tracker, ball, t, 30);
  EXPECT_FALSE(tracker.resting());
  EXPECT_LT((tracker.state().head<2>() - ball.position).norm(), 100.0);
  EXPECT_GT(tracker.state()[2], 1000.0);
  // And when it stops, it rests again where it stopped.
  t = watch(tracker, ball, t, 210);
  // (Seen every frame, both models fit a still ball alike.)
  EXPECT_DOUBLE_EQ(ball.velocity.norm(), 0.0);
  EXPECT_LT(tracker.state().tail<2>().norm(), 50.0);
  EXPECT_LT((tracker.state().head<2>() - ball.position).norm(), 40.0);
}

TEST(BallTracker, AnUnseenBallBouncesOffTheCarpetsEdge) {
  // Seen rolling towards the opponent goal until 4.5 m, then not any more
  // (into the goal, behind the robots): it hits the boards at 1 m/s and
  // comes back to rest about 0.4 m in front of them.
  RollingBall ball;
  ball.position = {3500.0, 300.0};
  ball.velocity = {1500.0, 0.0};
  BallTracker tracker(ball.params, ball.area);
  core::Nanoseconds t = 0;
  while (ball.position.x() < 4500.0) t = watch(tracker, ball, t, 1);
  for (int i = 0; i < 120; ++i) {
    t += kFrame;
    ball.roll(core::to_seconds(kFrame));
    tracker.predict(t);
    EXPECT_LE(tracker.state().x(), ball.area.x_max) << "at frame " << i << " unseen";
  }
  ASSERT_LT(ball.position.x(), ball.area.x_max - 300.0) << "the truth came back";
  EXPECT_LT((tracker.state().head<2>() - ball.position).norm(), 150.0)
      << "estimate " << tracker.state().head<2>().transpose() << ", truth " << ball.position.transpose();
}

TEST(BallTracker, ABounceComesOutTheSameHoweverThePredictionIsSplit) {
  // A replay (a late teammate's measurement) predicts from one event to the
  // next at once, not frame by frame: the bounce must not depend on that.
  RollingBall ball;
  ball.position = {3500.0, 300.0};
  ball.velocity = {1500.0, 0.0};
  BallTracker per_frame(ball.params, ball.area);
  BallTracker at_once(ball.params, ball.area);
  core::Nanoseconds t = 0;
  while (ball.position.x() < 4500.0) {
    t += kFrame;
    ball.roll(core::to_seconds(kFrame));
    const BallMeasurement m = ball.measure(t);
    for (BallTracker* tracker : {&per_frame, &at_once}) {
      tracker->predict(t);
      tracker->update(m);
    }
  }
  for (int i = 0; i < 90; ++i) per_frame.predict(t + (i + 1) * kFrame);
  at_once.predict(t + 90 * kFrame);
  EXPECT_LT((per_frame.state() - at_once.state()).norm(), 20.0)
      << "frame by frame " << per_frame.state().transpose() << ", at once " << at_once.state().transpose();
}

TEST(BallTracker, ABallThatStopsAtTheEdgeKeepsAnUncertainty) {
  // edge_restitution 0 (no boards): it stops at the edge, and neither its
  // position nor its velocity becomes certain there.
  RollingBall ball;
  ball.params.edge_restitution = 0.0;
  ball.position = {4000.0, 0.0};
  ball.velocity = {1500.0, 0.0};
  BallTracker tracker(ball.params, ball.area);
  core::Nanoseconds t = watch(tracker, ball, 0, 10);
  int frames = 0;
  while (tracker.state().x() < ball.area.x_max - 1.0 && frames++ < 60) {
    t += kFrame;
    tracker.predict(t);
  }
  ASSERT_NEAR(tracker.state().x(), ball.area.x_max, 1.0) << "after " << frames << " frames unseen";
  // Right after the frame that reached the edge.
  const Eigen::Matrix4d P = tracker.covariance();
  EXPECT_GT(P(0, 0), 100.0);
  EXPECT_EQ(Eigen::LLT<Eigen::Matrix2d>(P.bottomRightCorner<2, 2>()).info(), Eigen::Success);
  EXPECT_GT(P(2, 2), 1.0);
}

TEST(BallTracker, AppliesLateMeasurementsAtTheirStamp) {
  RollingBall ball;
  BallTracker in_order(ball.params, ball.area);
  BallTracker late(ball.params, ball.area);
  std::vector<BallMeasurement> teammate;
  core::Nanoseconds t = 0;
  for (int i = 0; i < 60; ++i) {
    t += kFrame;
    ball.roll(core::to_seconds(kFrame));
    in_order.predict(t);
    late.predict(t);
    if (i % 2 == 0) {
      const auto own = ball.measure(t);
      in_order.update(own);
      late.update(own);
    } else {
      const auto m = ball.measure(t, 60.0);
      in_order.update(m);
      teammate.push_back(m);
    }
    if (i % 10 == 9) {  // the teammate's arrive in a batch, up to 0.3 s late
      for (const auto& m : teammate) EXPECT_TRUE(late.update(m));
      teammate.clear();
    }
  }
  EXPECT_TRUE(in_order.state().isApprox(late.state(), 1e-9));
  EXPECT_TRUE(in_order.covariance().isApprox(late.covariance(), 1e-9));
  // Older than the history: dropped.
  EXPECT_FALSE(late.update(ball.measure(t - core::from_seconds(3.0))));
}

TEST(BallTracker, RestartsWhereTheBallIsAfterAKick) {
  RollingBall ball;
  ball.velocity.setZero();
  BallTracker tracker(ball.params, ball.area);
  core::Nanoseconds t = watch(tracker, ball, 0, 30);
  ball.position = {2000.0, -1000.0};  // moved far away (a kick, a referee)
  for (int i = 0; i < 10; ++i) {
    t += kFrame;
    tracker.predict(t);
    tracker.update(ball.measure(t));
  }
  EXPECT_LT((tracker.state().head<2>() - ball.position).norm(), 100.0);
}

TEST(BallTracker, FollowsABallKickedWhileNobodyLooked) {
  // The default game's kick: the ball rests, unseen for a while; kicked at
  // 1.5 m/s, it is next seen 0.6 s later, then on keyframes a few frames
  // apart (the gate's). Between them the estimate rolls along with it.
  RollingBall ball;
  ball.velocity.setZero();
  BallTracker tracker(ball.params, ball.area);
  core::Nanoseconds t = watch(tracker, ball, 0, 30);
  for (int i = 0; i < 45; ++i) {  // 1.5 s unseen, then the kick
    t += kFrame;
    tracker.predict(t);
  }
  ball.velocity = {1500.0, 100.0};
  const std::set<int> keyframes{18, 20, 28, 30, 31, 32, 36, 38, 40, 41, 43, 45, 48, 52, 54, 56, 60};
  double worst = 0.0;
  for (int i = 1; i <= 60; ++i) {
    t += kFrame;
    ball.roll(core::to_seconds(kFrame));
    tracker.predict(t);
    if (keyframes.count(i)) tracker.update(ball.measure(t));
    if (i > 24) worst = std::max(worst, (tracker.state().head<2>() - ball.position).norm());
  }
  // 151 mm measured: the first sighting explains the ball's displacement by
  // a velocity of 605 +- 108 mm/s (truth 1290), and the estimate trails it
  // until the next keyframes correct it. Behind this: the acceleration
  // prior knows no kick.
  EXPECT_LT(worst, 200.0) << "the estimate's worst error from 0.2 s after the first sighting";
}

TEST(BallTracker, TakesTheOwnKickAsAControlInput) {
  // The same kick as above, but kicked by the own robot: the tracker knows
  // when and roughly how (1800 +- 450 mm/s along the heading, 8 degrees),
  // the ball goes 1500 mm/s, 4 degrees off. From the kick on, not only
  // after the first sighting, it stays with the ball.
  RollingBall ball;
  ball.velocity.setZero();
  BallTracker tracker(ball.params, ball.area);
  core::Nanoseconds t = watch(tracker, ball, 0, 30);
  for (int i = 0; i < 45; ++i) {
    t += kFrame;
    tracker.predict(t);
  }
  ball.velocity = {1500.0, 100.0};
  BallKick kick;
  kick.stamp = t;
  kick.velocity = {1800.0, 0.0};
  const double across = 1800.0 * 8.0 * core::kPi / 180.0;
  kick.velocity_covariance = Eigen::Vector2d(450.0 * 450.0, across * across).asDiagonal();
  ASSERT_TRUE(tracker.kick(kick));
  EXPECT_FALSE(tracker.resting());
  const std::set<int> keyframes{18, 20, 28, 30, 31, 32, 36, 38, 40, 41, 43, 45, 48, 52, 54, 56, 60};
  double worst_unseen = 0.0, worst = 0.0;
  for (int i = 1; i <= 60; ++i) {
    t += kFrame;
    ball.roll(core::to_seconds(kFrame));
    tracker.predict(t);
    if (keyframes.count(i)) tracker.update(ball.measure(t));
    const double error = (tracker.state().head<2>() - ball.position).norm();
    if (i < 18) worst_unseen = std::max(worst_unseen, error);
    if (i > 18) worst = std::max(worst, error);
  }
  // Unseen, the prior's speed error (300 mm/s) takes it up to 188 mm (measured)
  // ahead; seen once, the speed is corrected: 42 mm measured from then on,
  // against 151 without the kick (the test above).
  EXPECT_LT(worst_unseen, 250.0) << "before the first sighting";
  EXPECT_LT(worst, 80.0) << "after the first sighting";
  EXPECT_LT((tracker.state().tail<2>() - ball.velocity).norm(), 150.0);
}

TEST(BallTracker, DropsAKickWithoutABall) {
  BallParams params;
  BallTracker tracker(params, ball_area(core::FieldModel::from_dimensions({})));
  BallKick kick;
  kick.stamp = kFrame;
  kick.velocity = {1800.0, 0.0};
  EXPECT_FALSE(tracker.kick(kick));
  EXPECT_FALSE(tracker.valid());
}

TEST(BallTracker, AppliesALateKickBeforeTheMeasurementsAfterIt) {
  // Perception learns of the kick a frame after it: the tracker puts it in
  // its place, as if it had known in time.
  RollingBall ball;
  ball.velocity.setZero();
  BallTracker in_time(ball.params, ball.area), late(ball.params, ball.area);
  core::Nanoseconds t = 0;
  for (int i = 0; i < 30; ++i) {
    t += kFrame;
    const auto m = ball.measure(t);
    for (auto* tracker : {&in_time, &late}) {
      tracker->predict(t);
      tracker->update(m);
    }
  }
  BallKick kick;
  kick.stamp = t + kFrame / 2;
  kick.velocity = {1800.0, 0.0};
  kick.velocity_covariance = Eigen::Vector2d(450.0 * 450.0, 250.0 * 250.0).asDiagonal();
  ASSERT_TRUE(in_time.kick(kick));
  ball.velocity = {1700.0, 50.0};
  ball.roll(0.5 * core::to_seconds(kFrame));
  t += kFrame;
  const auto m = ball.measure(t);
  in_time.predict(t);
  in_time.update(m);
  late.predict(t);
  late.update(m);
  ASSERT_TRUE(late.kick(kick));
  EXPECT_TRUE(in_time.state().isApprox(late.state(), 1e-9));
  EXPECT_TRUE(in_time.covariance().isApprox(late.covariance(), 1e-9));
}

TEST(BallTracker, PlacesAMeasurementWithItsObserversUncertainty) {
  const core::RobotPose observer(1000.0, 0.0, core::kPi / 2);
  PolarMeasurement m;
  m.z << 2000.0, 0.0;
  m.R = Eigen::Vector2d(100.0, 1e-4).asDiagonal();
  const auto sure = ball_in_field(0, observer, Eigen::Matrix3d::Identity() * 1e-9, m);
  EXPECT_TRUE(sure.position.isApprox(Eigen::Vector2d(1000.0, 2000.0), 1e-9));
  const auto unsure = ball_in_field(0, observer, Eigen::Vector3d(1e4, 1e4, 0.01).asDiagonal(), m);
  EXPECT_GT(unsure.covariance(0, 0), sure.covariance(0, 0) + 1e4);  // heading error swings it sideways
}

}  // namespace
}  // namespace slat::perception::localization
