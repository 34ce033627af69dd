// Image preprocessing on the five real NAO v6 images (read from
// SLAT_REAL_DATA; skipped when absent).
#include "shots.hpp"
#include "slat/perception/preprocessing/real_data.hpp"
#include "slat/sim/render/yuyv.hpp"

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <string>

namespace {

using namespace preprocessing_test;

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
