#include "slat/perception/preprocessing/preprocessing.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace slat::perception::preprocessing {

namespace {

struct ColumnPoint {
  float u = 0;
  float v = 0;
};

/// The row where the field ends going up from the bottom: the row that
/// maximises (field rows - non-field rows) below it, so that lines (neutral),
/// a ball or a robot's feet in the field do not end it early while a wall
/// above the carpet does. nullopt if the column has too little field.
std::optional<int> field_top_in_column(const ClassImage& image, int pair, int first_row,
                                       int min_score) {
  int score = 0;
  int best = 0;
  int best_row = image.height;
  for (int row = image.height - 1; row >= first_row; --row) {
    const ColorClass c = image.at(pair, row);
    if (c == ColorClass::field) {
      if (++score > best) {
        best = score;
        best_row = row;
      }
    } else if (c != ColorClass::white) {
      --score;
    }
  }
  if (best < min_score) return std::nullopt;
  return best_row;
}

/// Drops points much higher than the median of their neighbours.
std::vector<ColumnPoint> drop_spikes(const std::vector<ColumnPoint>& points, float spike_px) {
  std::vector<ColumnPoint> kept;
  kept.reserve(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    std::array<float, 4> around{};
    std::size_t n = 0;
    for (std::size_t j = (i >= 2 ? i - 2 : 0); j <= std::min(points.size() - 1, i + 2); ++j) {
      if (j != i) around[n++] = points[j].v;
    }
    if (n >= 2) {
      // Insertion sort of at most four values.
      for (std::size_t a = 1; a < n; ++a) {
        for (std::size_t b = a; b > 0 && around[b - 1] > around[b]; --b) std::swap(around[b - 1], around[b]);
      }
      const float median = around[n / 2];
      if (points[i].v < median - spike_px) continue;
    }
    kept.push_back(points[i]);
  }
  return kept;
}

/// The upper envelope (smallest v) that is convex as the field is: Andrew's
/// monotone chain on points sorted by u.
std::vector<ColumnPoint> upper_envelope(const std::vector<ColumnPoint>& points) {
  std::vector<ColumnPoint> hull;
  for (const ColumnPoint& p : points) {
    while (hull.size() >= 2) {
      const ColumnPoint& a = hull[hull.size() - 2];
      const ColumnPoint& b = hull.back();
      const float cross = (b.u - a.u) * (p.v - a.v) - (b.v - a.v) * (p.u - a.u);
      if (cross > 0) break;  // b stays above the chord a-p
      hull.pop_back();
    }
    hull.push_back(p);
  }
  return hull;
}

float interpolate(const std::vector<ColumnPoint>& hull, float u) {
  for (std::size_t i = 1; i < hull.size(); ++i) {
    if (u <= hull[i].u) {
      const float t = (u - hull[i - 1].u) / std::max(1e-6f, hull[i].u - hull[i - 1].u);
      return hull[i - 1].v + t * (hull[i].v - hull[i - 1].v);
    }
  }
  return hull.back().v;
}

}  // namespace

FieldBoundary find_field_boundary(const ClassImage& image, const core::CameraModel& camera,
                                  const BoundaryParams& params) {
  FieldBoundary out;
  const int frame_width = image.width * 2;
  const int step = std::max({2, params.column_step,
                             (frame_width + static_cast<int>(FieldBoundary::kMaxPoints) - 1) /
                                 static_cast<int>(FieldBoundary::kMaxPoints)});
  const int columns = std::min(static_cast<int>(FieldBoundary::kMaxPoints), frame_width / step);
  std::vector<ColumnPoint> found;
  found.reserve(static_cast<std::size_t>(columns));
  for (int k = 0; k < columns; ++k) {
    const int u = step / 2 + k * step;
    // The field lies on the ground: start at the horizon of this column.
    int first = image.first_ground_row;
    if (const auto h = camera.horizon()) {
      if (const auto hv = h->v_at(u)) first = std::max(first, static_cast<int>(std::ceil(*hv)));
    }
    first = std::clamp(first, 0, image.height);
    if (const auto top = field_top_in_column(image, u / 2, first, params.min_score)) {
      found.push_back({static_cast<float>(u), static_cast<float>(*top)});
    }
  }
  out.count = static_cast<std::uint32_t>(columns);
  for (int k = 0; k < columns; ++k) {
    out.points[static_cast<std::size_t>(k)] = {static_cast<float>(step / 2 + k * step),
                                               static_cast<float>(image.height)};
  }
  if (static_cast<int>(found.size()) < params.min_columns) return out;
  const std::vector<ColumnPoint> hull = upper_envelope(drop_spikes(found, params.spike_px));
  if (hull.empty()) return out;
  out.valid = 1;
  const float u_first = hull.front().u;
  const float u_last = hull.back().u;
  for (int k = 0; k < columns; ++k) {
    Pixel& p = out.points[static_cast<std::size_t>(k)];
    if (p.u >= u_first && p.u <= u_last) p.v = interpolate(hull, p.u);
  }
  return out;
}

float boundary_row_at(const FieldBoundary& boundary, float u, int image_height) {
  if (boundary.valid == 0 || boundary.count == 0) return static_cast<float>(image_height);
  const auto& pts = boundary.points;
  const std::size_t n = boundary.count;
  if (u <= pts[0].u) return pts[0].v;
  for (std::size_t i = 1; i < n; ++i) {
    if (u <= pts[i].u) {
      const float t = (u - pts[i - 1].u) / std::max(1e-6f, pts[i].u - pts[i - 1].u);
      return pts[i - 1].v + t * (pts[i].v - pts[i - 1].v);
    }
  }
  return pts[n - 1].v;
}

}  // namespace slat::perception::preprocessing
