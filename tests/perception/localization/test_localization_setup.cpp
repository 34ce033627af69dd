// The localizer's board representation, its parameters (the shipped file,
// bad values), and where it starts from (the game state's poses).
#include "walk.hpp"

#include "slat/perception/world_model.hpp"
#include "slat/shm/schema.hpp"

#include <gtest/gtest.h>

namespace slat::perception::localization {
namespace {

using testing::kFrame;
using testing::kOwnJersey;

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

}  // namespace
}  // namespace slat::perception::localization
