// Object detection: the steps on constructed points, then the accuracy on
// rendered frames against the renderer's ground truth (candidates built from
// the truth with noise, so that detection is measured on its own).
#include "harness.hpp"

#include "slat/core/config.hpp"
#include "slat/perception/detection/field_features.hpp"
#include "slat/sim/render/yuyv.hpp"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <cmath>
#include <iostream>
#include <numbers>
#include "slat/testing/source_tree.hpp"

namespace slat::perception::detection {
namespace {

std::vector<Eigen::Vector2d> segment_points(Eigen::Vector2d a, Eigen::Vector2d b, double step) {
  std::vector<Eigen::Vector2d> out;
  const int n = static_cast<int>((b - a).norm() / step);
  for (int i = 0; i <= n; ++i) out.push_back(a + (b - a) * (static_cast<double>(i) / n));
  return out;
}

std::vector<Corner> corners_of(const std::vector<Eigen::Vector2d>& points) {
  const DetectionParams p;
  const auto lines = fit_lines(points, p.lines);
  return find_corners(lines, std::nullopt, p.circle.radius_mm, p.corners);
}

TEST(DetectionLines, FitsTwoLinesAndAnLCornerPointingIntoIt) {
  auto points = segment_points({1000, -1000}, {1000, 500}, 50);  // arm along +y from the corner (1000,-1000)
  const auto more = segment_points({1000, -1000}, {2500, -1000}, 50);  // arm along +x
  points.insert(points.end(), more.begin(), more.end());
  const DetectionParams p;
  const auto lines = fit_lines(points, p.lines);
  ASSERT_EQ(lines.size(), 2u);
  const auto corners = corners_of(points);
  ASSERT_EQ(corners.size(), 1u);
  EXPECT_EQ(corners[0].kind, LandmarkKind::l_corner);
  EXPECT_NEAR(corners[0].position.x(), 1000, 15);
  EXPECT_NEAR(corners[0].position.y(), -1000, 15);
  EXPECT_NEAR(corners[0].direction, std::numbers::pi / 4, 0.05);
}

TEST(DetectionLines, TCornerPointsAlongTheStemAndXFoldsIntoAQuarter) {
  auto t_points = segment_points({1500, -1500}, {1500, 1500}, 50);
  const auto stem = segment_points({1500, 0}, {500, 0}, 50);  // ends on the bar, runs towards the robot
  t_points.insert(t_points.end(), stem.begin(), stem.end());
  auto t = corners_of(t_points);
  ASSERT_EQ(t.size(), 1u);
  EXPECT_EQ(t[0].kind, LandmarkKind::t_corner);
  EXPECT_NEAR(std::abs(t[0].direction), std::numbers::pi, 0.05);

  auto x_points = segment_points({1000, -1000}, {3000, 1000}, 50);
  const auto other = segment_points({1000, 1000}, {3000, -1000}, 50);
  x_points.insert(x_points.end(), other.begin(), other.end());
  auto x = corners_of(x_points);
  ASSERT_EQ(x.size(), 1u);
  EXPECT_EQ(x[0].kind, LandmarkKind::x_corner);
  EXPECT_NEAR(x[0].direction, std::numbers::pi / 4, 0.05);
  EXPECT_NEAR(x[0].position.x(), 2000, 15);
}

TEST(DetectionLines, MergesCollinearPiecesAndSplitsAtLargeGaps) {
  auto points = segment_points({500, 800}, {1500, 800}, 40);
  const auto piece = segment_points({1700, 800}, {2600, 800}, 40);  // 200 mm gap: the same line
  points.insert(points.end(), piece.begin(), piece.end());
  const auto far = segment_points({4500, 800}, {5500, 800}, 40);  // 1.9 m gap: another segment
  points.insert(points.end(), far.begin(), far.end());
  const auto lines = fit_lines(points, DetectionParams{}.lines);
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_NEAR(lines[0].length(), 2100, 60);
}

TEST(DetectionCircle, FindsTheCircleButNotAnLCorner) {
  std::vector<Eigen::Vector2d> arc;
  const Eigen::Vector2d centre(2000, 300);
  for (double a = 2.0; a < 4.5; a += 0.08) arc.push_back(centre + 750.0 * Eigen::Vector2d(std::cos(a), std::sin(a)));
  const DetectionParams p;
  const auto lines = fit_lines(arc, p.lines);
  const auto circle = fit_circle(arc, lines, p.circle);
  ASSERT_TRUE(circle);
  EXPECT_LT((circle->centre - centre).norm(), 10.0);

  auto corner = segment_points({1000, -1500}, {1000, 1500}, 50);
  const auto arm = segment_points({1000, -1500}, {3500, -1500}, 50);
  corner.insert(corner.end(), arm.begin(), arm.end());
  EXPECT_FALSE(fit_circle(corner, fit_lines(corner, p.lines), p.circle));
}

TEST(DetectionCircle, AnArcThatTheHoughTransformJoinedToAnotherLinesEndStillSupportsIt) {
  // As on the real image of pose 2: the Hough transform took 60 degrees of
  // the circle's near arc and, beyond a gap, the far end of the halfway
  // line for one line 1.3 m long that looks almost straight. The rest of
  // the arc alone covers too little for a circle.
  const auto p = DetectionParams::load(slat::test::config_dir());
  const Eigen::Vector2d centre(2667, 48);
  const auto on_circle = [&](double deg) {
    const double a = deg * std::numbers::pi / 180.0;
    return Eigen::Vector2d(centre + 750.0 * Eigen::Vector2d(std::cos(a), std::sin(a)));
  };
  std::vector<Eigen::Vector2d> points;
  for (double deg = 130; deg < 190; deg += 2.5) points.push_back(on_circle(deg));  // on no line
  const std::size_t joined_from = points.size();
  for (double deg = 190; deg <= 250; deg += 1.5) points.push_back(on_circle(deg));
  for (const auto& q : segment_points({2580, -980}, {2580, -1200}, 15)) points.push_back(q);
  // The joined line, as fit_lines gives it: the points' principal axis.
  FittedLine joined;
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (std::size_t i = joined_from; i < points.size(); ++i) {
    joined.inliers.push_back(static_cast<std::uint16_t>(i));
    mean += points[i];
  }
  mean /= static_cast<double>(joined.inliers.size());
  Eigen::Matrix2d scatter = Eigen::Matrix2d::Zero();
  for (const auto i : joined.inliers) scatter += (points[i] - mean) * (points[i] - mean).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> axes(scatter);
  joined.point = mean;
  joined.direction = axes.eigenvectors().col(1);
  joined.t0 = 1e9;
  joined.t1 = -1e9;
  for (const auto i : joined.inliers) {
    const double t = joined.direction.dot(points[i] - mean);
    joined.t0 = std::min(joined.t0, t);
    joined.t1 = std::max(joined.t1, t);
  }
  ASSERT_GT(joined.length(), p.circle.long_line_mm);
  const auto circle = fit_circle(points, std::vector<FittedLine>{joined}, p.circle);
  ASSERT_TRUE(circle);
  EXPECT_LT((circle->centre - centre).norm(), 30.0);
}

TEST(DetectionMeasurement, VarianceGrowsWithDistance) {
  const MeasurementNoise noise;
  const auto near = measure(RobotPoint(1000, 0), noise, 560.0);
  const auto far = measure(RobotPoint(0, 4000), noise, 560.0);
  EXPECT_NEAR(near.range_mm, 1000, 1e-3);
  EXPECT_NEAR(far.bearing_rad, std::numbers::pi / 2, 1e-6);
  EXPECT_GT(far.var_range, 4.0f * near.var_range);
  EXPECT_NEAR(std::sqrt(near.var_range), 40 + 8e-6 * 1e6, 1e-3);
}

TEST(DetectionParams, ReadsTheShippedConfigAndRejectsUnknownKeys) {
  const auto p = DetectionParams::load(slat::test::config_dir());
  EXPECT_EQ(p.robots.jerseys.size(), 2u);
  EXPECT_DOUBLE_EQ(p.circle.radius_mm, 750.0);
  EXPECT_THROW(DetectionParams::from_config(core::ConfigNode::parse("lines:\n  min_suport: 3\n", "t.yaml")),
               core::ConfigError);
  EXPECT_THROW(DetectionParams::from_config(core::ConfigNode::parse("ball:\n  radius_mm: -1\n", "t.yaml")),
               core::ConfigError);
}

TEST(DetectionAccuracy, OnRenderedFramesFromTruthCandidates) {
  const auto params = DetectionParams::load(slat::test::config_dir());
  test::Scores scores;
  double detect_ms = 0.0;
  constexpr std::uint32_t kFrames = 160;
  for (std::uint32_t seed = 1; seed <= kFrames; ++seed) {
    const test::Frame frame = test::random_frame(seed);
    std::mt19937 rng(seed * 7919u);
    const LineCandidates lines = test::synthetic_line_candidates(frame, rng);
    const MovingObjectCandidates objects = test::synthetic_object_candidates(frame, rng);
    Detections det;
    const auto t0 = std::chrono::steady_clock::now();
    detect(lines, objects, FieldBoundary{}, frame.camera, frame.view(), params, det);
    detect_ms += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    const int fp_before = scores.robot_detections - scores.robot_true_detections;
    const int fp_marks_before = scores.marks - scores.marks_true + scores.posts - scores.posts_true;
    scores.add(frame, det);
    if (std::getenv("DETDBG") && scores.robot_detections - scores.robot_true_detections > fp_before) {
      std::cerr << "seed " << seed << " has a false robot\n";
    }
    if (std::getenv("DETDBG") && scores.marks - scores.marks_true + scores.posts - scores.posts_true > fp_marks_before) {
      std::cerr << "seed " << seed << " has a false mark\n";
      cv::Mat bgr = sim::render::yuyv_to_bgr(frame.yuyv, frame.camera.width(), frame.camera.height());
      for (std::uint32_t i = 0; i < det.landmark_count; ++i) {
        if (det.landmarks[i].kind != LandmarkKind::penalty_mark && det.landmarks[i].kind != LandmarkKind::goal_post) continue;
        if (const auto px = frame.camera.ground_to_pixel(det.landmarks[i].position)) {
          cv::circle(bgr, {static_cast<int>(px->x()), static_cast<int>(px->y())}, 12, {0, 0, 255}, 1);
        }
      }
      cv::imwrite("/tmp/det_mark_" + std::to_string(seed) + ".png", bgr);
    }
  }
  std::cout << "[detection accuracy, " << kFrames << " rendered frames, truth candidates]\n"
            << scores.report() << "mean detection time " << detect_ms / kFrames << " ms (this build)\n";
  EXPECT_GE(scores.line_share_within(2.0), 0.95);
  ASSERT_GT(scores.circles_truth, 10);
  EXPECT_GE(scores.circles_found, scores.circles_truth * 7 / 10);
  EXPECT_LE(test::percentile(scores.circle_error_mm, 1.0), 100.0);
  EXPECT_LE(scores.circles_false, 2);
  ASSERT_GT(scores.robots_truth, 50);
  EXPECT_GE(scores.robots_found, scores.robots_truth * 9 / 10);
  EXPECT_GE(scores.robot_true_detections * 100, scores.robot_detections * 95);
  EXPECT_LE(test::percentile(scores.robot_rel_error, 0.95), 0.10);
  EXPECT_GE(scores.team_correct * 100, scores.team_known * 95);
  ASSERT_GT(scores.balls_truth, 20);
  EXPECT_GE(scores.balls_found, scores.balls_truth * 9 / 10);
  EXPECT_LE(test::percentile(scores.ball_rel_error, 1.0), 0.10);
}

}  // namespace
}  // namespace slat::perception::detection
