// End to end: rendered frame -> preprocessing (colour table, boundary,
// candidates) -> detection, against the renderer's ground truth. Prints the
// numbers and asserts the accuracy targets (where not yet reached,
// what was reached; the detection-only targets are in test_detection.cpp).
// DETDBG=1 (or =all) writes /tmp/det_e2e_<seed>.png and prints why each
// candidate is no robot.
#include "harness.hpp"

#include "slat/core/nao_kinematics.hpp"
#include "slat/core/yuyv.hpp"
#include "slat/perception/preprocessing/preprocessing.hpp"
#include "slat/perception/preprocessing/real_data.hpp"

#include <gtest/gtest.h>

#include <array>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <vector>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <iostream>

#include <Eigen/Core>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include "slat/testing/source_tree.hpp"

namespace slat::perception::detection {
namespace {

/// The frame with candidates (blue) and detected robots (red) next to the
/// class image, and why each candidate is no robot: a look at what was missed.
void debug_image(const test::Frame& frame, const preprocessing::Preprocessor& pre,
                 const preprocessing::PreprocessingOutput& candidates, const Detections& det,
                 const DetectionParams& params, const std::string& path) {
  cv::Mat bgr = core::yuyv_to_bgr(frame.yuyv, frame.camera.width(), frame.camera.height());
  const auto& classes = pre.classes();
  cv::Mat cls(classes.height, classes.width * 2, CV_8UC3);
  const cv::Vec3b colours[4] = {{80, 80, 200}, {0, 160, 0}, {255, 255, 255}, {0, 0, 0}};
  for (int v = 0; v < classes.height; ++v) {
    for (int u = 0; u < classes.width * 2; ++u) cls.at<cv::Vec3b>(v, u) = colours[static_cast<int>(classes.at(u / 2, v))];
  }
  for (cv::Mat* m : {&bgr, &cls}) {
    for (std::size_t i = 1; i < candidates.boundary.count; ++i) {
      const auto& a = candidates.boundary.points[i - 1];
      const auto& b = candidates.boundary.points[i];
      cv::line(*m, {static_cast<int>(a.u), static_cast<int>(a.v)}, {static_cast<int>(b.u), static_cast<int>(b.v)},
               {0, 255, 255}, 1);
    }
    for (std::uint32_t i = 0; i < candidates.objects.count; ++i) {
      const auto& c = candidates.objects.candidates[i];
      cv::rectangle(*m, {c.u0, c.v0}, {c.u1, c.v1}, {255, 0, 0}, 1);
      cv::putText(*m, std::to_string(i), {c.u0 + 2, c.v0 + 12}, cv::FONT_HERSHEY_SIMPLEX, 0.4, {255, 0, 0});
    }
    for (std::uint32_t i = 0; i < det.robot_count; ++i) {
      const auto& r = det.robots[i];
      cv::rectangle(*m, {r.u0, r.v0}, {r.u1, r.v1}, {0, 0, 255}, 2);
    }
  }
  for (std::uint32_t i = 0; i < candidates.objects.count; ++i) {
    const auto& c = candidates.objects.candidates[i];
    std::fprintf(stderr, "  candidate %u box %d %d %d %d cuts %d white %.2f black %.2f: %s\n", i, c.u0, c.v0, c.u1,
                 c.v1, c.cuts_boundary, static_cast<double>(c.white_share), static_cast<double>(c.black_share),
                 std::string(robot_rejection(c, frame.camera, frame.view(), det, params)).c_str());
  }
  cv::Mat both;
  cv::hconcat(bgr, cls, both);
  cv::imwrite(path, both);
}

TEST(DetectionEndToEnd, PreprocessingCandidatesOnRenderedFrames) {
  const auto config = slat::test::config_dir();
  // Detection finds the feet in the image itself and adds its own foot
  // offset; the candidates' ground points carry none.
  const auto params = DetectionParams::load(config);
  preprocessing::Preprocessor pre = preprocessing::Preprocessor::load(config);
  test::Scores scores;
  // DETFRAMES=N: more frames, for a closer look (the numbers in the
  // comments below are of the default 100 and of 500).
  const char* frames_env = std::getenv("DETFRAMES");
  const std::uint32_t kFrames = frames_env ? static_cast<std::uint32_t>(std::stoul(frames_env)) : 100;
  for (std::uint32_t seed = 1; seed <= kFrames; ++seed) {
    const test::Frame frame = test::random_frame(seed);
    preprocessing::PreprocessingOutput candidates;
    pre.run({frame.yuyv, frame.camera.width(), frame.camera.height()}, frame.camera, candidates);
    Detections det;
    detect(candidates.lines, candidates.objects, candidates.boundary, frame.camera, frame.view(), params, det);
    const int missed_before = scores.robots_truth - scores.robots_found;
    scores.add(frame, det);
    if (std::getenv("DETDBG")) std::fprintf(stderr, "seed %u\n", seed);
    // DETDBG=1: frames with missed robots; DETDBG=all: every frame.
    const char* debug = std::getenv("DETDBG");
    if (debug && (std::string(debug) == "all" || scores.robots_truth - scores.robots_found > missed_before)) {
      debug_image(frame, pre, candidates, det, params, "/tmp/det_e2e_" + std::to_string(seed) + ".png");
    }
  }
  std::cout << "[detection accuracy end to end, " << kFrames << " rendered frames, preprocessing candidates]\n"
            << scores.report();
  // The targets where the preprocessing's candidates reach them
  // (measured on these 100 frames: lines 93.9% within 2 px, circle error
  // max 4 mm, ball error median 0.68%, p95 2.3%, max 3.8% (0.98, 3.8 and
  // 5.7% before boxes that hold more than the ball were refined by its
  // black patches; 500 frames: 0.67, 1.9 and 13.3%, the maximum a ball cut
  // by the image's top edge beside a robot's legs, against 1.08, 4.9 and
  // 10.6% before the refinement and 0.68, 2.5 and 10.6% before the feet's
  // rows were found in their pixels), robot precision 100% (500: 98.8%)).
  EXPECT_GE(scores.line_share_within(2.0), 0.90);
  ASSERT_GT(scores.circles_truth, 10);
  EXPECT_LE(test::percentile(scores.circle_error_mm, 1.0), 100.0);
  EXPECT_LE(scores.circles_false, 1);
  ASSERT_GT(scores.robots_truth, 50);
  EXPECT_GE(scores.robot_true_detections * 100, scores.robot_detections * 95);
  ASSERT_GT(scores.balls_truth, 15);
  EXPECT_GE(scores.balls_found * 10, scores.balls_truth * 9);
  EXPECT_LE(test::percentile(scores.ball_rel_error, 1.0), 0.10);
  // The robot targets. A detection counts for one robot at most
  // (the nearest pairs first, over every robot in the picture). Recall
  // 90.5% (57/63; 500 frames: 90.0%, 370/411); what is missed: robots
  // half hidden behind nearer ones, feet split off as fragments, robots cut
  // by the image's edge. 95% of the robots are within 6.5% of their
  // distance (500 frames: 6.1%), the median 1.5% (500: 1.4%; 1.9 and 2.0%
  // while the feet were found at the bottom of their cells, 8 rows, see
  // AFarRobotsFeetAreFoundInItsPixelsNotItsCells): a robot standing on a
  // line or the centre circle has its feet above it
  // (ARobotStandingOnALineHasItsFeetAboveIt).
  EXPECT_GE(scores.robots_found * 100, scores.robots_truth * 90);
  EXPECT_LE(test::percentile(scores.robot_rel_error, 0.95), 0.10);
}

TEST(DetectionEndToEnd, ARobotBehindAnotherIsARobotOfItsOwn) {
  // One region of the image holds both (the nearer one's legs overlap the
  // other's), but they stand on the carpet at different rows.
  const std::vector<sim::render::RenderRobot> robots = {{core::RobotPose(1300, 100, 2.5), 1, 1, true},
                                                        {core::RobotPose(2100, -150, 3.0), 2, 2, true}};
  sim::render::RenderScene scene;
  scene.robots = robots;
  const test::Frame frame = test::render_frame(core::RobotPose(0, 0, 0), true, 0.0, 0.3, scene);
  const auto config = slat::test::config_dir();
  const auto params = DetectionParams::load(config);
  preprocessing::Preprocessor pre = preprocessing::Preprocessor::load(config);
  preprocessing::PreprocessingOutput candidates;
  pre.run({frame.yuyv, frame.camera.width(), frame.camera.height()}, frame.camera, candidates);
  Detections det;
  detect(candidates.lines, candidates.objects, candidates.boundary, frame.camera, frame.view(), params, det);
  if (std::getenv("DETDBG")) debug_image(frame, pre, candidates, det, params, "/tmp/det_e2e_behind.png");
  ASSERT_EQ(det.robot_count, 2u);
  for (const auto& robot : robots) {
    const Eigen::Vector2d truth = frame.to_robot(core::Point2<core::FieldFrame>(robot.pose.translation())).vec();
    double nearest = 1e9;
    for (std::uint32_t i = 0; i < det.robot_count; ++i) {
      nearest = std::min(nearest, (det.robots[i].position.vec() - truth).norm());
    }
    EXPECT_LT(nearest, 0.1 * truth.norm()) << "robot at " << truth.transpose();
  }
}

TEST(DetectionEndToEnd, ARobotStandingOnALineHasItsFeetAboveIt) {
  // Rendered frames of the end-to-end set where a robot stands on a field
  // line or the centre circle: its region reaches down through the marking
  // (the colour table calls both white), 11-13 % of the distance too near
  // before the feet were looked for above the markings detection found.
  struct Case {
    std::uint32_t seed;
    Eigen::Vector2d truth;  // robot-relative ground point of the robot (mm)
  };
  const std::array<Case, 3> cases{Case{11, {3000, -418}}, Case{41, {1927, -771}}, Case{95, {2101, -224}}};
  const auto config = slat::test::config_dir();
  const auto params = DetectionParams::load(config);
  preprocessing::Preprocessor pre = preprocessing::Preprocessor::load(config);
  for (const auto& c : cases) {
    const test::Frame frame = test::random_frame(c.seed);
    double truth_error = 1e9;
    for (const auto& r : frame.truth.robots) {
      truth_error = std::min(truth_error, (frame.to_robot(r.ground_point).vec() - c.truth).norm());
    }
    ASSERT_LT(truth_error, 5.0) << "seed " << c.seed << ": the renderer's scene changed";
    preprocessing::PreprocessingOutput candidates;
    pre.run({frame.yuyv, frame.camera.width(), frame.camera.height()}, frame.camera, candidates);
    Detections det;
    detect(candidates.lines, candidates.objects, candidates.boundary, frame.camera, frame.view(), params, det);
    double nearest = 1e9;
    for (std::uint32_t i = 0; i < det.robot_count; ++i) {
      nearest = std::min(nearest, (det.robots[i].position.vec() - c.truth).norm());
    }
    EXPECT_LT(nearest, 0.1 * c.truth.norm()) << "seed " << c.seed;
  }
}

TEST(DetectionEndToEnd, AFarRobotsFeetAreFoundInItsPixelsNotItsCells) {
  // The keeper's view down the field: a robot 4-7 m away. The candidate's
  // foot row was the last row of its lowest 8-row cell, which is up to
  // 300 mm of range at 6 m (4000: 207 mm short, 6500: 525 mm, 7500: 505 mm;
  // the default game's detections 6-8 m away were 200-430 mm short).
  const auto config = slat::test::config_dir();
  const auto params = DetectionParams::load(config);
  preprocessing::Preprocessor pre = preprocessing::Preprocessor::load(config);
  const core::RobotPose keeper(-4200.0, 0.0, 0.0);
  for (const double ahead : {4000.0, 5000.0, 6000.0, 6500.0, 7000.0}) {
    for (const double facing : {0.0, core::kPi}) {
      const std::vector<sim::render::RenderRobot> robots = {{core::RobotPose(keeper.x() + ahead, 1200.0, facing), 2, 2, true}};
      sim::render::RenderScene scene;
      scene.robots = robots;
      const test::Frame frame = test::render_frame(keeper, true, 0.0, 0.2, scene);
      preprocessing::PreprocessingOutput candidates;
      pre.run(frame.view(), frame.camera, candidates);
      Detections det;
      detect(candidates.lines, candidates.objects, candidates.boundary, frame.camera, frame.view(), params, det);
      const auto truth = frame.to_robot(core::Point2<core::FieldFrame>(robots[0].pose.translation()));
      ASSERT_EQ(det.robot_count, 1u) << ahead << " mm ahead, facing " << facing;
      const double range = det.robots[0].position.vec().norm();
      EXPECT_LT(std::abs(range - truth.norm()), 0.02 * truth.norm())
          << ahead << " mm ahead, facing " << facing << ": " << range << " mm, truth " << truth.norm() << " mm";
    }
  }
}

TEST(DetectionEndToEnd, ARobotBehindABallIsNotPlacedAtTheBallsBottom) {
  // Figure 5.1(b) at 9 s: the opponent walks past the ball on the centre
  // mark, which hides its feet. Looking down through the ball for the carpet
  // placed the feet at the ball's bottom: 2335 mm for a truth of 2680 (13 %).
  const auto config = slat::test::config_dir();
  const auto params = DetectionParams::load(config);
  preprocessing::Preprocessor pre = preprocessing::Preprocessor::load(config);
  const std::vector<sim::render::RenderRobot> robots = {{core::RobotPose(500.0, 86.0, -core::kPi / 2), 2, 1, true}};
  sim::render::RenderScene scene;
  scene.robots = robots;
  scene.ball = core::Point2<core::FieldFrame>(0.0, 0.0);
  const test::Frame frame = test::render_frame(core::RobotPose(-2161.0, -246.0, 0.085), true, 0.0, 0.2094, scene);
  preprocessing::PreprocessingOutput candidates;
  pre.run(frame.view(), frame.camera, candidates);
  Detections det;
  detect(candidates.lines, candidates.objects, candidates.boundary, frame.camera, frame.view(), params, det);
  const auto truth = frame.to_robot(core::Point2<core::FieldFrame>(robots[0].pose.translation()));
  ASSERT_EQ(det.robot_count, 1u);
  const double range = det.robots[0].position.vec().norm();
  EXPECT_LT(std::abs(range - truth.norm()), 0.05 * truth.norm()) << range << " mm, truth " << truth.norm() << " mm";
  EXPECT_TRUE(det.ball.valid);
}

/// The five real NAO v6 images (nao-v6-field-poses, read from
/// SLAT_REAL_DATA): the dataset's README says every upper camera sees the
/// centre circle. (That at least 80% of their line candidates lie on white
/// line pixels is Real.LineCandidatesLieOnWhiteLinePixels... in
/// tests/perception/preprocessing; slat-perception-debug --real N draws
/// boundary, candidates and detections.) The robot-relative distance to its
/// centre does not depend on the heading (which the README gives only
/// roughly), so it is checked against the distance of the motion capture's
/// position from the field's centre. The cameras are the dataset robot's,
/// calibrated (config/real_data.yaml; PerceptionTools.CalibratedPitch...
/// checks the calibration on each pose fitted to the other four).
/// The upper image of each real pose, preprocessed and detected with the
/// shipped config and the real robot's camera calibration.
struct RealView {
  int pose = 0;
  core::CameraModel camera;
  double circle_distance_expected_mm = 0.0;  // from the motion capture
  preprocessing::PreprocessingOutput candidates;
  Detections detections;
};

std::vector<RealView> real_upper_views(const std::filesystem::path& dir) {
  const auto config = slat::test::config_dir();
  const core::CameraConfig cameras = preprocessing::real_camera_config(config);
  const auto params = DetectionParams::load(config);
  preprocessing::Preprocessor pre = preprocessing::Preprocessor::load(config);
  std::vector<RealView> views;
  for (int n = 1; n <= 5; ++n) {
    const auto pose_dir = dir / ("pose" + std::to_string(n));
    const cv::Mat bgr = cv::imread((pose_dir / "imagetop.jpg").string(), cv::IMREAD_COLOR);
    if (bgr.empty()) throw std::runtime_error("cannot read " + (pose_dir / "imagetop.jpg").string());
    const auto record = preprocessing::read_real_record(pose_dir / "record.csv");
    const auto camera = preprocessing::real_camera(cameras, core::CameraId::upper, record, bgr.cols, bgr.rows);
    std::vector<std::uint8_t> yuyv(core::yuyv_size(bgr.cols, bgr.rows));
    core::bgr_to_yuyv(bgr, yuyv);
    RealView view;
    view.pose = n;
    view.camera = camera;
    view.circle_distance_expected_mm = preprocessing::read_real_position(pose_dir / "optitrack.csv").vec().norm();
    pre.run({yuyv, bgr.cols, bgr.rows}, camera, view.candidates);
    detect(view.candidates.lines, view.candidates.objects, view.candidates.boundary, camera, {yuyv, bgr.cols, bgr.rows}, params, view.detections);
    views.push_back(std::move(view));
  }
  return views;
}

std::optional<std::filesystem::path> real_dir() {
  return preprocessing::real_data_dir(std::filesystem::path(SLAT_SOURCE_DIR) / "../shared/datasets/nao-v6-field-poses");
}

TEST(DetectionReal, CentreCircleWhereTheDatasetSaysItIsVisible) {
  const auto dir = real_dir();
  if (!dir) GTEST_SKIP() << "real NAO v6 images not found (set SLAT_REAL_DATA to nao-v6-field-poses)";
  int found = 0;
  for (const RealView& view : real_upper_views(*dir)) {
    const Detections& det = view.detections;
    const double expected = view.circle_distance_expected_mm;
    double best = -1.0;
    for (std::uint32_t i = 0; i < det.landmark_count; ++i) {
      if (det.landmarks[i].kind != LandmarkKind::centre_circle) continue;
      const double d = det.landmarks[i].position.norm();
      if (best < 0.0 || std::abs(d - expected) < std::abs(best - expected)) best = d;
    }
    // Measured: every pose within 1.4-4.5 % of the expected distance.
    const bool here = best > 0.0 && std::abs(best - expected) <= 0.1 * expected;
    found += here ? 1 : 0;
    std::printf("[ real     ] pose%d upper: %u line candidates, %u lines; centre circle %s at %.0f mm (expected %.0f mm)\n",
                view.pose, view.candidates.lines.count, det.line_count,
                best > 0.0 ? (here ? "found" : "found but off") : "not found", best, expected);
  }
  EXPECT_EQ(found, 5);
}

/// Balls on the carpet of each real image: their centres, read off the
/// images by hand (px, upper camera).
const std::array<std::vector<Eigen::Vector2d>, 5> kRealBalls{{
    {{174, 313}, {268, 259}, {501, 248}, {123, 237}},
    {{206, 382}, {345, 382}},
    {{349, 344}, {428, 353}, {250, 324}},
    {{351, 239}, {433, 222}, {578, 237}, {28, 305}},
    {{276, 369}, {275, 259}, {503, 343}, {372, 250}},
}};

TEST(DetectionReal, ABallIsFoundInEachImageAndItIsOneOfTheBallsThere) {
  // Each image has balls on the carpet, in sunlight and shade: their white
  // is warm and grey to this camera and their patches grey in sunlight, so
  // the colour table calls the ball "other" (no ball was found in any
  // image before the ball's look was tested against its own brightness).
  const auto& balls = kRealBalls;
  const auto dir = real_dir();
  if (!dir) GTEST_SKIP() << "real NAO v6 images not found (set SLAT_REAL_DATA to nao-v6-field-poses)";
  for (const RealView& view : real_upper_views(*dir)) {
    const DetectedBall& ball = view.detections.ball;
    ASSERT_TRUE(ball.valid) << "pose " << view.pose << ": no ball";
    const Eigen::Vector2d pixel(ball.pixel.u, ball.pixel.v);
    double nearest = 1e9;
    for (const auto& b : balls[static_cast<std::size_t>(view.pose - 1)]) nearest = std::min(nearest, (pixel - b).norm());
    std::printf("[ real     ] pose%d upper: ball at (%.0f, %.0f) px, %.0f mm away, %.1f px from a ball's centre\n", view.pose,
                pixel.x(), pixel.y(), ball.position.norm(), nearest);
    // Measured 3.5-6.9 px: the box of a ball that fits a ball's size gives the
    // centre, and a ball's shadow holds it a few px low.
    EXPECT_LE(nearest, 10.0) << "pose " << view.pose;
  }
}

/// The goal posts of each real image: the column of each post's foot, read
/// off the images by hand (px, upper camera). The README's table says
/// which posts each camera sees; these are they.
const std::array<std::vector<double>, 5> kRealPostColumns{{
    {604},
    {275, 410},
    {18, 178},
    {594},
    {56, 218},
}};

TEST(DetectionReal, GoalPostsAtTheCarpetsEdgeAreFoundAndNothingElseIsAPost) {
  // The hall's goals stand at the carpet's far edge, so no post cuts the
  // field boundary and no candidate held one: none was found before the
  // edge was searched. They stand in shade (Y 125-200) against curtains,
  // shelves, a white wall and sunlit windows, which the narrowness of
  // their white column tells apart; pose 2's white sign on the carpet's
  // edge was a post while the column could be as wide as a post's run.
  const auto dir = real_dir();
  if (!dir) GTEST_SKIP() << "real NAO v6 images not found (set SLAT_REAL_DATA to nao-v6-field-poses)";
  int found = 0, posts = 0, false_posts = 0;
  for (const RealView& view : real_upper_views(*dir)) {
    const auto& columns = kRealPostColumns[static_cast<std::size_t>(view.pose - 1)];
    posts += static_cast<int>(columns.size());
    std::vector<char> seen(columns.size(), 0);
    for (std::uint32_t i = 0; i < view.detections.landmark_count; ++i) {
      const DetectedLandmark& l = view.detections.landmarks[i];
      if (l.kind != LandmarkKind::goal_post) continue;
      const auto pixel = view.camera.ground_to_pixel(l.position);
      ASSERT_TRUE(pixel.has_value());
      std::size_t nearest = 0;
      for (std::size_t k = 1; k < columns.size(); ++k) {
        if (std::abs(columns[k] - pixel->x()) < std::abs(columns[nearest] - pixel->x())) nearest = k;
      }
      const double off = std::abs(columns[nearest] - pixel->x());
      std::printf("[ real     ] pose%d upper: post at %.0f mm, column %.0f px, %.1f px from a post's foot\n", view.pose,
                  l.position.norm(), pixel->x(), off);
      // Measured: at most 4 px.
      if (off > 8.0 || seen[nearest]) {  // not at a post, or a post's second
        ++false_posts;
      } else {
        seen[nearest] = 1;
      }
    }
    found += static_cast<int>(std::count(seen.begin(), seen.end(), 1));
  }
  std::printf("[ real     ] %d of %d goal posts found, %d false\n", found, posts, false_posts);
  // Measured 7 of 8: pose 3's left goal's near post, at the image's left
  // edge and in shade, is not.
  EXPECT_GE(found, 7);
  EXPECT_EQ(false_posts, 0);
}

TEST(DetectionReal, NoBallIsTakenForAPenaltyMark) {
  // A far ball's white fills a mark's flat box: in image 1 one at 2.9 m
  // passed (its patches 2.3 % of the ring, the carpet's shadows counted as
  // black), in image 3 one at 3.5 m whose patches are grey in sunlight.
  const auto dir = real_dir();
  if (!dir) GTEST_SKIP() << "real NAO v6 images not found (set SLAT_REAL_DATA to nao-v6-field-poses)";
  for (const RealView& view : real_upper_views(*dir)) {
    const Detections& det = view.detections;
    for (std::uint32_t i = 0; i < det.landmark_count; ++i) {
      if (det.landmarks[i].kind != LandmarkKind::penalty_mark) continue;
      const auto pixel = view.camera.ground_to_pixel(det.landmarks[i].position);
      ASSERT_TRUE(pixel) << "pose " << view.pose;
      for (const auto& ball : kRealBalls[static_cast<std::size_t>(view.pose - 1)]) {
        EXPECT_GT((*pixel - ball).norm(), 20.0) << "pose " << view.pose << ": a penalty mark at the ball at (" << ball.x()
                                                << ", " << ball.y() << ") px";
      }
    }
  }
}

TEST(DetectionEndToEnd, ABallBesideAPostAtTheCarpetsEdgeIsPlacedByItsBlackPatches) {
  // The default game's striker on the goal line beside the post, the ball
  // 3.2 m away near the carpet's edge: its region joins the post's edge,
  // the boundary cuts its top off and a line joins its bottom, so that the
  // box's centre lay 8 px low (2919 mm measured, 8.7 % short). The ball's
  // black patches place it within 1 % (3169 mm).
  const auto config = slat::test::config_dir();
  const auto params = DetectionParams::load(config);
  preprocessing::Preprocessor pre = preprocessing::Preprocessor::load(config);
  const core::RobotPose pose(4623.0, -107.0, -1.606);
  const core::Point2<core::FieldFrame> ball(3896.0, -3219.0);
  sim::render::RenderScene scene;
  scene.ball = ball;
  const test::Frame frame = test::render_frame(pose, true, -0.19, 0.2, scene);
  preprocessing::PreprocessingOutput candidates;
  pre.run(frame.view(), frame.camera, candidates);
  Detections det;
  detect(candidates.lines, candidates.objects, candidates.boundary, frame.camera, frame.view(), params, det);
  ASSERT_TRUE(det.ball.valid);
  const auto truth = frame.to_robot(ball);
  const double error = core::distance(core::Point2<core::RobotFrame>(det.ball.position.x, det.ball.position.y), truth);
  EXPECT_LT(error, 0.03 * truth.norm()) << "range " << std::hypot(det.ball.position.x, det.ball.position.y)
                                        << " mm, truth " << truth.norm() << " mm";
}

TEST(DetectionEndToEnd, GoalPostsSeenFromTheFieldAreWhereThePostsAreAndNothingElseIsAPost) {
  // Views of the opponent goal from the field, head on and oblique, 2-3.5 m
  // away: every post in view is found within 5 % of its distance, and no
  // post is reported where the field has none. A sunlit post is white from
  // its foot to the boundary; before white rising above the boundary seeded
  // a region, 1 of these 12 posts became a candidate. A post's checks (it
  // stands on the carpet and ends at the goal's height: real image 4's
  // window frames are what they are for) keep real posts.
  const auto config = slat::test::config_dir();
  const auto params = DetectionParams::load(config);
  EXPECT_DOUBLE_EQ(params.goal_post.goal_height_mm, core::FieldModel::load(config).dimensions().goal_height);
  preprocessing::Preprocessor pre = preprocessing::Preprocessor::load(config);
  const auto field = core::FieldModel::load(config);
  struct View {
    core::RobotPose pose;
    double head_pitch;
  };
  const std::vector<View> views{{{2500.0, 0.0, 0.0}, 0.0},     {{1500.0, 0.0, 0.0}, -0.05},
                                {{2800.0, 1500.0, -0.5}, 0.0}, {{2800.0, -1500.0, 0.5}, 0.0},
                                {{3000.0, 2200.0, -1.0}, 0.0}, {{2000.0, -800.0, 0.3}, -0.05}};
  int found = 0, in_view = 0, false_posts = 0;
  for (const auto& v : views) {
    const test::Frame frame = test::render_frame(v.pose, true, 0.0, v.head_pitch, {});
    preprocessing::PreprocessingOutput candidates;
    pre.run(frame.view(), frame.camera, candidates);
    Detections det;
    detect(candidates.lines, candidates.objects, candidates.boundary, frame.camera, frame.view(), params, det);
    std::vector<Eigen::Vector2d> posts;
    for (std::uint32_t i = 0; i < det.landmark_count; ++i) {
      if (det.landmarks[i].kind == LandmarkKind::goal_post) posts.push_back(det.landmarks[i].position.vec());
    }
    for (const auto& p : posts) {
      double nearest = 1e9;
      for (const auto& post : field.goal_posts()) nearest = std::min(nearest, (frame.to_robot(post.position).vec() - p).norm());
      false_posts += nearest > 0.05 * p.norm() + 100.0 ? 1 : 0;
    }
    for (const auto& post : field.goal_posts()) {
      const auto truth = frame.to_robot(post.position).vec();
      const auto px = frame.camera.ground_to_pixel(frame.to_robot(post.position));
      if (truth.x() <= 0.0 || truth.norm() > params.goal_post.max_range_mm || !px || px->x() < 10 ||
          px->x() > frame.view().width - 10 || px->y() < 0 || px->y() >= frame.view().height) {
        continue;
      }
      ++in_view;
      const bool hit = std::any_of(posts.begin(), posts.end(), [&](const Eigen::Vector2d& p) {
        return (p - truth).norm() < 0.05 * truth.norm();
      });
      found += hit ? 1 : 0;
      if (!hit) std::printf("post at %.0f mm not found from (%.0f, %.0f, %.2f)\n", truth.norm(), v.pose.x(), v.pose.y(), v.pose.theta());
    }
  }
  std::printf("[ posts    ] %d of %d posts in view found, %d false\n", found, in_view, false_posts);
  EXPECT_GE(in_view, 8);
  EXPECT_EQ(found, in_view);
  EXPECT_EQ(false_posts, 0);
}

TEST(DetectionEndToEnd, PenaltyMarksInViewAreFoundAndLinePiecesAreNot) {
  // Views of the opponent penalty mark from 1-2.5 m, head on and oblique:
  // each is found within 5 % + 50 mm of its distance (4 of 6 while the
  // mark test looked around its cluster's first point, an arm's end). On
  // 500 random rendered frames 28 of 29 marks were false at
  // max_ring_white_share 0.12: pieces of lines and of the circle's arc
  // beside a robot that hid the rest. The ring around a true cross is
  // carpet alone: at 0.06, 12 of 12 are true.
  const auto config = slat::test::config_dir();
  const auto params = DetectionParams::load(config);
  preprocessing::Preprocessor pre = preprocessing::Preprocessor::load(config);
  const auto field = core::FieldModel::load(config);
  const core::Point2<core::FieldFrame> mark(field.dimensions().length / 2.0 - field.dimensions().penalty_mark_distance, 0.0);
  const std::vector<core::RobotPose> poses{{2200.0, 0.0, 0.0},    {1500.0, 300.0, 0.0},   {800.0, -500.0, 0.1},
                                           {2000.0, 1200.0, -0.6}, {2300.0, -900.0, 0.6}, {1200.0, 1500.0, -0.5},
                                           {1800.0, -300.0, 0.2}};
  int found = 0, in_view = 0, false_marks = 0, doubled = 0;
  for (const auto& pose : poses) {
    const test::Frame frame = test::render_frame(pose, true, 0.0, 0.35, {});
    const auto truth = frame.to_robot(mark).vec();
    const auto px = frame.camera.ground_to_pixel(frame.to_robot(mark));
    if (!px || px->x() < 20 || px->x() > frame.view().width - 20 || px->y() < 20 || px->y() > frame.view().height - 20) {
      std::printf("mark not in view from (%.0f, %.0f, %.2f)\n", pose.x(), pose.y(), pose.theta());
      continue;
    }
    ++in_view;
    preprocessing::PreprocessingOutput candidates;
    pre.run(frame.view(), frame.camera, candidates);
    Detections det;
    detect(candidates.lines, candidates.objects, candidates.boundary, frame.camera, frame.view(), params, det);
    int hits = 0;
    for (std::uint32_t i = 0; i < det.landmark_count; ++i) {
      const auto& l = det.landmarks[i];
      if (l.kind != LandmarkKind::penalty_mark) continue;
      const bool on_it = (l.position.vec() - truth).norm() < 0.05 * truth.norm() + 50.0;
      hits += on_it ? 1 : 0;
      false_marks += on_it ? 0 : 1;
    }
    const bool hit = hits > 0;
    found += hit ? 1 : 0;
    doubled += hits > 1 ? 1 : 0;
    if (!hit) std::printf("mark at %.0f mm not found from (%.0f, %.0f, %.2f)\n", truth.norm(), pose.x(), pose.y(), pose.theta());
  }
  std::printf("[ marks    ] %d of %d penalty marks in view found, %d false, %d twice\n", found, in_view, false_marks,
              doubled);
  EXPECT_GE(in_view, 6);
  EXPECT_EQ(found, in_view);
  EXPECT_EQ(false_marks, 0);
  EXPECT_EQ(doubled, 0);
}

}  // namespace
}  // namespace slat::perception::detection

