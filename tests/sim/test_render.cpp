// The synthetic camera against the camera model perception uses: field
// points land where core::CameraModel says, objects sit in their ground-truth
// boxes, and the ground truth agrees with projection.
#include "slat/core/camera.hpp"
#include "slat/core/field.hpp"
#include "slat/core/nao_kinematics.hpp"
#include "slat/sim/render/renderer.hpp"
#include "slat/sim/render/yuyv.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>
#include "slat/testing/source_tree.hpp"

namespace slat::sim::render {
namespace {

using core::FieldFrame;
using P2 = core::Point2<FieldFrame>;

const core::FieldModel& field() {
  static const core::FieldModel f = core::FieldModel::load(slat::test::config_dir());
  return f;
}

Renderer& renderer() {
  static Renderer r(field());
  return r;
}

struct Shot {
  core::RobotPose pose;
  core::CameraModel camera;  // perception's model, robot frame
  CameraView view;
  std::vector<std::uint8_t> yuyv;
  Visibility truth;

  int width() const { return camera.width(); }
  int height() const { return camera.height(); }
  Yuv at(int u, int v) const { return yuyv_at(yuyv, width(), u, v); }

  /// Where perception's camera model puts a field point.
  std::optional<Eigen::Vector2d> pixel_of(const core::Point3<FieldFrame>& p) const {
    const core::Point3<core::RobotFrame> r = core::lift(pose).inverse() * p;
    const auto px = camera.project(r);
    if (!px || !camera.intrinsics().contains(*px)) return std::nullopt;
    return px;
  }
  /// The ground point perception's model sees at a pixel, in the field.
  std::optional<P2> ground_at(int u, int v) const {
    const auto g = camera.pixel_to_ground(u, v);
    if (!g) return std::nullopt;
    return pose * *g;
  }
};

Shot shoot(const core::RobotPose& pose, core::CameraId id, double yaw, double pitch,
           std::span<const RenderRobot> robots = {}, std::optional<P2> ball = std::nullopt,
           std::uint64_t frame = 1) {
  const core::CameraConfig config = core::CameraConfig::nao_v6();
  const core::CameraModel camera = core::camera_model(config, id, config.upright(), yaw, pitch);
  Shot s{pose, camera, CameraView::of_robot(pose, camera), {}, {}};
  s.yuyv.resize(yuyv_size(camera.width(), camera.height()));
  RenderScene scene;
  scene.robots = robots;
  scene.ball = ball;
  scene.frame_number = frame;
  renderer().render(scene, s.view, s.yuyv, &s.truth);
  return s;
}

bool is_white(const Yuv& p) {
  return p.y > 170 && std::abs(p.u - 128) < 16 && std::abs(p.v - 128) < 16;
}
bool is_green(const Yuv& p) { return p.u < 122 && p.v < 124 && p.y > 30; }

/// Some pixel within `radius` of (u, v) satisfies pred.
template <class Pred>
bool near(const Shot& s, const Eigen::Vector2d& px, int radius, Pred pred) {
  const int u0 = static_cast<int>(std::lround(px.x()));
  const int v0 = static_cast<int>(std::lround(px.y()));
  for (int dv = -radius; dv <= radius; ++dv) {
    for (int du = -radius; du <= radius; ++du) {
      const int u = u0 + du, v = v0 + dv;
      if (u < 0 || v < 0 || u >= s.width() || v >= s.height()) continue;
      if (pred(s.at(u, v))) return true;
    }
  }
  return false;
}

double distance_to_post(const P2& p) {
  double d = 1e18;
  for (const auto& post : field().goal_posts()) d = std::min(d, core::distance(p, post.position));
  return d;
}

/// Whether a goal (posts, bar, net) may stand between the camera and p.
bool behind_goal(const Shot& s, const P2& p) {
  const P2 cam = core::flatten(s.view.camera_in_field.position());
  for (const auto& post : field().goal_posts()) {
    const double dp = core::distance(cam, post.position);
    if (core::distance(p, post.position) < 700.0) return true;
    if (dp > core::distance(cam, p)) continue;
    const double bearing = std::abs(core::angle_difference((p - cam).norm() > 0 ? std::atan2(p.y - cam.y, p.x - cam.x) : 0.0,
                                                           std::atan2(post.position.y - cam.y, post.position.x - cam.x)));
    if (bearing < std::atan2(900.0, dp)) return true;
  }
  return false;
}

struct Sample {
  P2 p;
  Eigen::Vector2d normal;  // across the line
};

std::vector<Sample> line_samples(double step) {
  std::vector<Sample> out;
  for (const auto& l : field().lines()) {
    const Eigen::Vector2d d = l.segment.direction();
    const int n = static_cast<int>(l.segment.length() / step);
    for (int i = 0; i <= n; ++i) {
      out.push_back({l.segment.a + (i * step) * d, Eigen::Vector2d(-d.y(), d.x())});
    }
  }
  const auto& c = field().centre_circle();
  const int n = static_cast<int>(2 * core::kPi * c.radius / step);
  for (int i = 0; i < n; ++i) {
    const double a = 2 * core::kPi * i / n;
    const Eigen::Vector2d r(std::cos(a), std::sin(a));
    out.push_back({c.centre + c.radius * r, r});
  }
  return out;
}

struct View {
  core::RobotPose pose;
  core::CameraId id;
  double yaw, pitch;
};

const std::vector<View>& views() {
  static const std::vector<View> v = {
      {core::RobotPose(-3000.0, -1200.0, 0.4), core::CameraId::upper, 0.0, 0.25},
      {core::RobotPose(1300.0, 1220.0, core::deg_to_rad(-135.0)), core::CameraId::upper, 0.05, 0.13},
      {core::RobotPose(2790.0, 0.0, core::kPi), core::CameraId::upper, -0.6, 0.35},
      {core::RobotPose(3600.0, 2400.0, -0.6), core::CameraId::upper, 0.3, 0.45},
      {core::RobotPose(-300.0, 750.0, 0.0), core::CameraId::lower, 0.0, 0.1},
      {core::RobotPose(-3600.0, 1800.0, 0.4), core::CameraId::lower, 0.0, 0.1},
  };
  return v;
}

// --- geometry ---------------------------------------------------------------

TEST(Render, FieldLinePointsLandOnWhitePixels) {
  const auto samples = line_samples(40.0);
  for (const auto& view : views()) {
    const Shot s = shoot(view.pose, view.id, view.yaw, view.pitch);
    int checked = 0, white = 0;
    std::string misses;
    for (const auto& sample : samples) {
      if (distance_to_post(sample.p) < 250.0) continue;  // posts stand on the goal line
      const auto px = s.pixel_of(core::lift(sample.p));
      if (!px || px->x() < 2 || px->y() < 2 || px->x() > s.width() - 3 || px->y() > s.height() - 3) {
        continue;
      }
      // Only where the line is at least 2 px wide in the image: its edges'
      // distance across the line's image.
      const auto a = s.pixel_of(core::lift(sample.p + 25.0 * sample.normal));
      const auto b = s.pixel_of(core::lift(sample.p - 25.0 * sample.normal));
      const Eigen::Vector2d along_field(-sample.normal.y(), sample.normal.x());
      const auto c = s.pixel_of(core::lift(sample.p + 10.0 * along_field));
      if (!a || !b || !c) continue;
      const Eigen::Vector2d t = (*c - *px).normalized();
      const Eigen::Vector2d ab = *a - *b;
      if (std::abs(ab.x() * t.y() - ab.y() * t.x()) < 2.0) continue;
      ++checked;
      if (near(s, *px, 1, is_white)) {
        ++white;
      } else if (misses.size() < 300) {
        misses += " (" + std::to_string(sample.p.x) + "," + std::to_string(sample.p.y) + ")";
      }
    }
    EXPECT_GT(checked, 15) << "view at " << view.pose.x() << "," << view.pose.y();
    // Sensor noise may push the odd pixel out of the white class; geometry
    // errors would miss whole stretches.
    EXPECT_GE(white, checked * 99 / 100)
        << "view at " << view.pose.x() << "," << view.pose.y() << ": " << white << "/" << checked
        << " misses" << misses;
  }
}

TEST(Render, CarpetAwayFromLinesIsGreen) {
  for (const auto& view : views()) {
    const Shot s = shoot(view.pose, view.id, view.yaw, view.pitch);
    int checked = 0, green = 0;
    for (int v = 0; v < s.height(); v += 7) {
      for (int u = 0; u < s.width(); u += 7) {
        const auto g = s.ground_at(u, v);
        if (!g || !field().carpet_area().contains(*g)) continue;
        // Far enough from a line that even a far pixel's footprint misses it.
        const double dist = core::distance(*g, s.pose.position());
        if (field().distance_to_nearest_line(*g) < 60.0 + dist / 40.0) continue;
        if (behind_goal(s, *g)) continue;
        bool mark = false;
        for (const auto& m : field().penalty_marks()) mark = mark || core::distance(*g, m) < 150.0;
        if (mark || core::distance(*g, field().centre_mark()) < 150.0) continue;
        ++checked;
        if (is_green(s.at(u, v))) ++green;
      }
    }
    EXPECT_GT(checked, 100);
    EXPECT_GE(green, checked * 99 / 100) << green << "/" << checked;
  }
}

TEST(Render, LowerCameraSeesTheGroundInFrontOfTheFeet) {
  // Standing on the halfway line looking along it: the line runs up the
  // middle of the lower image.
  const Shot s = shoot(core::RobotPose(0.0, -2000.0, core::kPi / 2), core::CameraId::lower, 0.0, 0.0);
  const auto centre = s.pixel_of({0.0, -2000.0 + 600.0, 0.0});
  ASSERT_TRUE(centre);
  EXPECT_NEAR(centre->x(), s.camera.intrinsics().cx, 1e-6);
  EXPECT_TRUE(is_white(s.at(static_cast<int>(std::lround(centre->x())),
                            static_cast<int>(std::lround(centre->y())))));
  EXPECT_TRUE(is_green(s.at(static_cast<int>(std::lround(centre->x())) + 40,
                            static_cast<int>(std::lround(centre->y())))));
}

// --- robots -----------------------------------------------------------------

TEST(Render, RobotAppearsInItsGroundTruthBox) {
  const core::RobotPose camera_pose(-3000.0, -1500.0, 0.0);
  const std::vector<RenderRobot> robots = {
      {core::RobotPose(-1600.0, -1650.0, 1.0), 2, 3},
  };
  const Shot s = shoot(camera_pose, core::CameraId::upper, 0.0, 0.2, robots);
  ASSERT_EQ(s.truth.robots.size(), 1u);
  const VisibleRobot& r = s.truth.robots[0];
  EXPECT_EQ(r.team, 2);
  EXPECT_EQ(r.player, 3);
  EXPECT_TRUE(r.ground_point.is_approx(robots[0].pose.position()));
  ASSERT_TRUE(r.ground_pixel);
  EXPECT_TRUE(r.ground_point_in_image);
  const auto expected = s.pixel_of({-1600.0, -1650.0, 0.0});
  ASSERT_TRUE(expected);
  EXPECT_NEAR(r.ground_pixel->x(), expected->x(), 1e-6);
  EXPECT_NEAR(r.ground_pixel->y(), expected->y(), 1e-6);
  EXPECT_GT(r.visible_fraction, 0.97);
  // The box spans the robot's projected extent: 575 mm tall, ~280 wide.
  const auto top = s.pixel_of({-1600.0, -1650.0, 575.0});
  ASSERT_TRUE(top);
  EXPECT_NEAR(r.box.v0, top->y(), 3.0);
  EXPECT_TRUE(r.box.contains(expected->x(), expected->y()));
  const double dist = 1400.0;
  const double f = s.camera.intrinsics().fy;
  EXPECT_NEAR(r.box.v1 - r.box.v0, 575.0 * f / dist, 0.2 * 575.0 * f / dist);
  // Inside: mostly robot (non-green) pixels.
  int inside = 0, robot_px = 0;
  for (int v = r.box.v0; v <= r.box.v1; ++v) {
    for (int u = r.box.u0; u <= r.box.u1; ++u) {
      ++inside;
      if (!is_green(s.at(u, v))) ++robot_px;
    }
  }
  EXPECT_GT(robot_px, inside / 2);
  // A ring of 12 px around it: carpet (where the carpet is what lies behind).
  int ring = 0, green = 0;
  for (int v = r.box.v0 - 12; v <= r.box.v1 + 12; ++v) {
    for (int u = r.box.u0 - 12; u <= r.box.u1 + 12; ++u) {
      if (r.box.contains(u, v) || u < 0 || v < 0 || u >= s.width() || v >= s.height()) continue;
      if (u >= r.box.u0 - 1 && u <= r.box.u1 + 1 && v >= r.box.v0 - 1 && v <= r.box.v1 + 1) continue;
      const auto g = s.ground_at(u, v);
      if (!g || !field().field_area().contains(*g) || field().distance_to_nearest_line(*g) < 100.0) {
        continue;
      }
      ++ring;
      if (is_green(s.at(u, v))) ++green;
    }
  }
  EXPECT_GT(ring, 200);
  EXPECT_GE(green, ring * 98 / 100) << green << "/" << ring;
  // Its team colour (red, V high) shows on the jersey.
  int red = 0;
  for (int v = r.box.v0; v <= r.box.v1; ++v) {
    for (int u = r.box.u0; u <= r.box.u1; ++u) red += s.at(u, v).v > 180 ? 1 : 0;
  }
  EXPECT_GT(red, 30);
}

TEST(Render, OcclusionByDepth) {
  const core::RobotPose camera_pose(-3000.0, 0.0, 0.0);
  // The far robot straight behind the near one (slightly offset).
  const std::vector<RenderRobot> robots = {
      {core::RobotPose(0.0, 120.0, 0.0), 1, 1},
      {core::RobotPose(-1800.0, 0.0, 0.0), 2, 1},
      {core::RobotPose(-2000.0, 0.0, 0.0), 1, 2, false},  // not drawn
  };
  const Shot s = shoot(camera_pose, core::CameraId::upper, 0.0, 0.2, robots);
  ASSERT_EQ(s.truth.robots.size(), 2u);
  const VisibleRobot* far = nullptr;
  const VisibleRobot* close = nullptr;
  for (const auto& r : s.truth.robots) (r.team == 1 ? far : close) = &r;
  ASSERT_TRUE(far && close);
  EXPECT_GT(close->visible_fraction, 0.97);
  EXPECT_LT(far->visible_fraction, 0.6);
  EXPECT_GT(far->visible_fraction, 0.0);
  // The near robot's pixels are the near robot's: its jersey (red) covers
  // the middle of the image where both robots are.
  const auto chest = s.pixel_of({-1800.0, 0.0, 420.0});
  ASSERT_TRUE(chest);
  EXPECT_GT(s.at(static_cast<int>(chest->x()), static_cast<int>(chest->y())).v, 180);
}

// --- ball -------------------------------------------------------------------

TEST(Render, BallAppearsAtItsGroundTruthPosition) {
  const core::RobotPose camera_pose(-2000.0, 1000.0, -0.3);
  const P2 ball(-1000.0, 600.0);
  const Shot s = shoot(camera_pose, core::CameraId::upper, 0.0, 0.35, {}, ball);
  ASSERT_TRUE(s.truth.ball);
  const auto& b = *s.truth.ball;
  EXPECT_TRUE(b.position.is_approx(ball));
  const auto expected = s.pixel_of({ball.x, ball.y, 50.0});
  ASSERT_TRUE(expected);
  EXPECT_NEAR(b.centre.x(), expected->x(), 1e-6);
  EXPECT_NEAR(b.centre.y(), expected->y(), 1e-6);
  const double dist = (core::Point3<FieldFrame>(ball.x, ball.y, 50.0) -
                       s.view.camera_in_field.position()).norm();
  EXPECT_NEAR(b.radius_px, 50.0 * s.camera.intrinsics().fx / dist, 0.05 * b.radius_px);
  EXPECT_GT(b.visible_fraction, 0.9);
  // Not green at its centre and within 0.7 r; green beyond 1.6 r (where no line is).
  int ball_px = 0, total = 0;
  for (double a = 0; a < 2 * core::kPi; a += 0.3) {
    const Eigen::Vector2d in = b.centre + 0.7 * b.radius_px * Eigen::Vector2d(std::cos(a), std::sin(a));
    ++total;
    ball_px += is_green(s.at(static_cast<int>(std::lround(in.x())), static_cast<int>(std::lround(in.y())))) ? 0 : 1;
    const Eigen::Vector2d out = b.centre + 1.6 * b.radius_px * Eigen::Vector2d(std::cos(a), std::sin(a));
    const int ou = static_cast<int>(std::lround(out.x())), ov = static_cast<int>(std::lround(out.y()));
    const auto g = s.ground_at(ou, ov);
    if (g && field().distance_to_nearest_line(*g) > 100.0) {
      EXPECT_TRUE(is_green(s.at(ou, ov))) << a;
    }
  }
  EXPECT_EQ(ball_px, total);
  // Both white and black patches show.
  int white = 0, black = 0;
  for (int v = static_cast<int>(b.centre.y() - b.radius_px); v <= b.centre.y() + b.radius_px; ++v) {
    for (int u = static_cast<int>(b.centre.x() - b.radius_px); u <= b.centre.x() + b.radius_px; ++u) {
      const Yuv p = s.at(u, v);
      white += p.y > 180 ? 1 : 0;
      black += p.y < 70 ? 1 : 0;
    }
  }
  EXPECT_GT(white, 20);
  EXPECT_GT(black, 5);
}

TEST(Render, BallOutOfViewIsNotReported) {
  const Shot s = shoot(core::RobotPose(0.0, 0.0, 0.0), core::CameraId::upper, 0.0, 0.2, {},
                       P2(-1500.0, 0.0));
  EXPECT_FALSE(s.truth.ball);
}

// --- ground truth lists -----------------------------------------------------

TEST(Render, VisibilityListsAgreeWithProjection) {
  for (const auto& view : views()) {
    const Shot s = shoot(view.pose, view.id, view.yaw, view.pitch);
    EXPECT_FALSE(s.truth.line_points.empty());
    EXPECT_LE(s.truth.line_points.size(), renderer().options().max_line_points);
    for (const auto& lp : s.truth.line_points) {
      EXPECT_LT(field().distance_to_nearest_line(lp.field), 1e-6);
      const auto px = s.pixel_of(core::lift(lp.field));
      ASSERT_TRUE(px);
      EXPECT_NEAR(px->x(), lp.pixel.x(), 1e-6);
      EXPECT_NEAR(px->y(), lp.pixel.y(), 1e-6);
    }
    // Every corner and mark projected well inside the image is listed (no
    // objects in front except the goals), and every listed one projects in.
    auto listed = [&](LandmarkType type, const P2& p) {
      return std::any_of(s.truth.landmarks.begin(), s.truth.landmarks.end(),
                         [&](const VisibleLandmark& l) { return l.type == type && l.position.is_approx(p); });
    };
    for (const auto& c : field().corners()) {
      const LandmarkType type = c.type == core::CornerType::L   ? LandmarkType::LCorner
                                : c.type == core::CornerType::T ? LandmarkType::TCorner
                                                                : LandmarkType::XCorner;
      const auto px = s.pixel_of(core::lift(c.position));
      const bool inside = px && px->x() > 1 && px->y() > 1 && px->x() < s.width() - 2 && px->y() < s.height() - 2;
      const bool edge = px && !inside;
      if (edge || distance_to_post(c.position) < 400.0) continue;
      EXPECT_EQ(listed(type, c.position), inside) << c.position.x << "," << c.position.y;
    }
    for (const auto& l : s.truth.landmarks) {
      ASSERT_TRUE(l.pixel);
      const auto px = s.pixel_of(core::lift(l.position));
      if (l.type == LandmarkType::CentreCircle || l.type == LandmarkType::GoalPost) {
        continue;  // seen by part of it: the centre or base may be out of the image
      }
      ASSERT_TRUE(px) << static_cast<int>(l.type);
      EXPECT_TRUE(l.pixel_in_image);
      EXPECT_NEAR(px->x(), l.pixel->x(), 1e-6);
    }
  }
}

TEST(Render, GoalPostsAndCircleAreListedWhenSeen) {
  // From behind the centre circle towards the opponent goal: both posts, the circle.
  const Shot s = shoot(core::RobotPose(-1500.0, 0.0, 0.0), core::CameraId::upper, 0.0, 0.1);
  int posts = 0;
  bool circle = false;
  for (const auto& l : s.truth.landmarks) {
    if (l.type == LandmarkType::GoalPost) {
      ++posts;
      EXPECT_GT(l.position.x, 0.0);
      const auto top = s.pixel_of({l.position.x, l.position.y, 400.0});
      ASSERT_TRUE(top);
      EXPECT_TRUE(is_white(s.at(static_cast<int>(std::lround(top->x())), static_cast<int>(std::lround(top->y())))));
    }
    circle = circle || l.type == LandmarkType::CentreCircle;
  }
  EXPECT_EQ(posts, 2);
  EXPECT_TRUE(circle);
}

// --- buffers, noise, blur ---------------------------------------------------

TEST(Render, WrongBufferSizeIsAClearError) {
  const core::CameraConfig config = core::CameraConfig::nao_v6();
  const auto camera = core::camera_model(config, core::CameraId::upper, config.upright(), 0, 0);
  const auto view = CameraView::of_robot(core::RobotPose(), camera);
  std::vector<std::uint8_t> small(640 * 480, 0xAB);  // a Y-only buffer
  RenderScene scene;
  try {
    renderer().render(scene, view, small);
    FAIL() << "expected a RenderError";
  } catch (const RenderError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("307200"), std::string::npos) << what;
    EXPECT_NE(what.find("614400"), std::string::npos) << what;
  }
  EXPECT_TRUE(std::all_of(small.begin(), small.end(), [](std::uint8_t b) { return b == 0xAB; }));
  std::vector<std::uint8_t> none;
  EXPECT_THROW(renderer().render(scene, view, none), RenderError);
  // An odd width cannot be YUYV.
  CameraView odd = view;
  odd.intrinsics = camera.intrinsics().scaled(321, 240);
  std::vector<std::uint8_t> buffer(321 * 240 * 2);
  EXPECT_THROW(renderer().render(scene, odd, buffer), RenderError);
  EXPECT_THROW(yuyv_to_bgr(small, 640, 480), std::invalid_argument);
}

TEST(Render, NoiseDependsOnTheFrameNumberOnly) {
  const auto& v = views()[0];
  const Shot a = shoot(v.pose, v.id, v.yaw, v.pitch, {}, std::nullopt, 5);
  const Shot b = shoot(v.pose, v.id, v.yaw, v.pitch, {}, std::nullopt, 5);
  const Shot c = shoot(v.pose, v.id, v.yaw, v.pitch, {}, std::nullopt, 6);
  EXPECT_EQ(a.yuyv, b.yuyv);
  EXPECT_NE(a.yuyv, c.yuyv);
  // Small: the mean absolute difference is a few grey levels.
  double diff = 0;
  for (std::size_t i = 0; i < a.yuyv.size(); ++i) diff += std::abs(a.yuyv[i] - c.yuyv[i]);
  diff /= static_cast<double>(a.yuyv.size());
  EXPECT_GT(diff, 1.0);
  EXPECT_LT(diff, 6.0);
}

TEST(Render, TurningBlursHorizontally) {
  const auto& v = views()[1];
  const core::CameraConfig config = core::CameraConfig::nao_v6();
  const auto camera = core::camera_model(config, v.id, config.upright(), v.yaw, v.pitch);
  const auto view = CameraView::of_robot(v.pose, camera);
  auto gradient = [&](double turn_rate) {
    std::vector<std::uint8_t> buf(yuyv_size(camera.width(), camera.height()));
    RenderScene scene;
    scene.turn_rate_rad_s = turn_rate;
    static Renderer quiet(field(), RenderOptions{.noise = false});
    quiet.render(scene, view, buf);
    double g = 0;
    for (int y = 0; y < camera.height(); ++y) {
      for (int x = 1; x < camera.width(); ++x) {
        g += std::abs(yuyv_at(buf, camera.width(), x, y).y - yuyv_at(buf, camera.width(), x - 1, y).y);
      }
    }
    return g;
  };
  EXPECT_LT(gradient(2.0), 0.6 * gradient(0.0));
}

TEST(Render, ColoursAreNaoLike) {
  // Carpet green and white lines in the ranges of real NAO v6 images.
  const auto& v = views()[1];
  const Shot s = shoot(v.pose, v.id, v.yaw, v.pitch);
  double y = 0, u = 0, vv = 0;
  int n = 0;
  for (int row = s.height() / 2; row < s.height(); row += 3) {
    for (int col = 0; col < s.width(); col += 3) {
      const Yuv p = s.at(col, row);
      if (!is_green(p)) continue;
      y += p.y;
      u += p.u;
      vv += p.v;
      ++n;
    }
  }
  ASSERT_GT(n, 1000);
  EXPECT_NEAR(y / n, 125.0, 20.0);
  EXPECT_NEAR(u / n, 102.0, 8.0);
  EXPECT_NEAR(vv / n, 113.0, 8.0);
}

}  // namespace
}  // namespace slat::sim::render
