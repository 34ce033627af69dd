// Teammates' messages: duplicates and order, their kicks, their views
// (tracks they should have seen), a teammate carried off, and late ones
// applied at their stamp or dropped when too old.
#include "walk.hpp"

#include <gtest/gtest.h>

#include <limits>

namespace slat::perception::localization {
namespace {

using testing::SeenRobot;
using testing::SyntheticWorld;
using testing::Walk;
using testing::kFrame;
using testing::kOpponentJersey;
using testing::kOwnJersey;
using testing::teammate_message;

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
