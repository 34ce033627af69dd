// The centre circle: RANSAC with the known radius on the ground points.
#include "slat/perception/detection/field_features.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

namespace slat::perception::detection {
namespace {

double tolerance(const Eigen::Vector2d& p, const CircleParams& params) {
  return params.inlier_base_mm + params.inlier_per_mm2 * p.squaredNorm();
}

/// The curvature of a line's points: r = a + b t + c t^2 fitted to the signed
/// residuals r over the position t along the line; returns c (a circle of
/// radius R gives |c| = 1 / (2R)) and its standard error.
std::pair<double, double> curvature(std::span<const Eigen::Vector2d> points, const FittedLine& line) {
  Eigen::Matrix3d ata = Eigen::Matrix3d::Zero();
  Eigen::Vector3d atr = Eigen::Vector3d::Zero();
  const Eigen::Vector2d normal(-line.direction.y(), line.direction.x());
  const double mid = 0.5 * (line.t0 + line.t1);
  for (const auto i : line.inliers) {
    const Eigen::Vector2d d = points[i] - line.point;
    const double t = line.direction.dot(d) - mid;
    const Eigen::Vector3d row(1.0, t, t * t);
    ata += row * row.transpose();
    atr += row * normal.dot(d);
  }
  if (line.inliers.size() < 5 || std::abs(ata.determinant()) < 1e-12) return {0.0, 1e9};
  const Eigen::Matrix3d inv = ata.inverse();
  const Eigen::Vector3d coef = inv * atr;
  double sse = 0.0;
  for (const auto i : line.inliers) {
    const Eigen::Vector2d d = points[i] - line.point;
    const double t = line.direction.dot(d) - mid;
    const double r = normal.dot(d) - coef.dot(Eigen::Vector3d(1.0, t, t * t));
    sse += r * r;
  }
  const double variance = sse / static_cast<double>(line.inliers.size() - 3);
  return {coef.z(), std::sqrt(variance * inv(2, 2))};
}

}  // namespace

LineShape line_shape(std::span<const Eigen::Vector2d> points, const FittedLine& line, double radius_mm) {
  const auto [c, sigma] = curvature(points, line);
  const double arc = 1.0 / (2.0 * radius_mm);
  if (std::abs(c) > 0.5 * arc && std::abs(c) > 2.0 * sigma) return LineShape::curved;
  if (std::abs(c) + 2.0 * sigma < 0.5 * arc) return LineShape::straight;
  return LineShape::unknown;
}

namespace {

/// The runs of a line's points between gaps much wider than their spacing,
/// each as a line of its own extent: the Hough transform may join an arc of
/// the circle and the end of another line beyond a gap into one line that
/// is long and looks nearly straight, while each run shows what it is.
std::vector<FittedLine> runs_of(std::span<const Eigen::Vector2d> points, const FittedLine& line,
                                const CircleParams& params) {
  const auto along = line.inliers_along(points);
  std::vector<double> spacing;
  for (std::size_t k = 1; k < along.size(); ++k) spacing.push_back(along[k].first - along[k - 1].first);
  double max_gap = params.run_gap_min_mm;
  if (!spacing.empty()) {
    std::nth_element(spacing.begin(), spacing.begin() + static_cast<std::ptrdiff_t>(spacing.size() / 2), spacing.end());
    max_gap = std::max(max_gap, params.run_gap_spacings * spacing[spacing.size() / 2]);
  }
  std::vector<FittedLine> runs;
  for (std::size_t k = 0; k < along.size(); ++k) {
    if (k == 0 || along[k].first - along[k - 1].first > max_gap) {
      FittedLine run;
      run.point = line.point;
      run.direction = line.direction;
      run.t0 = along[k].first;
      runs.push_back(std::move(run));
    }
    runs.back().inliers.push_back(along[k].second);
    runs.back().t1 = along[k].first;
  }
  return runs;
}

/// Which points may support a circle: in range and not on a line that is
/// clearly straight (a circle of the right radius touches every straight
/// line along a chord, so an L corner's two arms would otherwise look like
/// an arc) or long, unless their run of the line is short and clearly bent
/// like the circle.
std::vector<char> eligible_points(std::span<const Eigen::Vector2d> points, std::span<const FittedLine> lines,
                                  const CircleParams& params) {
  std::vector<char> eligible(points.size(), 0);
  for (std::size_t i = 0; i < points.size(); ++i) eligible[i] = points[i].norm() <= params.max_range_mm ? 1 : 0;
  const auto may_be_arc = [&](const FittedLine& l) {
    return l.length() < params.long_line_mm && line_shape(points, l, params.radius_mm) != LineShape::straight;
  };
  for (const auto& line : lines) {
    if (may_be_arc(line)) continue;
    for (const auto& run : runs_of(points, line, params)) {
      // (A run of a few points may pass for curved by chance; requiring
      // min_support points of it gave one more false circle on 500
      // rendered frames, not one fewer.)
      if (run.length() < params.long_line_mm && line_shape(points, run, params.radius_mm) == LineShape::curved) continue;
      for (const auto i : run.inliers) eligible[i] = 0;
    }
  }
  return eligible;
}

std::vector<std::uint16_t> inliers_of(std::span<const Eigen::Vector2d> points, const std::vector<char>& eligible,
                                      const Eigen::Vector2d& centre, const CircleParams& params) {
  std::vector<std::uint16_t> out;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!eligible[i]) continue;
    if (std::abs((points[i] - centre).norm() - params.radius_mm) <= tolerance(points[i], params)) {
      out.push_back(static_cast<std::uint16_t>(i));
    }
  }
  return out;
}

