// Several hypotheses: a pose from one frame with only the field half as
// prior, and the mirror pose kept until a teammate breaks the symmetry.
#include "walk.hpp"

#include "slat/perception/localization/pose_from_one_frame.hpp"

#include <gtest/gtest.h>

namespace slat::perception::localization {
namespace {

using testing::SyntheticWorld;
using testing::Walk;
using testing::kOwnJersey;
using testing::teammate_message;
using testing::walk_motion;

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

}  // namespace
}  // namespace slat::perception::localization
