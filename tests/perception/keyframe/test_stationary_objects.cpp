// The stationary-object term (thesis §4.3): ICP on known transforms, eq. 4.8-4.9.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <stdexcept>

#include "slat/perception/keyframe/icp.hpp"
#include "slat/perception/keyframe/stationary_objects.hpp"

using namespace slat;
using namespace slat::perception;
using namespace slat::perception::keyframe;

namespace {

/// Points every 20 mm along a T-corner and a penalty-box-like L ahead of the robot.
std::vector<Eigen::Vector2d> field_lines() {
  std::vector<Eigen::Vector2d> points;
  for (double y = -1500; y <= 1500; y += 20) points.emplace_back(2000, y);    // a long line across
  for (double x = 1000; x < 2000; x += 20) points.emplace_back(x, 300);      // the T's stem
  for (double x = 800; x <= 1400; x += 20) points.emplace_back(x, -900);     // an L
  for (double y = -900; y <= -400; y += 20) points.emplace_back(1400, y);
  return points;
}

std::vector<RobotPoint> as_robot_points(const std::vector<Eigen::Vector2d>& points) {
  std::vector<RobotPoint> out;
  for (const auto& p : points) out.emplace_back(p);
  return out;
}

Eigen::Isometry2d transform(double x, double y, double theta) {
  return core::OdometryDelta(x, y, theta).to_isometry();
}

}  // namespace

TEST(Icp, RecoversAKnownTransform) {
  const auto target = field_lines();
  const Eigen::Isometry2d truth = transform(40, -30, 0.04);  // an odometry error ICP must remove
  std::vector<Eigen::Vector2d> source;
  for (const auto& p : target) source.push_back(truth.inverse() * p);
  IcpParams params;
  params.max_iterations = 50;
  params.converged_mm = 0.01;
  const auto result = register_icp(source, target, Eigen::Isometry2d::Identity(), params);
  EXPECT_LT((result.target_from_source.translation() - truth.translation()).norm(), 1.0);
  EXPECT_LT((result.target_from_source.linear() - truth.linear()).norm(), 1e-3);
  EXPECT_LT(result.mean_absolute_error_mm, 1.0);
}

TEST(Icp, ErrorGrowsWithWhatDoesNotRegister) {
  const auto target = field_lines();
  auto source = target;
  for (double x = 500; x <= 1500; x += 20) source.emplace_back(x, 1200);  // a line the keyframe lacks
  const auto result = register_icp(source, target, Eigen::Isometry2d::Identity(), {});
  EXPECT_GT(result.mean_absolute_error_mm, 50.0);
}

TEST(Icp, DownsamplesToOnePointPerCell) {
  const std::vector<Eigen::Vector2d> points{{0, 0}, {10, 10}, {49, 49}, {50, 0}, {-1, 0}};
  EXPECT_EQ(downsample(points, 50).size(), 3u);
  EXPECT_EQ(downsample(points, 0).size(), points.size());
}

TEST(StationaryObjects, SameLinesGiveNoEntropy) {
  const auto lines = as_robot_points(field_lines());
  const auto term = stationary_object_term(lines, lines, {}, {});
  ASSERT_TRUE(term.icp_error_mm.has_value());
  EXPECT_LT(*term.icp_error_mm, 1e-6);
  EXPECT_NEAR(term.similarity, 1.0, 1e-6);
  EXPECT_NEAR(term.entropy, 0.0, 1e-4);
}

TEST(StationaryObjects, OdometryIsTheInitialGuess) {
  // The robot walked 300 mm forward and turned 0.3 rad: its view of the same
  // lines registers with the odometry as the start.
  const auto world = field_lines();
  const core::OdometryDelta walked(300, 50, 0.3);  // current robot in the keyframe's frame
  std::vector<Eigen::Vector2d> seen_now;
  for (const auto& p : world) seen_now.push_back(walked.to_isometry().inverse() * p);
  const auto term = stationary_object_term(as_robot_points(world), as_robot_points(seen_now), walked, {});
  ASSERT_TRUE(term.icp_error_mm.has_value());
  EXPECT_LT(*term.icp_error_mm, 1.0);
  EXPECT_LT(term.entropy, 0.1);
}

