// Image preprocessing against the sim's ground truth (renders) and on the
// five real NAO v6 images (read from SLAT_REAL_DATA; skipped when absent).
#include "slat/core/angle.hpp"
#include "slat/core/field.hpp"
#include "slat/core/nao_kinematics.hpp"
#include "slat/perception/preprocessing/calibration.hpp"
#include "slat/perception/preprocessing/preprocessing.hpp"
#include "slat/perception/preprocessing/real_data.hpp"
#include "slat/sim/render/renderer.hpp"
#include "slat/sim/render/yuyv.hpp"

#include <gtest/gtest.h>

#include <array>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace {

namespace pre = slat::perception::preprocessing;
namespace core = slat::core;
namespace render = slat::sim::render;
using slat::perception::ColorClass;
using P2 = core::Point2<core::FieldFrame>;

const core::FieldModel& field() {
  static const core::FieldModel f = core::FieldModel::load(SLAT_SOURCE_DIR "/config");
  return f;
}
const pre::ColorTable& table() {
  static const pre::ColorTable t = pre::ColorTable::load(SLAT_SOURCE_DIR "/config");
  return t;
}
render::Renderer& renderer() {
  static render::Renderer r(field());
  return r;
}

struct Shot {
  core::RobotPose pose;
  core::CameraModel camera;
  std::vector<std::uint8_t> yuyv;
  render::Visibility truth;
  pre::PreprocessingOutput out;
};

Shot shoot(const core::RobotPose& pose, core::CameraId id, double yaw, double pitch,
           std::span<const render::RenderRobot> robots = {}, std::uint64_t frame = 1) {
  const core::CameraConfig config = core::CameraConfig::nao_v6();
  Shot s{pose, core::camera_model(config, id, config.upright(), yaw, pitch), {}, {}, {}};
  s.yuyv.resize(render::yuyv_size(s.camera.width(), s.camera.height()));
  render::RenderScene scene;
  scene.robots = robots;
  scene.ball = std::nullopt;
  scene.frame_number = frame;
  renderer().render(scene, render::CameraView::of_robot(pose, s.camera), s.yuyv, &s.truth);
  pre::Preprocessor p(table());
  p.run({s.yuyv, s.camera.width(), s.camera.height()}, s.camera, s.out);
  return s;
}

/// Views across the field (upper camera unless said), as the sim's robots see it.
struct View {
  core::RobotPose pose;
  core::CameraId camera;
  double yaw, pitch;
};
std::vector<View> views() {
  using core::deg_to_rad;
  return {{core::RobotPose(1300, 1220, deg_to_rad(-135)), core::CameraId::upper, 0.05, 0.13},
          {core::RobotPose(2790, 0, deg_to_rad(180)), core::CameraId::upper, 0.05, 0.03},
          {core::RobotPose(-1510, -1300, deg_to_rad(45)), core::CameraId::upper, 0.02, 0.17},
          {core::RobotPose(-3000, 0, 0), core::CameraId::upper, 0.4, 0.1},
          {core::RobotPose(0, -2000, deg_to_rad(90)), core::CameraId::upper, -0.3, 0.25},
          {core::RobotPose(-1000, 1500, deg_to_rad(-30)), core::CameraId::lower, 0.0, 0.1},
          {core::RobotPose(3500, 2000, deg_to_rad(-150)), core::CameraId::upper, 0.0, 0.2}};
}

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

// --- colour table -------------------------------------------------------

TEST(ColorTable, ClassifiesTheRenderersColours) {
  const render::RenderOptions o;
  const auto cls = [](const render::Yuv& c) { return table().classify(c.y, c.u, c.v); };
  EXPECT_EQ(cls(o.carpet), ColorClass::field);
  EXPECT_EQ(cls(o.line), ColorClass::white);
  EXPECT_EQ(cls(o.ball_black), ColorClass::black);
  EXPECT_EQ(cls(o.floor), ColorClass::other);
  EXPECT_EQ(cls(o.robot_joints), ColorClass::other);
  for (const auto& j : o.jerseys) EXPECT_EQ(cls(j), ColorClass::other);
  // Dark and nearly neutral, inside the field's (U, V) box: a curtain
  // beyond the real carpet, not carpet (field.chroma_min; black here).
  EXPECT_NE(table().classify(45, 120, 124), ColorClass::field);
  EXPECT_NE(table().classify(120, 120, 124), ColorClass::field);
  EXPECT_EQ(table().classify(45, 108, 112), ColorClass::field);
}

