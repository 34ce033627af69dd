// Keyframe motions from config/motions, and the engine that switches between
// them and the walk: sit and stand, kicks, falls and get-ups, head control.
#include <gtest/gtest.h>

#include "slat/motion/engine.hpp"

using namespace slat::motion;
using slat::core::ConfigError;
using slat::core::ConfigNode;

namespace {

const std::string kConfig = std::string(SLAT_SOURCE_DIR) + "/config";

MotionRequest with_mode(MotionMode mode) {
  MotionRequest r;
  r.mode = mode;
  return r;
}

void run(MotionEngine& e, const MotionRequest& r, double seconds, double& t,
         const std::optional<Imu>& imu = std::nullopt) {
  for (int i = 0; i < static_cast<int>(seconds / 0.01); ++i) {
    e.step(r, t, 0.01, imu);
    t += 0.01;
    ASSERT_TRUE(within_limits(e.joints()));
  }
}

}  // namespace

TEST(KeyframeMotions, AllShippedMotionsLoadWithinLimits) {
  const auto lib = MotionLibrary::load(kConfig);
  for (const char* name : {"stand", "sit", "kick_left", "kick_right", "get_up_front", "get_up_back"}) {
    const auto& m = lib.get(name);
    EXPECT_GT(m.duration_s(), 0.5) << name;
  }
}

TEST(KeyframeMotions, BadFilesAreRefusedWithFileLineAndKey) {
  try {
    parse_keyframe_motion(ConfigNode::parse("keyframes:\n  - duration_s: 0.5\n    joints: {LKnee: 1}\n", "m.yaml"), "m");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("m.yaml:3"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("unknown joint"), std::string::npos) << e.what();
  }
  try {
    parse_keyframe_motion(ConfigNode::parse("keyframes:\n  - duration_s: 0.5\n    joints: {LKneePitch: 3}\n", "m.yaml"), "m");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("LKneePitch"), std::string::npos) << e.what();
  }
  EXPECT_THROW(parse_keyframe_motion(ConfigNode::parse("keyframes: []\n", "m.yaml"), "m"), ConfigError);
  // A contact after the motion's end.
  EXPECT_THROW(parse_keyframe_motion(
                   ConfigNode::parse("contact_s: 0.6\nkeyframes:\n  - duration_s: 0.5\n    joints: {LKneePitch: 1}\n",
                                     "m.yaml"),
                   "m"),
               ConfigError);
}

TEST(KeyframeMotions, ThePlayerReachesEachKeyframeAndKeepsUnnamedJoints) {
  const auto lib = MotionLibrary::load(kConfig);
  KeyframePlayer player;
  JointArray from{};
  from[index(Joint::LWristYaw)] = 0.3;
  player.start(lib.get("sit"), from, 0.5);
  while (player.step(0.01)) {}
  EXPECT_NEAR(player.joints()[index(Joint::LKneePitch)], 2.11, 1e-9);
  EXPECT_NEAR(player.joints()[index(Joint::LWristYaw)], 0.3, 1e-9);  // sit does not name it
}

TEST(MotionEngine, SitsStandsUpAndWalksAgain) {
  MotionEngine e(MotionLibrary::load(kConfig));
  double t = 0;
  run(e, with_mode(MotionMode::sit), 3.0, t);
  EXPECT_EQ(e.action(), Action::sit);
  EXPECT_NEAR(e.joints()[index(Joint::RKneePitch)], 2.11, 1e-6);
  MotionSample sample;
  e.fill_sample(sample, std::nullopt);
  EXPECT_LT(sample.torso_height_mm, 260);  // sitting is lower
  MotionRequest walk = with_mode(MotionMode::walk);
  walk.vx_mm_s = 200;
  run(e, walk, 0.5, t);
  EXPECT_EQ(e.action(), Action::getting_ready);
  run(e, walk, 2.0, t);
  EXPECT_EQ(e.action(), Action::walk);
  EXPECT_GT(e.walk().odometry().x(), 50);
}

TEST(MotionEngine, AKickStopsTheWalkFirstAndEndsStanding) {
  MotionEngine e(MotionLibrary::load(kConfig));
  double t = 0;
  MotionRequest walk = with_mode(MotionMode::walk);
  walk.vx_mm_s = 200;
  run(e, walk, 2.0, t);
  run(e, with_mode(MotionMode::kick_right), 0.3, t);
  EXPECT_EQ(e.action(), Action::walk);  // still stopping
  bool kicked = false;
  for (int i = 0; i < 500 && !kicked; ++i) {
    run(e, with_mode(MotionMode::kick_right), 0.01, t);
    kicked = e.action() == Action::kick_right;
  }
  EXPECT_TRUE(kicked);
  // The kick says when its foot meets the ball (config/motions/kick_right.yaml).
  EXPECT_DOUBLE_EQ(e.action_contact_s(), 0.95);
  EXPECT_FALSE(e.walk().walking());
  run(e, with_mode(MotionMode::stand), 3.0, t);
  EXPECT_EQ(e.action(), Action::stand);
  EXPECT_EQ(e.action_contact_s(), 0.0);
}

TEST(MotionEngine, AFallGoesLimpAndTheRobotGetsUpFromItsFront) {
  MotionEngine e(MotionLibrary::load(kConfig));
  double t = 0;
  run(e, with_mode(MotionMode::stand), 0.5, t, Imu{});
  run(e, with_mode(MotionMode::stand), 0.1, t, Imu{0, 0.9, 0, 2.0});
  EXPECT_EQ(e.action(), Action::falling);
  EXPECT_LE(e.stiffness(), 0.1);
  run(e, with_mode(MotionMode::stand), 1.0, t, Imu{0, 1.5, 0, 0});  // lying still on the front
  EXPECT_EQ(e.action(), Action::get_up_front);
  run(e, with_mode(MotionMode::stand), 6.0, t, Imu{});
  EXPECT_EQ(e.action(), Action::stand);
  EXPECT_EQ(e.fall_state(), FallState::upright);
}

TEST(MotionEngine, TheHeadLooksAtAPointAndScans) {
  const auto [yaw, pitch] = look_at(1000, 1000, 0, 441.5);
  EXPECT_NEAR(yaw, 0.7854, 1e-3);
  EXPECT_NEAR(pitch, std::atan2(441.5, std::hypot(1000.0, 1000.0)), 1e-9);
  MotionEngine e(MotionLibrary::load(kConfig));
  double t = 0;
  MotionRequest r;
  r.head_mode = HeadMode::look_at;
  r.look_at_x_mm = 1000;
  r.look_at_y_mm = 1000;
  run(e, r, 1.0, t);
  EXPECT_NEAR(e.joints()[index(Joint::HeadYaw)], 0.7854, 1e-3);
  r.head_mode = HeadMode::scan;
  r.scan_amplitude = 1.0;
  r.scan_period_s = 2.0;
  double lo = 0, hi = 0;
  for (int i = 0; i < 400; ++i) {
    run(e, r, 0.01, t);
    lo = std::min(lo, e.joints()[index(Joint::HeadYaw)]);
    hi = std::max(hi, e.joints()[index(Joint::HeadYaw)]);
  }
  EXPECT_LT(lo, -0.9);
  EXPECT_GT(hi, 0.9);
}