TEST(StationaryObjects, FollowsEquationsFourEightAndNine) {
  const auto target = as_robot_points(field_lines());
  auto current = target;
  for (double x = 500; x <= 1500; x += 20) current.emplace_back(x, 1200);
  StationaryObjectParams params;
  params.c = 0.02;
  const auto term = stationary_object_term(target, current, {}, params);
  ASSERT_TRUE(term.icp_error_mm.has_value());
  const double s = std::exp(-0.02 * *term.icp_error_mm);
  const double p = 0.5 * (1 - s);
  EXPECT_NEAR(term.similarity, s, 1e-12);
  EXPECT_NEAR(term.p_current, p, 1e-12);
  EXPECT_NEAR(term.entropy, -p * std::log2(p) - (1 - p) * std::log2(1 - p), 1e-12);
}

TEST(StationaryObjects, MissingLinePointsOnOneSideMeanTheFramesDiffer) {
  const auto lines = as_robot_points(field_lines());
  const std::vector<RobotPoint> two{{1000, 0}, {1000, 100}};  // fewer than 3: none
  auto term = stationary_object_term(lines, two, {}, {});
  EXPECT_EQ(term.similarity, 0.0);
  EXPECT_NEAR(term.entropy, 1.0, 1e-12);  // p = 0.5
  EXPECT_FALSE(term.icp_error_mm.has_value());
  term = stationary_object_term({}, lines, {}, {});
  EXPECT_EQ(term.similarity, 0.0);
  term = stationary_object_term(two, {}, {}, {});
  EXPECT_EQ(term.similarity, 1.0);
  EXPECT_EQ(term.entropy, 0.0);
  EXPECT_FALSE(term.icp_error_mm.has_value());
}

TEST(Icp, ATargetFindsTheNearestPoint) {
  const auto points = field_lines();
  const IcpTarget target(points);
  ASSERT_EQ(target.size(), points.size());
  for (const Eigen::Vector2d& query : {Eigen::Vector2d(1990, 13), Eigen::Vector2d(1200, 310), Eigen::Vector2d(-400, 0),
                                       Eigen::Vector2d(1401, -653), Eigen::Vector2d(1401, -650)}) {
    double best = (points[0] - query).squaredNorm();
    for (const auto& p : points) best = std::min(best, (p - query).squaredNorm());
    const auto n = target.nearest(query);
    ASSERT_LT(n.index, points.size());
    EXPECT_DOUBLE_EQ((points[n.index] - query).squaredNorm(), best);  // one of them where two are as near
    EXPECT_DOUBLE_EQ(n.squared_distance, best);
  }
  // The long line across: its normal is along x.
  ASSERT_TRUE(target.normal(10).has_value());
  EXPECT_NEAR(std::abs(target.normal(10)->x()), 1.0, 1e-9);
  EXPECT_THROW(IcpTarget({}), std::invalid_argument);
}

TEST(Icp, ATargetBuiltOnceRegistersLikeAOneOffRegistration) {
  // The gate keeps the keyframe's target and registers every later frame
  // onto it: the same results as building the target for each frame.
  const auto points = field_lines();
  const IcpTarget target(points);
  for (const auto& truth : {transform(40, -30, 0.04), transform(-120, 60, -0.1), transform(0, 0, 0)}) {
    std::vector<Eigen::Vector2d> source;
    for (const auto& p : points) source.push_back(truth.inverse() * p);
    for (double x = 500; x <= 1500; x += 40) source.emplace_back(x, 1200);  // and a line the keyframe lacks
    const auto cached = register_icp(source, target, Eigen::Isometry2d::Identity(), {});
    const auto one_off = register_icp(source, points, Eigen::Isometry2d::Identity(), {});
    EXPECT_EQ(cached.mean_absolute_error_mm, one_off.mean_absolute_error_mm);
    EXPECT_EQ(cached.iterations, one_off.iterations);
    EXPECT_EQ(cached.target_from_source.matrix(), one_off.target_from_source.matrix());
  }
}

