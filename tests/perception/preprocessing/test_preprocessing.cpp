// Image preprocessing: the colour table, the parameters, bad frames, the
// field boundary on painted frames and the camera matrix (renders and the
// real images: test_preprocessing_renders.cpp, test_preprocessing_real.cpp).
#include "shots.hpp"
#include "slat/perception/preprocessing/calibration.hpp"
#include "slat/sim/render/yuyv.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace {

using namespace preprocessing_test;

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

}  // namespace
