// The pendulum walk: its zero-moment point stays in the support foot and its
// centre of mass between the feet, its joints within the limits, and its
// odometry is what was commanded.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "slat/motion/lipm_walk.hpp"

using namespace slat::motion;

namespace {

constexpr double kDt = 0.002;

std::vector<Eigen::Vector2d> foot_corners(const Footprint& f, Side side, const LegDimensions& d) {
  const double out = side == Side::left ? d.foot_outer : -d.foot_outer;
  const double in = side == Side::left ? -d.foot_inner : d.foot_inner;
  std::vector<Eigen::Vector2d> corners;
  for (double x : {d.foot_front, -d.foot_back}) {
    for (double y : {out, in}) {
      const double c = std::cos(f.yaw), s = std::sin(f.yaw);
      corners.push_back(f.position + Eigen::Vector2d(c * x - s * y, s * x + c * y));
    }
  }
  return corners;
}

double cross(const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
}

/// Distance by which p lies outside the convex hull of points (<= 0: inside).
double outside_hull(std::vector<Eigen::Vector2d> pts, const Eigen::Vector2d& p) {
  std::sort(pts.begin(), pts.end(), [](const auto& a, const auto& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  std::vector<Eigen::Vector2d> hull;
  for (int pass = 0; pass < 2; ++pass) {
    const std::size_t start = hull.size();
    for (const auto& q : pts) {
      while (hull.size() >= start + 2 && cross(hull[hull.size() - 2], hull.back(), q) <= 0) hull.pop_back();
      hull.push_back(q);
    }
    hull.pop_back();
    std::reverse(pts.begin(), pts.end());
  }
  double worst = -1e9;
  for (std::size_t i = 0; i < hull.size(); ++i) {
    const Eigen::Vector2d a = hull[i], b = hull[(i + 1) % hull.size()];
    const Eigen::Vector2d edge = (b - a).normalized();
    worst = std::max(worst, -(edge.x() * (p - a).y() - edge.y() * (p - a).x()));
  }
  return worst;
}

struct Phase {
  WalkVelocity velocity;
  double seconds;
};

/// Walks the phases, checking the pendulum and the joints at every instant.
void walk_and_check(LipmWalk& walk, const std::vector<Phase>& phases, int& single_support_checks) {
  const LegDimensions dims;
  std::vector<Eigen::Vector2d> com;
  std::vector<bool> same_support;
  std::vector<WalkInstant> instants;
  for (const auto& phase : phases) {
    for (int i = 0; i < static_cast<int>(phase.seconds / kDt); ++i) {
      const auto steps_before = walk.steps_taken();
      walk.step(phase.velocity, kDt);
      ASSERT_TRUE(within_limits(walk.joints()));
      const WalkInstant& now = walk.instant();
      // The CoM never leaves the hull of both feet.
      std::vector<Eigen::Vector2d> both = foot_corners(now.left, Side::left, dims);
      for (const auto& c : foot_corners(now.right, Side::right, dims)) both.push_back(c);
      ASSERT_LE(outside_hull(both, now.com), 0.0) << "CoM outside the feet";
      com.push_back(now.com);
      same_support.push_back(walk.steps_taken() == steps_before && !now.double_support);
      instants.push_back(now);
    }
  }
  // The ZMP from the CoM's acceleration, c - c'' z / g, in the support foot.
  const double z_over_g = walk.params().com_height_mm / 9810.0;
  for (std::size_t i = 1; i + 1 < com.size(); ++i) {
    if (!same_support[i - 1] || !same_support[i] || !same_support[i + 1]) continue;
    if (instants[i - 1].support != instants[i + 1].support) continue;
    const Eigen::Vector2d acc = (com[i + 1] - 2 * com[i] + com[i - 1]) / (kDt * kDt);
    const Eigen::Vector2d zmp = com[i] - z_over_g * acc;
    const WalkInstant& now = instants[i];
    const Footprint& support = now.support == Side::left ? now.left : now.right;
    ASSERT_LE(outside_hull(foot_corners(support, now.support, dims), zmp), 0.5)
        << "ZMP outside the support foot at " << i;
    ++single_support_checks;
  }
}

}  // namespace

TEST(LipmWalk, StandsStillWithoutARequest) {
  LipmWalk walk;
  for (int i = 0; i < 100; ++i) walk.step({}, 0.01);
  EXPECT_FALSE(walk.walking());
  EXPECT_NEAR(walk.odometry().x(), 0.0, 1e-9);
  EXPECT_TRUE(walk.legs_exact());
  EXPECT_TRUE(within_limits(walk.joints()));
}

TEST(LipmWalk, ZmpInTheSupportFootAndCoMBetweenTheFeetInEveryDirection) {
  const std::vector<std::vector<Phase>> walks = {
      {{{250, 0, 0}, 2}, {{}, 1.5}},
      {{{-150, 0, 0}, 2}, {{}, 1.5}},
      {{{0, 150, 0}, 2}, {{0, -150, 0}, 2}, {{}, 1.5}},
      {{{0, 0, 1.0}, 2}, {{0, 0, -1.0}, 2}, {{}, 1.5}},
      {{{200, 80, 0.5}, 2}, {{100, -100, -0.8}, 2}, {{}, 1.5}},
      {{{250, 0, 0}, 1}, {{-150, 0, 0}, 1}, {{250, 150, 1.0}, 1}, {{-100, -150, -1.0}, 1}, {{}, 1.5}},
  };
  for (std::size_t w = 0; w < walks.size(); ++w) {
    SCOPED_TRACE("walk " + std::to_string(w));
    LipmWalk walk;
    int checks = 0;
    walk_and_check(walk, walks[w], checks);
    EXPECT_GT(checks, 500);
    EXPECT_FALSE(walk.walking()) << "it stops when asked";
  }
}

TEST(LipmWalk, OdometryOfAForwardWalkIsWhatWasCommanded) {
  LipmWalk walk;
  // 200 mm/s for 5 s, reached at 500 mm/s^2 (0.4 s ramp up and down).
  for (int i = 0; i < 500; ++i) walk.step({200, 0, 0}, 0.01);
  for (int i = 0; i < 300; ++i) walk.step({}, 0.01);
  EXPECT_FALSE(walk.walking());
  const auto odo = walk.odometry();
  const double commanded = 200 * 5 - 0.5 * 200 * 0.4 + 0.5 * 200 * 0.4;  // ramps cancel
  EXPECT_NEAR(odo.x(), commanded, 80.0);  // within about a step
  EXPECT_NEAR(odo.y(), 0.0, 15.0);
  EXPECT_NEAR(odo.theta(), 0.0, 0.02);
  EXPECT_GT(walk.steps_taken(), 15u);
}

TEST(LipmWalk, OdometryOfATurnAndASideWalkIsWhatWasCommanded) {
  // Within 10 % of the commanded turn and distance (the ramps up and down
  // cancel), no drift across it, and the stop.
  {
    LipmWalk walk;
    for (int i = 0; i < 400; ++i) walk.step({0, 0, 0.5}, 0.01);
    for (int i = 0; i < 300; ++i) walk.step({}, 0.01);
    std::printf("turn 0.5 rad/s for 4 s: %.2f rad\n", walk.odometry().theta());
    EXPECT_NEAR(walk.odometry().theta(), 2.0, 0.2);
    EXPECT_LT(std::hypot(walk.odometry().x(), walk.odometry().y()), 40.0);
    EXPECT_FALSE(walk.walking());
  }
  for (const double vy : {100.0, -100.0, 120.0}) {
    LipmWalk walk;
    for (int i = 0; i < 400; ++i) walk.step({0, vy, 0}, 0.01);
    for (int i = 0; i < 300; ++i) walk.step({}, 0.01);
    std::printf("side %.0f mm/s for 4 s: %.0f mm\n", vy, walk.odometry().y());
    EXPECT_NEAR(walk.odometry().y(), 4 * vy, 0.1 * 4 * std::abs(vy));
    EXPECT_NEAR(walk.odometry().x(), 0.0, 20.0);
    EXPECT_NEAR(walk.odometry().theta(), 0.0, 0.02);
    EXPECT_FALSE(walk.walking());
  }
}

TEST(LipmWalk, ASideWalkReversesAndExecutesWhatWasCommanded) {
  // Left at full speed, then right: the steps follow the commanded velocity
  // (what the sim and the odometry integrate is what behavior asked for).
  // Compared after the stop: while walking the CoM (the robot frame's
  // origin) sways up to a step away from where the steps take it.
  LipmWalk walk;
  double y_commanded = 0, y_walked = 0, y_leftmost = 0;
  for (int i = 0; i < 900; ++i) {
    walk.step(i < 300 ? WalkVelocity{0, 120, 0} : i < 600 ? WalkVelocity{0, -120, 0} : WalkVelocity{}, 0.01);
    y_commanded += walk.commanded().vy_mm_s * 0.01;
    y_walked += walk.executed().vy_mm_s * 0.01;
    y_leftmost = std::max(y_leftmost, y_walked);
    EXPECT_TRUE(walk.legs_exact()) << i;
  }
  std::printf("left and back: walked %.0f mm, commanded %.0f mm, turned at %.0f mm\n", y_walked,
              y_commanded, y_leftmost);
  EXPECT_FALSE(walk.walking());
  EXPECT_GT(y_leftmost, 300.0);
  EXPECT_NEAR(y_walked, y_commanded, 40.0);
  EXPECT_NEAR(walk.odometry().y(), y_walked, 1e-6);
}

TEST(LipmWalk, ExecutedVelocitiesIntegrateToTheOdometry) {
  // The sim moves the body by the executed velocity of each cycle.
  LipmWalk walk;
  slat::core::Pose2D<slat::core::OdometryFrame, slat::core::RobotFrame> integrated;
  for (int i = 0; i < 600; ++i) {
    walk.step(i < 400 ? WalkVelocity{180, 40, 0.3} : WalkVelocity{}, 0.01);
    const auto& v = walk.executed();
    integrated = integrated * slat::core::OdometryDelta(v.vx_mm_s * 0.01, v.vy_mm_s * 0.01,
                                                        v.omega_rad_s * 0.01);
  }
  EXPECT_NEAR(integrated.x(), walk.odometry().x(), 1e-6);
  EXPECT_NEAR(integrated.y(), walk.odometry().y(), 1e-6);
  EXPECT_NEAR(integrated.theta(), walk.odometry().theta(), 1e-9);
}

TEST(LipmWalk, LegsReachTheirTargetsWhileWalking) {
  LipmWalk walk;
  int inexact = 0;
  for (int i = 0; i < 800; ++i) {
    walk.step({250, 100, 0.8}, 0.01);
    if (!walk.legs_exact()) ++inexact;
  }
  EXPECT_EQ(inexact, 0);
}

TEST(LipmWalk, RandomRequestChangesNeverLetTheCoMLeaveTheFeet) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int trial = 0; trial < 6; ++trial) {
    SCOPED_TRACE("trial " + std::to_string(trial));
    std::vector<Phase> phases;
    for (int i = 0; i < 4; ++i) {
      phases.push_back({{200 * u(rng) + 50, 150 * u(rng), u(rng)}, 0.8});
    }
    phases.push_back({{}, 1.5});
    LipmWalk walk;
    int checks = 0;
    walk_and_check(walk, phases, checks);
    EXPECT_FALSE(walk.walking());
  }
}

// A keeper's requests: short side steps and turns towards a target a few
// centimetres away, often stopping in between. A stop step placed blindly
// beside the support foot once left the CoM where the next step could not
// catch it, and the walk ran away sideways.
TEST(LipmWalk, AKeepersShortStartsAndStopsNeverLetTheCoMLeaveTheFeet) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1, 1), duration(0.03, 0.6);
  for (int trial = 0; trial < 8; ++trial) {
    SCOPED_TRACE("trial " + std::to_string(trial));
    std::vector<Phase> phases;
    for (int i = 0; i < 30; ++i) {
      const bool stop = u(rng) < -0.3;
      phases.push_back({stop ? WalkVelocity{} : WalkVelocity{40 * u(rng), 120 * u(rng), 0.6 * u(rng)}, duration(rng)});
    }
    phases.push_back({{}, 1.5});
    LipmWalk walk;
    int checks = 0;
    walk_and_check(walk, phases, checks);
    if (::testing::Test::HasFatalFailure()) return;
    EXPECT_FALSE(walk.walking());
  }
}