TEST(ColorTable, LoaderNamesFileLineAndKey) {
  const auto error_of = [](const std::string& yaml) -> std::string {
    try {
      pre::ColorTable::from_config(core::ConfigNode::parse(yaml, "ct.yaml"));
    } catch (const core::ConfigError& e) {
      return e.what();
    }
    return "";
  };
  const std::string base = "field:\n  u: [80, 120]\n  v: [90, 128]\n  y: [20, 250]\nwhite:\n  y_min: 160\nblack:\n  y_max: 50\n";
  EXPECT_EQ(error_of(base), "");
  const std::string bad_range = error_of("field:\n  u: [120, 80]\nwhite: {}\nblack: {}\n");
  EXPECT_NE(bad_range.find("ct.yaml:2"), std::string::npos) << bad_range;
  EXPECT_NE(bad_range.find("u"), std::string::npos) << bad_range;
  const std::string bad_number = error_of(base + "  chroma_max: lots\n");
  EXPECT_NE(bad_number.find("ct.yaml:9"), std::string::npos) << bad_number;
  EXPECT_NE(bad_number.find("chroma_max"), std::string::npos) << bad_number;
  const std::string unknown = error_of(base + "grey:\n  y: 3\n");
  EXPECT_NE(unknown.find("grey"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("unknown"), std::string::npos) << unknown;
  const std::string order = error_of("field: {}\nwhite:\n  y_min: 100\nblack:\n  y_max: 120\n");
  EXPECT_NE(order.find("ct.yaml:5"), std::string::npos) << order;
  EXPECT_NE(error_of("white: {}\nblack: {}\n").find("field"), std::string::npos);
}

TEST(ColorTable, YamlRoundTrip) {
  pre::ColorThresholds t;
  t.field_u = {70, 110};
  t.white_y_min = 170;
  t.field_chroma_min = 12;
  const pre::ColorTable back = pre::ColorTable::from_config(core::ConfigNode::parse(pre::to_yaml(t), "rt.yaml"));
  EXPECT_EQ(back.thresholds().field_u.lo, 70);
  EXPECT_EQ(back.thresholds().white_y_min, 170);
  EXPECT_EQ(back.thresholds().field_chroma_min, 12);
}

TEST(ColorTable, AutoCalibrationFindsTheCarpetOfARender) {
  const Shot s = shoot(views()[0].pose, core::CameraId::upper, 0.05, 0.13);
  std::vector<pre::YuvSample> ground;
  for (int v = pre::first_ground_row(s.camera); v < s.camera.height(); v += 2) {
    for (int u = 0; u < s.camera.width(); u += 2) {
      const auto p = render::yuyv_at(s.yuyv, s.camera.width(), u, v);
      ground.push_back({p.y, p.u, p.v});
    }
  }
  const pre::AutoCalibration a = pre::calibrate_auto(ground);
  EXPECT_NEAR(a.peak_u, 101, 4);
  EXPECT_NEAR(a.peak_v, 113, 4);
  const render::RenderOptions o;
  EXPECT_EQ(a.thresholds.classify(o.carpet.y, o.carpet.u, o.carpet.v), ColorClass::field);
  EXPECT_EQ(a.thresholds.classify(o.floor.y, o.floor.u, o.floor.v), ColorClass::other);
}

// --- parameters -------------------------------------------------------------

TEST(Params, ShippedConfigHoldsTheDefaults) {
  const pre::PreprocessingParams shipped = pre::PreprocessingParams::load(SLAT_SOURCE_DIR "/config");
  const pre::PreprocessingParams defaults;
  EXPECT_EQ(shipped.boundary.column_step, defaults.boundary.column_step);
  EXPECT_EQ(shipped.lines.row_step, defaults.lines.row_step);
  EXPECT_FLOAT_EQ(shipped.lines.max_width_factor, defaults.lines.max_width_factor);
  EXPECT_EQ(shipped.objects.white_reach_cells, defaults.objects.white_reach_cells);
  EXPECT_FLOAT_EQ(shipped.objects.max_feet_width_mm, defaults.objects.max_feet_width_mm);
  EXPECT_FLOAT_EQ(shipped.objects.min_black_cell_share, defaults.objects.min_black_cell_share);
}

TEST(Params, LoaderNamesFileLineAndKey) {
  const auto error_of = [](const std::string& yaml) -> std::string {
    try {
      pre::PreprocessingParams::from_config(core::ConfigNode::parse(yaml, "pp.yaml"));
    } catch (const core::ConfigError& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_EQ(error_of("lines:\n  row_step: 2\n"), "");
  const std::string range = error_of("boundary:\n  min_score: 4\n  column_step: 1\n");
  EXPECT_NE(range.find("pp.yaml:3"), std::string::npos) << range;
  EXPECT_NE(range.find("column_step"), std::string::npos) << range;
  const std::string share = error_of("objects:\n  max_field_share: 1.5\n");
  EXPECT_NE(share.find("pp.yaml:2"), std::string::npos) << share;
  EXPECT_NE(share.find("[0,1]"), std::string::npos) << share;
  const std::string order = error_of("lines:\n  min_width_factor: 2\n  max_width_factor: 1\n");
  EXPECT_NE(order.find("pp.yaml:3"), std::string::npos) << order;
  EXPECT_NE(order.find("min_width_factor"), std::string::npos) << order;
  const std::string unknown = error_of("objects:\n  cell_size: 3\n");
  EXPECT_NE(unknown.find("pp.yaml:2"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("cell_size"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("unknown"), std::string::npos) << unknown;
  EXPECT_NE(error_of("lines:\n  line_width_mm: wide\n").find("line_width_mm"), std::string::npos);
}

// --- bad frames -----------------------------------------------------------

TEST(Frames, BadFramesGiveClearErrors) {
  const core::CameraConfig config = core::CameraConfig::nao_v6();
  const auto camera = core::camera_model(config, core::CameraId::upper, config.upright(), 0, 0);
  pre::Preprocessor p(table());
  pre::PreprocessingOutput out;
  std::vector<std::uint8_t> buf(640 * 480 * 2);
  const auto message = [&](pre::YuyvView view) -> std::string {
    try {
      p.run(view, camera, out);
    } catch (const pre::FrameError& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_EQ(message({buf, 640, 480}), "");
  EXPECT_NE(message({std::span(buf).first(1000), 640, 480}).find("614400 bytes, got 1000"), std::string::npos);
  EXPECT_NE(message({buf, 641, 480}).find("odd"), std::string::npos);
  EXPECT_NE(message({buf, 0, 480}).find("size"), std::string::npos);
  std::vector<std::uint8_t> small(320 * 240 * 2);
  EXPECT_NE(message({small, 320, 240}).find("camera model is 640x480"), std::string::npos);
}

TEST(Frames, UniformFramesGiveNoCandidates) {
  const core::CameraConfig config = core::CameraConfig::nao_v6();
  const auto camera = core::camera_model(config, core::CameraId::upper, config.upright(), 0, 0.3);
  pre::Preprocessor p(table());
  pre::PreprocessingOutput out;
  for (const std::uint8_t value : {std::uint8_t{0}, std::uint8_t{128}, std::uint8_t{255}}) {
    std::vector<std::uint8_t> buf(640 * 480 * 2, value);
    p.run({buf, 640, 480}, camera, out);
    EXPECT_EQ(out.boundary.valid, 0);
    EXPECT_EQ(out.lines.count, 0u);
    EXPECT_EQ(out.objects.count, 0u);
  }
}

/// A YUYV frame painted pixel by pixel.
template <class Paint>
std::vector<std::uint8_t> painted_frame(int width, int height, Paint paint) {
  std::vector<std::uint8_t> buf(render::yuyv_size(width, height));
  for (int v = 0; v < height; ++v) {
    for (int u = 0; u < width; u += 2) {
      const core::Yuv a = paint(u, v), b = paint(u + 1, v);
      const std::size_t i = (static_cast<std::size_t>(v) * static_cast<std::size_t>(width) + static_cast<std::size_t>(u)) * 2u;
      buf[i] = a.y;
      buf[i + 1] = a.u;
      buf[i + 2] = b.y;
      buf[i + 3] = a.v;
    }
  }
  return buf;
}

constexpr core::Yuv kCarpet{140, 95, 115};      // chroma 33
constexpr core::Yuv kFaintGreen{150, 116, 126};  // chroma 12: field to the table, as a real grey floor is
constexpr core::Yuv kWall{100, 128, 128};        // grey: neither field, white nor black
constexpr core::Yuv kRobot{60, 128, 140};

/// The field boundary of a painted 640x480 frame, seen by an upright upper
/// camera, against `edge`: its largest distance over the columns it covers.
template <class Edge, class Paint>
double worst_boundary_error(Edge edge, Paint paint) {
  const core::CameraConfig config = core::CameraConfig::nao_v6();
  const auto camera = core::camera_model(config, core::CameraId::upper, config.upright(), 0, 0.2);
  EXPECT_LT(pre::first_ground_row(camera), 120);  // the painted edges lie below the horizon
  const auto frame = painted_frame(640, 480, paint);
  pre::Preprocessor p(table());
  pre::PreprocessingOutput out;
  p.run({frame, 640, 480}, camera, out);
  EXPECT_EQ(out.boundary.valid, 1);
  double worst = 0;
  for (std::size_t i = 0; i < out.boundary.count; ++i) {
    const auto& b = out.boundary.points[i];
    worst = std::max(worst, std::abs(static_cast<double>(b.v) - edge(b.u)));
  }
  return worst;
}

TEST(Boundary, TheEdgeLineIgnoresClutterAboveAndObjectsInFrontOfIt) {
  const auto edge = [](double u) { return 200.0 + 0.05 * u; };  // a slightly tilted carpet edge
  EXPECT_LE(worst_boundary_error(edge,
                                 [&](int u, int v) {
                                   if (u >= 80 && u < 130 && v >= 120) return kCarpet;  // a green curtain beyond the carpet, as in pose 3
                                   if (u >= 140 && u < 480 && v < edge(u)) return kFaintGreen;  // grey floor, faintly green, as in pose 4
                                   if (u >= 500 && u < 560 && v >= 150 && v < 260) return kRobot;  // a robot standing in front of the edge
                                   return v >= edge(u) ? kCarpet : kWall;
                                 }),
            2.0);
}

TEST(Boundary, AFieldCornerIsTwoLinesMeetingAtItsTop) {
  // The goal line runs right of the corner at u 400, the sideline comes down
  // to the left: the field lies below both.
  // Clutter above the goal line, below the sideline's extension: only the
  // corner's two lines tell it.
  const auto edge = [](double u) { return std::max(180.0 + 0.02 * (u - 400), 180.0 - 0.4 * (u - 400)); };
  EXPECT_LE(worst_boundary_error(edge,
                                 [&](int u, int v) {
                                   if (u >= 500 && u < 540 && v >= 150) return kCarpet;
                                   return v >= edge(u) ? kCarpet : kWall;
                                 }),
            2.0);
}

TEST(CameraMatrix, HorizonRowsMatchTheModel) {
  const core::CameraConfig config = core::CameraConfig::nao_v6();
  const auto camera = core::camera_model(config, core::CameraId::upper, config.upright(), 0.2, 0.1);
  const auto m = pre::camera_matrix(camera);
  const auto ends = camera.horizon_endpoints();
  ASSERT_TRUE(ends);
  EXPECT_FLOAT_EQ(m.horizon_v_left, static_cast<float>(ends->first.y()));
  EXPECT_EQ(m.width, 640);
  EXPECT_DOUBLE_EQ(m.fx, camera.intrinsics().fx);
  EXPECT_GT(pre::first_ground_row(camera), 0);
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

// --- the five real images ------------------------------------------------

struct RealImage {
  std::string name;
  cv::Mat yuv;
  std::vector<std::uint8_t> yuyv;
  core::CameraModel camera;
};

std::vector<RealImage> real_images(const std::filesystem::path& dir) {
  std::vector<RealImage> out;
  // The dataset robot's cameras, calibrated (config/real_data.yaml).
  const core::CameraConfig config = pre::real_camera_config(SLAT_SOURCE_DIR "/config");
  for (int n = 1; n <= 5; ++n) {
    const auto pose = dir / ("pose" + std::to_string(n));
    const auto rec = pre::read_real_record(pose / "record.csv");
    for (const auto& [file, id] : {std::pair{"imagetop.jpg", core::CameraId::upper}, std::pair{"imagebottom.jpg", core::CameraId::lower}}) {
      const cv::Mat bgr = cv::imread((pose / file).string(), cv::IMREAD_COLOR);
      if (bgr.empty()) continue;
      RealImage im{"pose" + std::to_string(n) + "/" + file, {}, std::vector<std::uint8_t>(render::yuyv_size(bgr.cols, bgr.rows)),
                   pre::real_camera(config, id, rec, bgr.cols, bgr.rows)};
      render::bgr_to_yuyv(bgr, im.yuyv);
      im.yuv = render::yuyv_to_yuv(im.yuyv, bgr.cols, bgr.rows);
      out.push_back(std::move(im));
    }
  }
  return out;
}

/// The independent check of a line point: the pixel is brighter than the
/// carpet around it by 30 (mean Y of the field-coloured pixels in a ring of
/// radius 7-12 px), and near-neutral (chroma <= 20), within 1 px of it.
bool looks_like_line_pixel(const cv::Mat& yuv, const pre::ColorTable& t, double u, double v) {
  const int cu = static_cast<int>(std::lround(u));
  const int cv = static_cast<int>(std::lround(v));
  double sum = 0;
  int n = 0;
  for (int dv = -12; dv <= 12; dv += 2) {
    for (int du = -12; du <= 12; du += 2) {
      const int r2 = du * du + dv * dv;
      if (r2 < 49 || r2 > 144) continue;
      const int x = cu + du, y = cv + dv;
      if (x < 0 || y < 0 || x >= yuv.cols || y >= yuv.rows) continue;
      const auto& p = yuv.at<cv::Vec3b>(y, x);
      if (t.classify(p[0], p[1], p[2]) == ColorClass::field) {
        sum += p[0];
        ++n;
      }
    }
  }
  if (n == 0) return false;
  const double carpet = sum / n;
  for (int dv = -1; dv <= 1; ++dv) {
    for (int du = -1; du <= 1; ++du) {
      const int x = cu + du, y = cv + dv;
      if (x < 0 || y < 0 || x >= yuv.cols || y >= yuv.rows) continue;
      const auto& p = yuv.at<cv::Vec3b>(y, x);
      if (p[0] >= carpet + 30 && std::max(std::abs(p[1] - 128), std::abs(p[2] - 128)) <= 20) return true;
    }
  }
  return false;
}

/// The hand-labelled carpet edge of an upper image (real_carpet_edges.yaml):
/// its row at pixel column u.
struct CarpetEdge {
  std::vector<double> u, v;
  double row_at(double x) const {
    const auto hi = std::upper_bound(u.begin(), u.end(), x);
    if (hi == u.begin()) return v.front();
    if (hi == u.end()) return v.back();
    const auto i = static_cast<std::size_t>(hi - u.begin());
    return v[i - 1] + (x - u[i - 1]) / (u[i] - u[i - 1]) * (v[i] - v[i - 1]);
  }
};

CarpetEdge labelled_edge(const std::string& pose) {
  const auto root = core::ConfigNode::load(SLAT_SOURCE_DIR "/tests/perception/preprocessing/real_carpet_edges.yaml");
  const auto node = root.child(pose);
  CarpetEdge e{node.require<std::vector<double>>("u"), node.require<std::vector<double>>("v")};
  if (e.u.size() != e.v.size() || e.u.size() < 2 || !std::is_sorted(e.u.begin(), e.u.end())) node.fail("u and v: not a polyline");
  return e;
}

TEST(Real, LineCandidatesLieOnWhiteLinePixelsAndBoundaryFollowsTheCarpet) {
  const auto dir = pre::real_data_dir(SLAT_SOURCE_DIR "/../shared/datasets/nao-v6-field-poses");
  if (!dir) GTEST_SKIP() << "real NAO v6 images not found (set SLAT_REAL_DATA to nao-v6-field-poses)";
  const auto images = real_images(*dir);
  ASSERT_EQ(images.size(), 10u);
  constexpr double kNearEdgePx = 8.0;
  std::size_t lines = 0, on_white = 0, boundary_points = 0, near_edge = 0, below_horizon = 0, columns = 0;
  pre::Preprocessor p(table());
  for (const RealImage& im : images) {
    pre::PreprocessingOutput out;
    p.run({im.yuyv, im.camera.width(), im.camera.height()}, im.camera, out);
    std::size_t here = 0;
    for (std::size_t i = 0; i < out.lines.count; ++i) {
      const auto& px = out.lines.points[i].pixel;
      here += looks_like_line_pixel(im.yuv, table(), px.u, px.v) ? 1u : 0u;
    }
    lines += out.lines.count;
    on_white += here;
    columns += out.boundary.count;
    for (std::size_t i = 0; i < out.boundary.count; ++i) {
      const auto& b = out.boundary.points[i];
      below_horizon += im.camera.is_below_horizon(b.u, static_cast<double>(b.v) + 1.0) ? 1u : 0u;
    }
    std::string edge_text = "no edge in view";
    if (im.name.ends_with("imagetop.jpg")) {
      // Every column, the boundary against the labelled carpet edge.
      ASSERT_EQ(out.boundary.valid, 1) << im.name;
      const CarpetEdge edge = labelled_edge(im.name.substr(0, im.name.find('/')));
      std::vector<double> errors;
      for (std::size_t i = 0; i < out.boundary.count; ++i) {
        const auto& b = out.boundary.points[i];
        errors.push_back(std::abs(static_cast<double>(b.v) - edge.row_at(static_cast<double>(b.u))));
      }
      const auto near = static_cast<std::size_t>(std::count_if(errors.begin(), errors.end(), [](double e) { return e <= kNearEdgePx; }));
      std::sort(errors.begin(), errors.end());
      boundary_points += errors.size();
      near_edge += near;
      char text[96];
      std::snprintf(text, sizeof text, "boundary %zu/%zu columns within %.0f px of the carpet edge, median %.1f px", near, errors.size(),
                    kNearEdgePx, errors[errors.size() / 2]);
      edge_text = text;
      // Each image on its own: most of its edge, not most of the others'.
      EXPECT_GE(static_cast<double>(near), 0.8 * static_cast<double>(errors.size())) << im.name;
    }
    std::printf("[ real     ] %s: %u line candidates, %.0f%% on line pixels; %s; %u objects\n", im.name.c_str(), out.lines.count,
                100.0 * static_cast<double>(here) / std::max<double>(1, out.lines.count), edge_text.c_str(), out.objects.count);
  }
  const double line_share = static_cast<double>(on_white) / std::max<double>(1, static_cast<double>(lines));
  const double edge_share = static_cast<double>(near_edge) / std::max<double>(1, static_cast<double>(boundary_points));
  std::printf("[ real     ] all: %zu line candidates, %.1f%% on white line pixels; boundary %.1f%% within %.0f px of the carpet edge\n",
              lines, 100.0 * line_share, 100.0 * edge_share, kNearEdgePx);
  EXPECT_GT(lines, 1000u);
  EXPECT_GE(line_share, 0.80);
  // Measured 94.0% (22.5% before the edge was fitted as lines and faint
  // green stopped counting as field for it: the grey floor and a dark
  // curtain beyond the carpet lifted whole stretches of it; 95.0% with the
  // fitted line as the boundary, which cut robots in front of a hidden
  // corner on the renders).
  EXPECT_GE(edge_share, 0.90);
  EXPECT_EQ(below_horizon, columns);
}

}  // namespace

TEST(Real, MotionCapturePositionsAreTheDatasetsPoses) {
  const auto dir = pre::real_data_dir(SLAT_SOURCE_DIR "/../shared/datasets/nao-v6-field-poses");
  if (!dir) GTEST_SKIP() << "real NAO v6 images not found (set SLAT_REAL_DATA to nao-v6-field-poses)";
  // The positions of the dataset's README (m), which its authors read off the same export.
  const std::array<core::Point2<core::FieldFrame>, 5> table{{{1300, 1220}, {2790, 0}, {2210, -1500}, {-1510, -1300}, {-2100, 900}}};
  for (int n = 1; n <= 5; ++n) {
    const auto p = pre::read_real_position(*dir / ("pose" + std::to_string(n)) / "optitrack.csv");
    EXPECT_LT(core::distance(p, table[static_cast<std::size_t>(n - 1)]), 30.0) << "pose " << n << ": " << p.x << ", " << p.y;
  }
  EXPECT_THROW(pre::read_real_position(*dir / "pose1" / "record.csv"), std::runtime_error);
}