/// Gauss-Newton on the centre for sum (|p - c| - R)^2 with R fixed.
Eigen::Vector2d refine_centre(std::span<const Eigen::Vector2d> points, const std::vector<std::uint16_t>& inliers,
                              Eigen::Vector2d centre, double radius) {
  for (int iteration = 0; iteration < 5; ++iteration) {
    Eigen::Matrix2d jtj = Eigen::Matrix2d::Zero();
    Eigen::Vector2d jtr = Eigen::Vector2d::Zero();
    for (const auto i : inliers) {
      const Eigen::Vector2d d = centre - points[i];
      const double n = d.norm();
      if (n < 1e-6) continue;
      const Eigen::Vector2d j = d / n;  // d residual / d centre
      jtj += j * j.transpose();
      jtr += j * (n - radius);
    }
    if (std::abs(jtj.determinant()) < 1e-9) break;
    centre -= jtj.ldlt().solve(jtr);
  }
  return centre;
}

/// The longest arc of occupied angular bins, bridging single empty bins (a
/// sparse candidate grid): two straight chunks that a circle touches (an L
/// corner's arms) leave a wide gap between them and do not make an arc.
double coverage(std::span<const Eigen::Vector2d> points, const std::vector<std::uint16_t>& inliers,
                const Eigen::Vector2d& centre, double bin_rad) {
  const auto bins = static_cast<std::size_t>(std::ceil(2.0 * std::numbers::pi / bin_rad));
  std::vector<char> occupied(bins, 0);
  for (const auto i : inliers) {
    const Eigen::Vector2d d = points[i] - centre;
    const double angle = std::atan2(d.y(), d.x()) + std::numbers::pi;
    occupied[std::min(bins - 1, static_cast<std::size_t>(angle / bin_rad))] = 1;
  }
  std::size_t best = 0;
  for (std::size_t start = 0; start < bins; ++start) {
    if (!occupied[start]) continue;
    std::size_t end = 0;  // bins after start up to the last occupied one of the run
    for (std::size_t k = 1; k < bins; ++k) {
      if (occupied[(start + k) % bins]) {
        end = k;
      } else if (!occupied[(start + k + 1) % bins]) {
        break;
      }
    }
    best = std::max(best, end + 1);
  }
  return bin_rad * static_cast<double>(best);
}

}  // namespace

std::optional<FittedCircle> fit_circle(std::span<const Eigen::Vector2d> points,
                                       std::span<const FittedLine> lines, const CircleParams& params) {
  const std::vector<char> eligible = eligible_points(points, lines, params);
  std::vector<std::uint16_t> candidates;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (eligible[i]) candidates.push_back(static_cast<std::uint16_t>(i));
  }
  if (candidates.size() < params.min_support) return std::nullopt;
  // Deterministic per call: the same candidates give the same circle.
  std::mt19937 rng(params.seed);
  std::uniform_int_distribution<std::size_t> pick(0, candidates.size() - 1);
  const double r = params.radius_mm;
  Eigen::Vector2d best_centre = Eigen::Vector2d::Zero();
  std::size_t best_support = 0;
  for (std::uint32_t it = 0; it < params.iterations; ++it) {
    const Eigen::Vector2d p = points[candidates[pick(rng)]];
    const Eigen::Vector2d q = points[candidates[pick(rng)]];
    const Eigen::Vector2d chord = q - p;
    const double half = 0.5 * chord.norm();
    // Too close points fix no centre; farther than the diameter fit no circle.
    if (half < 0.15 * r || half >= r) continue;
    const Eigen::Vector2d mid = 0.5 * (p + q);
    const Eigen::Vector2d perp = Eigen::Vector2d(-chord.y(), chord.x()) / (2.0 * half);
    const double h = std::sqrt(r * r - half * half);
    for (const double side : {-1.0, 1.0}) {
      const Eigen::Vector2d centre = mid + side * h * perp;
      const std::size_t support = inliers_of(points, eligible, centre, params).size();
      if (support > best_support) {
        best_support = support;
        best_centre = centre;
      }
    }
  }
  if (best_support < params.min_support) return std::nullopt;
  FittedCircle circle;
  circle.centre = best_centre;
  for (int round = 0; round < 2; ++round) {
    circle.inliers = inliers_of(points, eligible, circle.centre, params);
    circle.centre = refine_centre(points, circle.inliers, circle.centre, r);
  }
  circle.inliers = inliers_of(points, eligible, circle.centre, params);
  circle.coverage_rad = coverage(points, circle.inliers, circle.centre, params.coverage_bin_rad);
  if (circle.inliers.size() < params.min_support || circle.coverage_rad < params.min_coverage_rad) {
    return std::nullopt;
  }
  return circle;
}

}  // namespace slat::perception::detection
