// The field boundary: per scan column the row where the carpet ends, the
// carpet's edge fitted through them, and their convex upper envelope.
#include "slat/perception/preprocessing/preprocessing.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <random>
#include <string>
#include <vector>

namespace slat::perception::preprocessing {

namespace {

struct ColumnPoint {
  float u = 0;
  float v = 0;
};

/// The row where the field ends going up from the bottom: the row that
/// maximises (field rows - non-field rows) below it, so that lines (neutral),
/// a ball or a robot's feet in the field do not end it early while a wall
/// above the carpet does. Field pixels of less than min_field_chroma count
/// as non-field here: the colour table keeps faint green as field, so that
/// the blended edges of lines stay field, but a grey floor beyond the carpet
/// is faint green too. nullopt if the column has too little field.
std::optional<int> field_top_in_column(const ClassImage& image, const YuyvView& frame, int pair, int first_row,
                                       const BoundaryParams& params) {
  int score = 0;
  int best = 0;
  int best_row = image.height;
  for (int row = image.height - 1; row >= first_row; --row) {
    ColorClass c = image.at(pair, row);
    if (c == ColorClass::field) {
      const core::Yuv p = frame.at(2 * pair, row);
      if (chroma(p.u, p.v) < params.min_field_chroma) c = ColorClass::other;
    }
    if (c == ColorClass::field) {
      if (++score > best) {
        best = score;
        best_row = row;
      }
    } else if (c != ColorClass::white) {
      --score;
    }
  }
  if (best < params.min_score) return std::nullopt;
  return best_row;
}

/// A straight carpet edge in the image: v = slope u + offset.
struct EdgeLine {
  float slope = 0;
  float offset = 0;
  float at(float u) const { return slope * u + offset; }
};

/// The boundary of one edge, or of two that meet at a field corner: the
/// field lies below both lines, so the boundary is the lower one (larger v).
struct EdgeModel {
  std::array<EdgeLine, 2> lines{};
  int count = 0;
  float at(float u) const {
    float v = lines[0].at(u);
    for (int i = 1; i < count; ++i) v = std::max(v, lines[static_cast<std::size_t>(i)].at(u));
    return v;
  }
  bool fits(const ColumnPoint& p, float tolerance) const { return std::abs(p.v - at(p.u)) <= tolerance; }
  int inliers(const std::vector<ColumnPoint>& points, float tolerance) const {
    return static_cast<int>(std::count_if(points.begin(), points.end(), [&](const auto& p) { return fits(p, tolerance); }));
  }
};

std::optional<EdgeLine> line_through(const ColumnPoint& a, const ColumnPoint& b) {
  if (a.u == b.u) return std::nullopt;
  const float slope = (b.v - a.v) / (b.u - a.u);
  return EdgeLine{slope, a.v - slope * a.u};
}

/// Least squares v = slope u + offset over the points; keeps `line` when
/// they cannot determine one.
EdgeLine refit(const std::vector<ColumnPoint>& points, EdgeLine line) {
  if (points.size() < 2) return line;
  double su = 0, sv = 0;
  for (const auto& p : points) {
    su += static_cast<double>(p.u);
    sv += static_cast<double>(p.v);
  }
  const double n = static_cast<double>(points.size());
  const double mu = su / n, mv = sv / n;
  double suu = 0, suv = 0;
  for (const auto& p : points) {
    const double du = static_cast<double>(p.u) - mu;
    suu += du * du;
    suv += du * (static_cast<double>(p.v) - mv);
  }
  if (suu < 1e-6) return line;
  const double slope = suv / suu;
  return {static_cast<float>(slope), static_cast<float>(mv - slope * mu)};
}

/// RANSAC over pairs of `candidates` for the line that, added to `base`,
/// makes the model with the most inliers among `points`. The generator has
/// a fixed seed, so that a frame gives the same boundary on every run.
std::pair<EdgeModel, int> best_line(const std::vector<ColumnPoint>& candidates, const std::vector<ColumnPoint>& points,
                                    const EdgeModel& base, const BoundaryParams& params) {
  std::pair<EdgeModel, int> best{base, -1};
  if (candidates.size() < 2) return best;
  std::minstd_rand pick(1);
  for (int i = 0; i < params.fit_iterations; ++i) {
    const auto a = pick() % candidates.size();
    const auto b = pick() % candidates.size();
    const auto line = line_through(candidates[a], candidates[b]);
    if (!line) continue;
    EdgeModel model = base;
    model.lines[static_cast<std::size_t>(model.count++)] = *line;
    const int score = model.inliers(points, params.fit_tolerance_px);
    if (score > best.second) best = {model, score};
  }
  return best;
}

/// Refits every line of the model to the inliers where it is the boundary.
EdgeModel refined(const EdgeModel& model, const std::vector<ColumnPoint>& points, float tolerance) {
  EdgeModel out = model;
  for (int i = 0; i < model.count; ++i) {
    const EdgeLine& line = model.lines[static_cast<std::size_t>(i)];
    std::vector<ColumnPoint> own;
    for (const auto& p : points) {
      if (model.fits(p, tolerance) && line.at(p.u) >= model.at(p.u)) own.push_back(p);
    }
    out.lines[static_cast<std::size_t>(i)] = refit(own, line);
  }
  return out;
}

/// The carpet's edge through the columns' field tops: one line, or two at a
/// field corner. Robust, because both kinds of outlier are common: columns
/// below the edge (a robot, a ball or a post in front of it) and columns
/// above it (clutter beyond the carpet that the colour table takes for
/// field). A second line is taken only when it explains clearly more
/// columns, and it can only lower the boundary, so clutter above the edge
/// cannot make it.
EdgeModel fit_edge(const std::vector<ColumnPoint>& points, const BoundaryParams& params) {
  const float tolerance = params.fit_tolerance_px;
  auto [one, one_score] = best_line(points, points, EdgeModel{}, params);
  one = refined(one, points, tolerance);
  one_score = one.inliers(points, tolerance);
  std::vector<ColumnPoint> below;
  for (const auto& p : points) {
    if (p.v - one.at(p.u) > tolerance) below.push_back(p);
  }
  auto [two, two_score] = best_line(below, points, one, params);
  if (two_score < one_score + params.second_line_min_gain) return one;
  return refined(two, points, tolerance);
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

FieldBoundary find_field_boundary(const ClassImage& image, const YuyvView& frame, const core::CameraModel& camera,
                                  const BoundaryParams& params) {
  if (frame.width != 2 * image.width || frame.height != image.height || !frame.valid()) {
    throw FrameError("field boundary: the frame (" + std::to_string(frame.width) + "x" + std::to_string(frame.height) +
                     ") is not the one the class image (" + std::to_string(2 * image.width) + "x" +
                     std::to_string(image.height) + ") was made of");
  }
  FieldBoundary out;
  const int frame_width = image.width * 2;
  const int step = std::max({2, params.column_step,
                             (frame_width + static_cast<int>(FieldBoundary::kMaxPoints) - 1) /
                                 static_cast<int>(FieldBoundary::kMaxPoints)});
  const int columns = std::min(static_cast<int>(FieldBoundary::kMaxPoints), frame_width / step);
  std::vector<ColumnPoint> found;
  found.reserve(static_cast<std::size_t>(columns));
  std::vector<int> first_rows(static_cast<std::size_t>(columns));
  for (int k = 0; k < columns; ++k) {
    const int u = step / 2 + k * step;
    // The field lies on the ground: start at the horizon of this column.
    int first = image.first_ground_row;
    if (const auto h = camera.horizon()) {
      if (const auto hv = h->v_at(u)) first = std::max(first, static_cast<int>(std::ceil(*hv)));
    }
    first = std::clamp(first, 0, image.height);
    first_rows[static_cast<std::size_t>(k)] = first;
    if (const auto top = field_top_in_column(image, frame, u / 2, first, params)) {
      found.push_back({static_cast<float>(u), static_cast<float>(*top)});
    }
  }
  out.count = static_cast<std::uint32_t>(columns);
  for (int k = 0; k < columns; ++k) {
    out.points[static_cast<std::size_t>(k)] = {static_cast<float>(step / 2 + k * step),
                                               static_cast<float>(image.height)};
  }
  if (static_cast<int>(found.size()) < params.min_columns) return out;
  // The fit tells the clutter, columns above the edge; the boundary is the
  // convex envelope of the others, which bridges the stretches that robots
  // in front of the edge hide as the edge runs behind them (a straight line
  // through the visible rest would cut a robot standing at a hidden corner).
  // The envelope takes the upper ones of the edge's inliers, so it may lie
  // envelope_above_fit_px above the fitted line, which averages them.
  const EdgeModel edge = fit_edge(found, params);
  std::vector<ColumnPoint> kept;
  for (const auto& p : found) {
    if (edge.at(p.u) - p.v <= params.envelope_above_fit_px) kept.push_back(p);
  }
  if (static_cast<int>(kept.size()) < params.min_columns) return out;
  const std::vector<ColumnPoint> hull = upper_envelope(kept);
  out.valid = 1;
  for (int k = 0; k < columns; ++k) {
    Pixel& p = out.points[static_cast<std::size_t>(k)];
    if (p.u >= hull.front().u && p.u <= hull.back().u) {
      p.v = interpolate(hull, p.u);
    } else if (p.u >= found.front().u && p.u <= found.back().u) {
      // Clutter at the image's side: the field reaches there, up to the edge.
      p.v = std::clamp(edge.at(p.u), static_cast<float>(first_rows[static_cast<std::size_t>(k)]),
                       static_cast<float>(image.height));
    }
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
