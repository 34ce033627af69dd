#include <gtest/gtest.h>

#include "slat/perception/camera/camera_at_frame.hpp"
#include "slat/perception/preprocessing/preprocessing.hpp"

using namespace slat;

namespace {
motion::MotionHistory history_of(int samples) {
  motion::MotionHistory h;
  for (int i = 0; i < samples; ++i) {
    motion::MotionSample s;
    s.stamp_ns = i * 10 * core::kNanosPerMilli;
    s.head_yaw = 0.1 * i;
    s.head_pitch = 0.2;
    s.odometry = {10.0 * i, 0, 0};
    h.push(s);
  }
  return h;
}
}  // namespace

TEST(BodyAt, InterpolatesBetweenTheSamplesAroundTheStamp) {
  const auto h = history_of(10);
  const auto body = perception::body_at(h, 25 * core::kNanosPerMilli);
  ASSERT_TRUE(body);
  EXPECT_NEAR(body->head_yaw, 0.25, 1e-12);
  EXPECT_NEAR(body->odometry.x(), 25, 1e-9);
  EXPECT_EQ(body->stamp_ns, 25 * core::kNanosPerMilli);
}

TEST(BodyAt, NewerStampTakesTheNewestSampleWithinTheGap) {
  const auto h = history_of(10);
  EXPECT_NEAR(perception::body_at(h, 95 * core::kNanosPerMilli)->head_yaw, 0.9, 1e-12);
  EXPECT_FALSE(perception::body_at(h, 500 * core::kNanosPerMilli));
}

TEST(BodyAt, StampOlderThanTheHistoryOrEmptyHistoryGivesNothing) {
  EXPECT_FALSE(perception::body_at(history_of(0), 0));
  auto h = history_of(100);  // the ring keeps the newest 64
  EXPECT_FALSE(perception::body_at(h, 10 * core::kNanosPerMilli));
  EXPECT_TRUE(perception::body_at(h, 500 * core::kNanosPerMilli));
}

TEST(CameraMatrix, CarriesIntrinsicsExtrinsicsAndHorizon) {
  const auto config = core::CameraConfig::nao_v6();
  motion::MotionSample body;
  body.head_pitch = 0.2;
  const auto model = perception::camera_at(config, core::CameraId::upper, body, config.upper.intrinsics);
  const auto m = perception::preprocessing::camera_matrix(model);
  EXPECT_EQ(m.width, 640);
  EXPECT_DOUBLE_EQ(m.fx, model.intrinsics().fx);
  EXPECT_TRUE(m.extrinsics.is_approx(model.extrinsics()));
  // Looking down: the horizon is above the image centre, level when the head is.
  EXPECT_LT(m.horizon_v_left, 240);
  EXPECT_NEAR(m.horizon_v_left, m.horizon_v_right, 1e-3);
}
