// Tracks of robots that are not teammates: created, followed, kept apart,
// missed, forgotten and removed.
#include "walk.hpp"

#include <gtest/gtest.h>

#include <set>

namespace slat::perception::localization {
namespace {

using testing::SeenRobot;
using testing::Walk;
using testing::kOpponentJersey;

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

}  // namespace
}  // namespace slat::perception::localization
