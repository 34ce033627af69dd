// Image preprocessing against the sim's ground truth: rendered views across
// the field.
#include "shots.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>

namespace {

using namespace preprocessing_test;

/// Field lines (and the circle) sampled every 10 mm, projected into the image.
std::vector<Eigen::Vector2d> projected_lines(const Shot& s) {
  std::vector<P2> pts;
  for (const auto& line : field().lines()) {
    const Eigen::Vector2d a(line.segment.a.x, line.segment.a.y);
    const Eigen::Vector2d b(line.segment.b.x, line.segment.b.y);
    const int n = static_cast<int>((b - a).norm() / 10.0) + 1;
    for (int i = 0; i <= n; ++i) pts.emplace_back(Eigen::Vector2d(a + (b - a) * (i / static_cast<double>(n))));
  }
  const auto& c = field().centre_circle();
  for (int i = 0; i < 480; ++i) {
    const double t = 2.0 * core::kPi * i / 480.0;
    pts.emplace_back(c.centre.x + c.radius * std::cos(t), c.centre.y + c.radius * std::sin(t));
  }
  std::vector<Eigen::Vector2d> out;
  const auto inv = s.pose.inverse();
  for (const P2& p : pts) {
    if (const auto px = s.camera.ground_to_pixel(inv * p)) {
      if (px->x() > -20 && px->y() > -20 && px->x() < s.camera.width() + 20 && px->y() < s.camera.height() + 20) out.push_back(*px);
    }
  }
  return out;
}

double nearest(const std::vector<Eigen::Vector2d>& pts, double u, double v) {
  double best = 1e9;
  for (const auto& p : pts) best = std::min(best, std::hypot(p.x() - u, p.y() - v));
  return best;
}

/// The first row of column u whose ground point lies on the carpet (the
/// carpet's edge as the camera sees it), or nullopt.
std::optional<int> true_carpet_top(const Shot& s, int u) {
  const auto carpet = field().carpet_area();
  for (int v = 0; v < s.camera.height(); ++v) {
    if (const auto g = s.camera.pixel_to_ground(u, v)) {
      if (carpet.contains(s.pose * *g)) return v;
    }
  }
  return std::nullopt;
}
// --- renders ---------------------------------------------------------------

TEST(Render, LineCandidatesLieOnTrueLines) {
  std::size_t total = 0, within = 0;
  for (const View& v : views()) {
    const Shot s = shoot(v.pose, v.camera, v.yaw, v.pitch);
    const auto truth = projected_lines(s);
    std::size_t here = 0;
    for (std::size_t i = 0; i < s.out.lines.count; ++i) {
      const auto& p = s.out.lines.points[i].pixel;
      if (nearest(truth, p.u, p.v) <= 2.0) ++here;
    }
    total += s.out.lines.count;
    within += here;
    std::printf("[ lines    ] view at (%.0f, %.0f): %u candidates, %.1f%% within 2 px\n", s.pose.x(),
                s.pose.y(), s.out.lines.count, 100.0 * static_cast<double>(here) / std::max<double>(1, s.out.lines.count));
  }
  ASSERT_GT(total, 500u);
  const double share = static_cast<double>(within) / static_cast<double>(total);
  std::printf("[ lines    ] all: %zu candidates, %.1f%% within 2 px of a true line\n", total, 100.0 * share);
  EXPECT_GE(share, 0.90);
}

TEST(Render, BoundaryFollowsTheCarpetEdge) {
  std::vector<double> errors;
  for (const View& v : views()) {
    const Shot s = shoot(v.pose, v.camera, v.yaw, v.pitch);
    ASSERT_EQ(s.out.boundary.valid, 1);
    for (std::size_t i = 0; i < s.out.boundary.count; ++i) {
      const auto& p = s.out.boundary.points[i];
      const auto top = true_carpet_top(s, static_cast<int>(p.u));
      if (!top || *top <= 0) continue;  // carpet edge not in this column
      errors.push_back(std::abs(static_cast<double>(p.v) - *top));
    }
  }
  ASSERT_GT(errors.size(), 100u);
  std::sort(errors.begin(), errors.end());
  const double median = errors[errors.size() / 2];
  const double p90 = errors[errors.size() * 9 / 10];
  std::printf("[ boundary ] %zu columns: median %.1f px, 90%% %.1f px from the carpet edge\n", errors.size(), median, p90);
  EXPECT_LE(median, 3.0);
  EXPECT_LE(p90, 8.0);
}

TEST(Render, RobotsGiveMovingObjectCandidates) {
  using core::deg_to_rad;
  struct Case {
    core::RobotPose self;
    double yaw, pitch;
    std::vector<render::RenderRobot> others;
  };
  const std::vector<Case> cases{
      {core::RobotPose(0, 0, 0), 0.0, 0.2, {{core::RobotPose(1500, 0, deg_to_rad(180)), 2, 1}}},
      {core::RobotPose(0, 0, 0), 0.0, 0.1, {{core::RobotPose(2500, 600, deg_to_rad(90)), 1, 2}, {core::RobotPose(3500, -900, 0), 2, 3}}},
      {core::RobotPose(-2000, 1000, deg_to_rad(-20)), 0.1, 0.25, {{core::RobotPose(-1000, 400, 0), 1, 2}, {core::RobotPose(-400, 1200, 1.0), 2, 1}}},
      {core::RobotPose(1000, -2000, deg_to_rad(90)), -0.2, 0.15, {{core::RobotPose(1500, 0, deg_to_rad(-90)), 2, 2}, {core::RobotPose(600, 1000, 0), 1, 4}}},
  };
  int robots = 0, found = 0, close_enough = 0;
  for (const Case& c : cases) {
    const Shot s = shoot(c.self, core::CameraId::upper, c.yaw, c.pitch, c.others);
    for (const auto& r : s.truth.robots) {
      const P2 rel_field = r.ground_point;
      const auto rel = c.self.inverse() * rel_field;
      const double distance = rel.norm();
      if (distance > 4000.0 || r.visible_fraction < 0.5 || !r.ground_point_in_image) continue;
      ++robots;
      double best = 1e9;
      bool overlaps = false;
      for (std::size_t i = 0; i < s.out.objects.count; ++i) {
        const auto& m = s.out.objects.candidates[i];
        if (m.u1 < r.box.u0 || m.u0 > r.box.u1 || m.v1 < r.box.v0 || m.v0 > r.box.v1) continue;
        overlaps = true;
        if (m.ground_valid) best = std::min(best, std::hypot(m.ground.x - rel.x, m.ground.y - rel.y));
      }
      found += overlaps ? 1 : 0;
      close_enough += overlaps && best <= 0.1 * distance ? 1 : 0;
      std::printf("[ robots   ] robot at %.0f mm: %s, ground error %.0f mm (%.1f%%)\n", distance,
                  overlaps ? "found" : "MISSED", best, 100.0 * best / distance);
    }
  }
  ASSERT_GE(robots, 5);
  EXPECT_EQ(found, robots);
  EXPECT_EQ(close_enough, found);
}

TEST(Render, CandidatesAreBounded) {
  const Shot s = shoot(views()[0].pose, core::CameraId::upper, 0.05, 0.13);
  EXPECT_LE(s.out.lines.count, slat::perception::LineCandidates::kMax);
  EXPECT_LE(s.out.objects.count, slat::perception::MovingObjectCandidates::kMax);
  EXPECT_LE(s.out.boundary.count, slat::perception::FieldBoundary::kMaxPoints);
  for (std::size_t i = 1; i < s.out.boundary.count; ++i) {
    EXPECT_GT(s.out.boundary.points[i].u, s.out.boundary.points[i - 1].u);
  }
}

}  // namespace