TEST(StationaryObjects, KeyframeLinesPreparedOnceGiveTheSameTerm) {
  const auto world = field_lines();
  const auto keyframe = as_robot_points(world);
  const KeyframeLines prepared(keyframe, StationaryObjectParams{});
  EXPECT_EQ(prepared.size(), keyframe.size());
  for (const core::OdometryDelta walked : {core::OdometryDelta(300, 50, 0.3), core::OdometryDelta(40, 0, 0.05)}) {
    std::vector<Eigen::Vector2d> seen_now;
    for (const auto& p : world) seen_now.push_back(walked.to_isometry().inverse() * p);
    const auto current = as_robot_points(seen_now);
    const auto a = stationary_object_term(prepared, current, walked, {});
    const auto b = stationary_object_term(keyframe, current, walked, {});
    EXPECT_EQ(a.icp_error_mm, b.icp_error_mm);
    EXPECT_EQ(a.entropy, b.entropy);
    EXPECT_EQ(a.icp_iterations, b.icp_iterations);
  }
  const std::vector<RobotPoint> none;
  EXPECT_EQ(KeyframeLines(none, StationaryObjectParams{}).size(), 0u);
  EXPECT_FALSE(KeyframeLines(none, StationaryObjectParams{}).target().has_value());
  EXPECT_EQ(stationary_object_term(KeyframeLines(none, StationaryObjectParams{}), keyframe, {}, {}).similarity, 0.0);
}

TEST(Icp, ABoundOnlySpeedsTheNearestPointsUp) {
  const auto points = field_lines();
  const IcpTarget target(points);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> x(600, 2200), y(-1600, 1600), scale(1.0, 3.0);
  for (int q = 0; q < 200; ++q) {
    const Eigen::Vector2d query(x(rng), y(rng));
    std::array<std::size_t, 3> index{}, bounded_index{};
    std::array<double, 3> squared{}, bounded_squared{};
    ASSERT_EQ(target.nearest(query, index, squared), 3u);
    EXPECT_EQ(index[0], target.nearest(query).index);
    // A bound at or above the third distance, and one too tight (then the search runs unbounded).
    for (const double bound : {squared[2], squared[2] * scale(rng), squared[0] * 0.5}) {
      ASSERT_EQ(target.nearest(query, bounded_index, bounded_squared, bound), 3u);
      EXPECT_EQ(bounded_index, index);
      EXPECT_EQ(bounded_squared, squared);
    }
  }
}

TEST(Icp, TheNeighboursItReusesAreTheTrees) {
  // ICP asks the tree again only where a point's nearest keyframe point may
  // have changed. Its error must be what every point's nearest point, asked
  // of the tree, gives at the transform it returns.
  auto points = field_lines();
  points.push_back(points[10]);  // a duplicate: ties
  const IcpTarget target(points);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> jitter(-15, 15), shift(-150, 150), turn(-0.15, 0.15);
  const IcpParams params;
  for (int c = 0; c < 40; ++c) {
    const auto truth = c == 0 ? transform(0, 0, 0) : transform(shift(rng), shift(rng), turn(rng));
    std::vector<Eigen::Vector2d> source;
    for (std::size_t i = 0; i < points.size(); i += 3) {
      source.push_back(truth.inverse() * (points[i] + Eigen::Vector2d(jitter(rng), jitter(rng))));
    }
    for (double x = 500; x <= 1500; x += 40) source.emplace_back(x, 1200);
    const auto result = register_icp(source, target, Eigen::Isometry2d::Identity(), params);
    EXPECT_GE(result.iterations, 1);
    double error_sum = 0;
    for (const auto& p : source) {
      const Eigen::Vector2d m = result.target_from_source * p;
      const auto n = target.nearest(m);
      const Eigen::Vector2d offset = m - points[n.index];
      const auto& normal = target.normal(n.index);
      const bool on_line = normal && std::sqrt(n.squared_distance) <= params.line_neighbourhood_mm;
      error_sum += on_line ? std::abs(offset.dot(*normal)) : offset.norm();
    }
    EXPECT_EQ(result.mean_absolute_error_mm, error_sum / static_cast<double>(source.size()));
  }
}

