// The ball as the localizer tracks it: the own kick sets it rolling.
#include "walk.hpp"

#include <gtest/gtest.h>

namespace slat::perception::localization {
namespace {

using testing::Walk;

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

}  // namespace
}  // namespace slat::perception::localization
