#include <gtest/gtest.h>

#include "slat/perception/team/team_message.hpp"

using namespace slat;

TEST(TeamMessage, CarriesLandmarksLinesRobotsBallAndOdometry) {
  perception::Detections d;
  d.landmark_count = 1;
  d.landmarks[0].kind = perception::LandmarkKind::t_corner;
  d.landmarks[0].measurement = {1500, 0.3f, 400, 0.01f, 0};
  d.line_count = 2;
  d.lines[0].closest = {800, -0.2f, 100, 0.002f, 0};
  d.robot_count = 1;
  d.robots[0].team = 2;
  d.robots[0].measurement = {2000, 0.1f, 900, 0.004f, 0};
  d.ball.valid = 1;
  d.ball.measurement = {1200, -0.5f, 200, 0.003f, 0};
  const auto m = perception::team_message(d, 42, core::OdometryDelta(100, 5, 0.1), 0.7);
  EXPECT_EQ(m.stamp_ns, 42);
  EXPECT_EQ(m.keyframe, 1);
  EXPECT_DOUBLE_EQ(m.entropy, 0.7);
  EXPECT_DOUBLE_EQ(m.odom_dx_mm, 100);
  EXPECT_DOUBLE_EQ(m.odom_dtheta_rad, 0.1);
  ASSERT_EQ(m.landmark_count, 3u);  // the corner, then the lines
  EXPECT_EQ(m.landmarks[0].kind, static_cast<std::uint8_t>(net::MeasurementKind::corner_t));
  EXPECT_DOUBLE_EQ(m.landmarks[0].range_mm, 1500);
  EXPECT_FLOAT_EQ(static_cast<float>(m.landmarks[0].covariance[2]), 0.01f);
  EXPECT_EQ(m.landmarks[1].kind, static_cast<std::uint8_t>(net::MeasurementKind::line));
  ASSERT_EQ(m.robot_count, 1u);
  EXPECT_EQ(m.robots[0].id, 2);
  ASSERT_EQ(m.ball_count, 1u);
  EXPECT_DOUBLE_EQ(m.ball[0].range_mm, 1200);
  // No pose estimate yet: it says so with its covariance.
  EXPECT_GE(m.pose_covariance[0], 1e8);
}

TEST(TeamMessage, FirstMessageHasNoOdometryAndFullListsAreCut) {
  perception::Detections d;
  d.line_count = perception::Detections::kMaxLines;
  d.landmark_count = perception::Detections::kMaxLandmarks;
  const auto m = perception::team_message(d, 1, std::nullopt, 0.0);
  EXPECT_DOUBLE_EQ(m.odom_dx_mm, 0);
  EXPECT_EQ(m.landmark_count, net::TeamMeasurement::kMaxLandmarks);
}

TEST(TeamMessage, RobotsBeyondTheMessagesEightGoAsMovingObjects) {
  // None is left out: with the view the message carries, a robot left out
  // would count as not seen by the teammates' trackers.
  perception::Detections d;
  d.robot_count = perception::Detections::kMaxRobots;
  for (std::uint32_t i = 0; i < d.robot_count; ++i) d.robots[i].measurement.range_mm = 1000.0f + 100.0f * static_cast<float>(i);
  const auto m = perception::team_message(d, 1, std::nullopt, 0.0);
  ASSERT_EQ(m.robot_count, net::TeamMeasurement::kMaxRobots);
  ASSERT_EQ(m.robot_count + m.moving_object_count, perception::Detections::kMaxRobots);
  EXPECT_DOUBLE_EQ(m.moving_objects[0].range_mm, 1000.0 + 100.0 * net::TeamMeasurement::kMaxRobots);
  EXPECT_EQ(m.moving_objects[0].kind, static_cast<std::uint8_t>(net::MeasurementKind::robot));
}

TEST(TeamMessage, CarriesTheOwnPoseEstimateOfLocalization) {
  perception::PoseEstimate own;
  own.valid = 1;
  own.pose = core::RobotPose(-1200, 800, 0.5);
  own.covariance = {2500, 10, 0, 10, 3600, 0, 0, 0, 0.01};
  const auto m = perception::team_message(perception::Detections{}, 7, std::nullopt, 0.9, own);
  EXPECT_DOUBLE_EQ(m.pose_x_mm, -1200);
  EXPECT_DOUBLE_EQ(m.pose_y_mm, 800);
  EXPECT_DOUBLE_EQ(m.pose_theta_rad, 0.5);
  EXPECT_DOUBLE_EQ(m.pose_covariance[0], 2500);
  EXPECT_DOUBLE_EQ(m.pose_covariance[4], 3600);
  EXPECT_DOUBLE_EQ(m.pose_covariance[8], 0.01);
}
