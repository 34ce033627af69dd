// Field lines on the ground plane: Hough transform, weighted total least
// squares, gap splitting and merging (thesis §3.2.3).
#include "slat/perception/detection/field_features.hpp"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace slat::perception::detection {
namespace {

double tolerance(const Eigen::Vector2d& p, const LineParams& params) {
  return params.inlier_base_mm + params.inlier_per_mm2 * p.squaredNorm();
}

/// The accumulator over (theta, rho); a point votes once per theta bin.
class Hough {
 public:
  explicit Hough(const LineParams& params)
      : rho_step_(params.hough_rho_step_mm), rho_max_(params.max_range_mm) {
    const auto n_theta = static_cast<std::size_t>(std::ceil(std::numbers::pi / params.hough_theta_step_rad));
    for (std::size_t t = 0; t < n_theta; ++t) {
      const double theta = std::numbers::pi * static_cast<double>(t) / static_cast<double>(n_theta);
      cos_.push_back(std::cos(theta));
      sin_.push_back(std::sin(theta));
    }
    n_rho_ = static_cast<std::size_t>(2.0 * rho_max_ / rho_step_) + 3u;
    votes_.assign(n_theta * n_rho_, 0);
  }

  void vote(const Eigen::Vector2d& p, int weight) {
    for (std::size_t t = 0; t < cos_.size(); ++t) {
      votes_[t * n_rho_ + rho_bin(p.x() * cos_[t] + p.y() * sin_[t])] += weight;
    }
  }

  struct Peak {
    int votes = 0;
    Eigen::Vector2d normal;
    double rho = 0.0;
  };
  /// The bin with the most votes in a window of three rho bins (a line's
  /// points straddle bin borders).
  Peak peak() const {
    Peak best;
    for (std::size_t t = 0; t < cos_.size(); ++t) {
      const int* row = &votes_[t * n_rho_];
      for (std::size_t r = 1; r + 1 < n_rho_; ++r) {
        const int sum = row[r - 1] + row[r] + row[r + 1];
        if (sum > best.votes) {
          best.votes = sum;
          best.normal = {cos_[t], sin_[t]};
          best.rho = static_cast<double>(r) * rho_step_ - rho_max_ - rho_step_;
        }
      }
    }
    return best;
  }

 private:
  std::size_t rho_bin(double rho) const {
    const double clamped = std::clamp(rho, -rho_max_, rho_max_);
    return static_cast<std::size_t>(std::lround((clamped + rho_max_) / rho_step_)) + 1u;
  }

  double rho_step_;
  double rho_max_;
  std::size_t n_rho_ = 0;
  std::vector<double> cos_, sin_;
  std::vector<int> votes_;
};

/// Weighted total least squares: the line through the weighted centroid along
/// the principal direction; far points weigh less (their error grows as r^2).
bool fit_tls(std::span<const Eigen::Vector2d> points, FittedLine& line, const LineParams& params) {
  if (line.inliers.size() < 2) return false;
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  double total = 0.0;
  for (const auto i : line.inliers) {
    const double tol = tolerance(points[i], params);
    const double w = 1.0 / (tol * tol);
    mean += w * points[i];
    total += w;
  }
  mean /= total;
  Eigen::Matrix2d scatter = Eigen::Matrix2d::Zero();
  for (const auto i : line.inliers) {
    const double tol = tolerance(points[i], params);
    const Eigen::Vector2d d = points[i] - mean;
    scatter += d * d.transpose() / (tol * tol);
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(scatter);
  line.point = mean;
  line.direction = eig.eigenvectors().col(1).normalized();
  double lo = 1e18, hi = -1e18;
  for (const auto i : line.inliers) {
    const double t = line.direction.dot(points[i] - mean);
    lo = std::min(lo, t);
    hi = std::max(hi, t);
  }
  line.t0 = lo;
  line.t1 = hi;
  return true;
}

std::vector<std::uint16_t> near_points(std::span<const Eigen::Vector2d> points, const std::vector<char>& active,
                                       const Eigen::Vector2d& normal, double rho, double slack,
                                       const LineParams& params) {
  std::vector<std::uint16_t> out;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!active[i]) continue;
    if (std::abs(normal.dot(points[i]) - rho) <= tolerance(points[i], params) + slack) {
      out.push_back(static_cast<std::uint16_t>(i));
    }
  }
  return out;
}

