// Field-line candidates: white runs between field of a line's width on the
// ground, from vertical and horizontal scans below the field boundary.
#include "slat/perception/preprocessing/preprocessing.hpp"

#include <algorithm>
#include <cmath>

namespace slat::perception::preprocessing {

namespace {

struct Run {
  float centre_u, centre_v;  // pixel centre of the run
  float start_u, start_v;    // outer edges of its first and last pixels
  float end_u, end_v;
  float length_px;
};

/// Whether the run's width on the ground, measured along the scan, can be a
/// line's: the millimetres per pixel along the scan at the run's centre give
/// a tolerance of pixel_slack pixels (edge pixels blend with the carpet).
bool has_line_width(const Run& run, const core::CameraModel& camera, const LineParams& p,
                    float du, float dv) {
  const auto a = camera.pixel_to_ground(run.start_u, run.start_v);
  const auto b = camera.pixel_to_ground(run.end_u, run.end_v);
  const auto c0 = camera.pixel_to_ground(run.centre_u - 0.5f * du, run.centre_v - 0.5f * dv);
  const auto c1 = camera.pixel_to_ground(run.centre_u + 0.5f * du, run.centre_v + 0.5f * dv);
  if (!a || !b || !c0 || !c1) return false;
  const double width = (*b - *a).norm();
  const double per_px = (*c1 - *c0).norm();
  const double slack = static_cast<double>(p.pixel_slack) * per_px;
  const double line = static_cast<double>(p.line_width_mm);
  return width - slack <= static_cast<double>(p.max_width_factor) * line &&
         width + slack >= static_cast<double>(p.min_width_factor) * line;
}

class Collector {
 public:
  Collector(const core::CameraModel& camera, const LineParams& params)
      : camera_(camera), params_(params) {}

  void offer(const Run& run, float du, float dv) {
    if (run.length_px > static_cast<float>(params_.max_run_px)) return;
    if (!has_line_width(run, camera_, params_, du, dv)) return;
    const auto g = camera_.pixel_to_ground(run.centre_u, run.centre_v);
    if (!g) return;
    LinePoint p;
    p.pixel = {run.centre_u, run.centre_v};
    p.ground = RobotPoint{g->x, g->y};
    points_.push_back(p);
  }

  LineCandidates finish() const {
    LineCandidates out;
    const std::size_t n = points_.size();
    const std::size_t keep = std::min(n, LineCandidates::kMax);
    // Even subsampling keeps the spread over the image (the gate's ICP
    // wants the whole picture, not its first scans).
    for (std::size_t i = 0; i < keep; ++i) out.points[i] = points_[i * n / keep];
    out.count = static_cast<std::uint32_t>(keep);
    return out;
  }

 private:
  const core::CameraModel& camera_;
  const LineParams& params_;
  std::vector<LinePoint> points_;
};

bool field_within(const ClassImage& img, int pair, int row, int d_pair, int d_row, int gap) {
  for (int i = 1; i <= gap; ++i) {
    const int p = pair + i * d_pair;
    const int r = row + i * d_row;
    if (p < 0 || r < 0 || p >= img.width || r >= img.height) return false;
    if (img.at(p, r) == ColorClass::field) return true;
  }
  return false;
}

void scan_columns(const ClassImage& img, const FieldBoundary& boundary, const LineParams& p,
                  Collector& out) {
  const int pair_step = std::max(1, p.column_step / 2);
  for (int pair = pair_step / 2; pair < img.width; pair += pair_step) {
    const float u = static_cast<float>(2 * pair) + 0.5f;  // the pair's centre
    const int top = std::max(img.first_ground_row,
                             static_cast<int>(std::ceil(boundary_row_at(boundary, u, img.height))));
    int row = top;
    while (row < img.height) {
      if (img.at(pair, row) != ColorClass::white) {
        ++row;
        continue;
      }
      const int start = row;
      while (row < img.height && img.at(pair, row) == ColorClass::white) ++row;
      const int end = row - 1;
      if (field_within(img, pair, start, 0, -1, p.max_edge_gap) &&
          field_within(img, pair, end, 0, 1, p.max_edge_gap)) {
        const float len = static_cast<float>(end - start + 1);
        out.offer({u, 0.5f * static_cast<float>(start + end), u, static_cast<float>(start) - 0.5f,
                   u, static_cast<float>(end) + 0.5f, len},
                  0.0f, 1.0f);
      }
    }
  }
}

void scan_rows(const ClassImage& img, const FieldBoundary& boundary, const LineParams& p,
               Collector& out) {
  const int row_step = std::max(1, p.row_step);
  for (int row = img.first_ground_row + row_step / 2; row < img.height; row += row_step) {
    const float v = static_cast<float>(row);
    const ColorClass* line = img.row_ptr(row);
    int pair = 0;
    while (pair < img.width) {
      if (line[pair] != ColorClass::white) {
        ++pair;
        continue;
      }
      const int start = pair;
      while (pair < img.width && line[pair] == ColorClass::white) ++pair;
      const int end = pair - 1;
      // Pixels 2*start .. 2*end+1; their centre is start + end + 0.5.
      const float cu = static_cast<float>(start + end) + 0.5f;
      if (v < boundary_row_at(boundary, cu, img.height)) continue;
      if (field_within(img, start, row, -1, 0, (p.max_edge_gap + 1) / 2) &&
          field_within(img, end, row, 1, 0, (p.max_edge_gap + 1) / 2)) {
        const float len = static_cast<float>(2 * (end - start + 1));
        out.offer({cu, v, static_cast<float>(2 * start) - 0.5f, v,
                   static_cast<float>(2 * end + 1) + 0.5f, v, len},
                  1.0f, 0.0f);
      }
    }
  }
}

}  // namespace

LineCandidates find_line_candidates(const ClassImage& image, const FieldBoundary& boundary,
                                    const core::CameraModel& camera, const LineParams& params) {
  if (boundary.valid == 0) return {};
  Collector collector(camera, params);
  scan_columns(image, boundary, params, collector);
  scan_rows(image, boundary, params, collector);
  return collector.finish();
}

void remove_lines_in_objects(LineCandidates& lines, const MovingObjectCandidates& objects) {
  std::uint32_t kept = 0;
  for (std::uint32_t i = 0; i < lines.count; ++i) {
    const Pixel& p = lines.points[i].pixel;
    bool inside = false;
    for (std::uint32_t k = 0; k < objects.count && !inside; ++k) {
      const auto& o = objects.candidates[k];
      inside = p.u >= o.u0 && p.u <= o.u1 && p.v >= o.v0 && p.v <= o.v1;
    }
    if (!inside) lines.points[kept++] = lines.points[i];
  }
  lines.count = kept;
}

}  // namespace slat::perception::preprocessing
