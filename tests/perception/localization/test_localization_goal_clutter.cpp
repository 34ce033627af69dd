// In front of a goal: its frame on the ground and the net behind it are not
// field lines or robots, a robot pushed into it relocalizes on the carpet,
// and a T corner seen as an X still localizes.
#include "walk.hpp"

#include <gtest/gtest.h>

namespace slat::perception::localization {
namespace {

using testing::SyntheticWorld;
using testing::Walk;
using testing::kOwnJersey;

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

}  // namespace
}  // namespace slat::perception::localization