/// The pieces of a line between gaps wider than the allowed gap at that
/// distance; each piece is refitted.
std::vector<FittedLine> split_at_gaps(std::span<const Eigen::Vector2d> points, const FittedLine& line,
                                      const LineParams& params) {
  const auto along = line.inliers_along(points);
  std::vector<FittedLine> pieces;
  FittedLine piece;
  auto close_piece = [&] {
    if (piece.inliers.size() >= params.min_support && fit_tls(points, piece, params) &&
        piece.length() >= params.min_length_mm) {
      pieces.push_back(piece);
    }
    piece.inliers.clear();
  };
  for (std::size_t k = 0; k < along.size(); ++k) {
    if (k > 0) {
      const Eigen::Vector2d mid = 0.5 * (points[along[k].second] + points[along[k - 1].second]);
      const double max_gap = params.max_gap_base_mm + params.max_gap_per_mm * mid.norm();
      if (along[k].first - along[k - 1].first > max_gap) close_piece();
    }
    piece.inliers.push_back(along[k].second);
  }
  close_piece();
  return pieces;
}

bool collinear_and_close(const FittedLine& a, const FittedLine& b, const LineParams& params) {
  if (std::abs(a.direction.dot(b.direction)) < std::cos(params.merge_angle_rad)) return false;
  if (a.distance(b.a()) > params.merge_distance_mm || a.distance(b.b()) > params.merge_distance_mm) return false;
  // Overlap or gap along a's direction.
  const double s0 = a.direction.dot(b.a() - a.point);
  const double s1 = a.direction.dot(b.b() - a.point);
  const double lo = std::min(s0, s1), hi = std::max(s0, s1);
  const double gap = std::max(lo - a.t1, a.t0 - hi);
  const double max_gap = params.max_gap_base_mm + params.max_gap_per_mm * a.point.norm();
  return gap <= max_gap;
}

void merge_lines(std::span<const Eigen::Vector2d> points, std::vector<FittedLine>& lines,
                 const LineParams& params) {
  for (bool merged = true; merged;) {
    merged = false;
    for (std::size_t i = 0; i < lines.size() && !merged; ++i) {
      for (std::size_t j = i + 1; j < lines.size() && !merged; ++j) {
        if (!collinear_and_close(lines[i], lines[j], params)) continue;
        lines[i].inliers.insert(lines[i].inliers.end(), lines[j].inliers.begin(), lines[j].inliers.end());
        fit_tls(points, lines[i], params);
        lines.erase(lines.begin() + static_cast<std::ptrdiff_t>(j));
        merged = true;
      }
    }
  }
}

}  // namespace

double FittedLine::distance(const Eigen::Vector2d& q) const {
  const Eigen::Vector2d d = q - point;
  return std::abs(d.x() * direction.y() - d.y() * direction.x());
}

std::vector<std::pair<double, std::uint16_t>> FittedLine::inliers_along(std::span<const Eigen::Vector2d> points) const {
  std::vector<std::pair<double, std::uint16_t>> along;
  along.reserve(inliers.size());
  for (const auto i : inliers) along.emplace_back(direction.dot(points[i] - point), i);
  std::sort(along.begin(), along.end());
  return along;
}

std::vector<FittedLine> fit_lines(std::span<const Eigen::Vector2d> points, const LineParams& params) {
  std::vector<FittedLine> lines;
  std::vector<char> active(points.size(), 0);
  Hough hough(params);
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (points[i].norm() > params.max_range_mm) continue;
    active[i] = 1;
    hough.vote(points[i], 1);
  }
  // Each round takes the strongest line and removes its points, so a line's
  // points cannot also make a second, slightly rotated peak.
  const std::size_t max_rounds = 2u * params.max_lines + 4u;
  for (std::size_t round = 0; round < max_rounds && lines.size() < params.max_lines; ++round) {
    const auto peak = hough.peak();
    if (peak.votes < static_cast<int>(params.min_support)) break;
    FittedLine line;
    line.inliers = near_points(points, active, peak.normal, peak.rho, params.hough_rho_step_mm, params);
    for (int refine = 0; refine < 2 && fit_tls(points, line, params); ++refine) {
      const Eigen::Vector2d normal(-line.direction.y(), line.direction.x());
      line.inliers = near_points(points, active, normal, normal.dot(line.point), 0.0, params);
    }
    if (line.inliers.size() < 2) {
      // The peak's votes came from points that no longer fit; drop them anyway.
      line.inliers = near_points(points, active, peak.normal, peak.rho, params.hough_rho_step_mm, params);
    }
    for (const auto i : line.inliers) {
      active[i] = 0;
      hough.vote(points[i], -1);
    }
    if (line.inliers.empty()) break;
    if (!fit_tls(points, line, params)) continue;
    for (auto& piece : split_at_gaps(points, line, params)) lines.push_back(std::move(piece));
  }
  merge_lines(points, lines, params);
  return lines;
}

}  // namespace slat::perception::detection