TEST(Icp, TheOtherDirectionMeasuresTheTargetAgainstTheSource) {
  const IcpTarget target(field_lines());
  std::vector<std::size_t> all(target.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
  const auto same = field_lines();
  EXPECT_NEAR(target_to_source_error_mm(target, all, same, {}), 0.0, 1e-9);
  // The long line seen 10 mm further out: its points are 10 mm off along
  // their normal, whatever the sampling along the line.
  std::vector<Eigen::Vector2d> shifted;
  for (double y = -1500; y <= 1500; y += 35) shifted.emplace_back(2010, y);
  std::vector<std::size_t> long_line;
  for (std::size_t i = 0; i < target.size(); ++i) {
    const auto& p = target.points()[i];  // away from its ends and the T, where it is a line
    if (p.x() == 2000 && std::abs(p.y()) < 1400 && std::abs(p.y() - 300) > 150) long_line.push_back(i);
  }
  EXPECT_NEAR(target_to_source_error_mm(target, long_line, shifted, {}), 10.0, 1e-6);
  EXPECT_THROW(target_to_source_error_mm(target, {}, same, {}), std::invalid_argument);
}

TEST(StationaryObjects, ALandmarkThatLeftTheViewIsAChange) {
  // The L has left the view; all the rest registers exactly.
  const auto keyframe = as_robot_points(field_lines());
  std::vector<Eigen::Vector2d> without_l;
  for (const auto& p : field_lines()) {
    const bool on_l = p.x() <= 1400 && p.y() <= -400;
    if (!on_l) without_l.push_back(p);
  }
  const auto current = as_robot_points(without_l);
  StationaryObjectParams thesis;
  thesis.symmetric_error = false;
  const auto one_way = stationary_object_term(keyframe, current, {}, thesis);
  EXPECT_LT(*one_way.icp_error_mm, 1.0);  // the thesis's E sees nothing missing
  const auto both_ways = stationary_object_term(keyframe, current, {}, StationaryObjectParams{});
  EXPECT_NEAR(*both_ways.current_to_keyframe_mm, *one_way.icp_error_mm, 1e-9);
  EXPECT_GT(*both_ways.keyframe_to_current_mm, 50.0);
  EXPECT_GT(*both_ways.icp_error_mm, 17.0);  // H_SO above tau 0.6
  EXPECT_GT(both_ways.entropy, 0.6);
  EXPECT_FALSE(one_way.keyframe_to_current_mm.has_value());
  // And what is in both frames stays no change.
  const auto unchanged = stationary_object_term(keyframe, keyframe, {}, StationaryObjectParams{});
  EXPECT_LT(*unchanged.icp_error_mm, 1.0);
}

TEST(StationaryObjects, LinePointsBeyondTheRangeAreLeftOut) {
  auto near = field_lines();
  auto keyframe = near, current = near;
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> jitter(-150, 150);
  for (double y = -2000; y <= 2000; y += 40) {  // a far line, seen rough in each frame
    keyframe.emplace_back(4500 + jitter(rng), y);
    current.emplace_back(4500 + jitter(rng), y);
  }
  StationaryObjectParams params;
  params.max_range_mm = 3500;
  const auto limited = stationary_object_term(as_robot_points(keyframe), as_robot_points(current), {}, params);
  EXPECT_LT(*limited.icp_error_mm, 1.0);
  params.max_range_mm = 0;
  const auto all = stationary_object_term(as_robot_points(keyframe), as_robot_points(current), {}, params);
  EXPECT_GT(*all.icp_error_mm, 10.0);
  // Only far points on one side: that side has none.
  std::vector<Eigen::Vector2d> far_only(keyframe.begin() + static_cast<std::ptrdiff_t>(near.size()), keyframe.end());
  params.max_range_mm = 3500;
  const auto far = stationary_object_term(as_robot_points(far_only), as_robot_points(current), {}, params);
  EXPECT_EQ(far.similarity, 0.0);
  EXPECT_FALSE(far.icp_error_mm.has_value());
}
