#include "slat/perception/keyframe/icp.hpp"

#include <Eigen/Eigenvalues>
#include <nanoflann.hpp>

#include <algorithm>
#include <array>
#include <optional>

#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <utility>

namespace slat::perception::keyframe {

// IcpTarget::Index holds these, so they are not in the anonymous namespace
// (a class of external linkage may not have members of internal-linkage
// types: -Wsubobject-linkage in the unity build).
namespace detail {

/// nanoflann's view of a point set.
struct PointCloud {
  std::span<const Eigen::Vector2d> points;
  std::size_t kdtree_get_point_count() const { return points.size(); }
  double kdtree_get_pt(std::size_t i, std::size_t dim) const { return points[i][static_cast<Eigen::Index>(dim)]; }
  template <class Box>
  bool kdtree_get_bbox(Box&) const {
    return false;
  }
};

using KdTree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, PointCloud>, PointCloud, 2,
                                                   std::size_t>;

}  // namespace detail

using detail::KdTree;
using detail::PointCloud;

namespace {

/// nanoflann::KNNResultSet, but its worst distance starts at a bound instead
/// of the largest double: the tree search then prunes every branch beyond it
/// from the start. With a bound above the kth nearest distance it finds what
/// the unbounded search finds, in the same order (the same traversal, less of
/// it: the branches left out hold no point nearer than the bound).
class BoundedKnnResult {
 public:
  using DistanceType = double;
  using IndexType = std::size_t;
  using CountType = std::size_t;
  BoundedKnnResult(std::size_t* indices, double* dists, std::size_t capacity, double bound_squared)
      : indices_(indices), dists_(dists), capacity_(capacity) {
    dists_[capacity_ - 1] = bound_squared;
  }
  std::size_t size() const { return count_; }
  bool full() const { return count_ == capacity_; }
  double worstDist() const { return dists_[capacity_ - 1]; }
  bool addPoint(double dist, std::size_t index) {  // as nanoflann::KNNResultSet::addPoint
    std::size_t i = count_;
    for (; i > 0; --i) {
      if (dists_[i - 1] > dist) {
        if (i < capacity_) {
          dists_[i] = dists_[i - 1];
          indices_[i] = indices_[i - 1];
        }
      } else {
        break;
      }
    }
    if (i < capacity_) {
      dists_[i] = dist;
      indices_[i] = index;
    }
    if (count_ < capacity_) ++count_;
    return true;
  }

 private:
  std::size_t* indices_;
  double* dists_;
  std::size_t capacity_;
  std::size_t count_ = 0;
};

/// Where the keyframe's points around point i (its 6 nearest neighbours)
/// form a line, that line's normal.
std::vector<std::optional<Eigen::Vector2d>> line_normals(std::span<const Eigen::Vector2d> points, const KdTree& tree) {
  constexpr std::size_t kNeighbours = 6;
  std::vector<std::optional<Eigen::Vector2d>> normals(points.size());
  if (points.size() < 3) return normals;
  std::array<std::size_t, kNeighbours> index{};
  std::array<double, kNeighbours> squared{};
  for (std::size_t i = 0; i < points.size(); ++i) {
    const std::size_t found = tree.knnSearch(points[i].data(), kNeighbours, index.data(), squared.data());
    if (found < 3) continue;
    Eigen::Vector2d mean = Eigen::Vector2d::Zero();
    for (std::size_t k = 0; k < found; ++k) mean += points[index[k]];
    mean /= static_cast<double>(found);
    Eigen::Matrix2d scatter = Eigen::Matrix2d::Zero();
    for (std::size_t k = 0; k < found; ++k) {
      const Eigen::Vector2d d = points[index[k]] - mean;
      scatter += d * d.transpose();
    }
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eigen(scatter);
    constexpr double kLineLike = 0.05;  // spread across the line / along it
    if (eigen.eigenvalues()(0) <= kLineLike * eigen.eigenvalues()(1)) normals[i] = eigen.eigenvectors().col(0);
  }
  return normals;
}

/// A source point's error against its neighbour: along the normal where the
/// neighbour lies on a line, else the full offset.
struct Residual {
  Eigen::Vector2d offset;                // moved point - neighbour
  std::optional<Eigen::Vector2d> normal;
  double magnitude() const { return normal ? std::abs(offset.dot(*normal)) : offset.norm(); }
};

/// The nearest keyframe point of each source point through the iterations.
/// ICP moves the source points less and less, and the k-d tree need not be
/// asked again while its answer must lie among the kCandidates points nearest
/// to where it was last asked: if the nearest was d1 away there and every
/// point outside the candidates at least dk, then after a move by delta the
/// nearest candidate is at most d1 + delta away and every other point at least
/// dk - delta, so while d1 + 2 delta < dk the nearest point is the nearest
/// candidate. Where two candidates at different places are exactly as near,
/// the tree is asked (it breaks the tie its own way). When the tree is asked, the farthest of
/// the last candidates (or of the previous source point's) bounds its search.
/// So the neighbours are exactly the tree's; only the work that cannot change
/// them is saved.
class NeighbourCache {
 public:
  NeighbourCache(const IcpTarget& target, std::size_t source_points) : target_(target), known_(source_points) {}

  IcpTarget::Nearest nearest(std::size_t source_index, const Eigen::Vector2d& moved) {
    auto& k = known_[source_index];
    double bound = std::numeric_limits<double>::infinity();
    if (k.count > 0) {
      const double moved_squared = (moved - k.queried_at).squaredNorm();
      if (moved_squared < k.first_slack_squared) {  // still the first candidate
        return {k.candidates[0], (moved - target_.points()[k.candidates[0]]).squaredNorm()};
      }
      const auto candidate = nearest_candidate(k, moved);
      if (moved_squared < k.slack_squared && candidate.unique) return candidate.nearest;
      bound = candidate.farthest_squared;
    } else if (source_index > 0 && known_[source_index - 1].count > 0) {
      bound = nearest_candidate(known_[source_index - 1], moved).farthest_squared;
    }
    std::array<double, kCandidates> squared{};
    k.count = target_.nearest(moved, k.candidates, squared, bound);
    k.queried_at = moved;
    // d1 + 2 delta < dk, less a margin far above the rounding of the
    // distances (field-sized, in mm): delta^2 < slack^2 with
    // slack = (dk - d1 - margin) / 2. And the same with the second nearest d2
    // for the first candidate to stay the nearest.
    const auto slack_squared = [&](double outside_squared) {
      const double outside = std::sqrt(outside_squared);
      const double margin = 1e-6 + 1e-9 * (outside + moved.norm());
      const double slack = (outside - std::sqrt(squared[0]) - margin) / 2;
      return slack > 0 ? slack * slack : -1.0;
    };
    constexpr double kAll = std::numeric_limits<double>::infinity();
    const bool all = k.count < kCandidates || target_.size() <= kCandidates;  // the candidates are all the points
    const double outside_squared = all ? kAll : squared[kCandidates - 1];
    k.slack_squared = all ? kAll : slack_squared(outside_squared);
    // The first candidate stays the nearest up to the nearest point elsewhere
    // (keyframes repeat points: a copy of it is as good, see same_point).
    std::size_t other = 1;
    while (other < k.count && same_point(k.candidates[other], k.candidates[0])) ++other;
    k.first_slack_squared = other < k.count ? slack_squared(squared[other])
                                            : (all ? kAll : slack_squared(outside_squared));
    return {k.candidates[0], squared[0]};
  }

 private:
  static constexpr std::size_t kCandidates = 3;
  struct Known {
    Eigen::Vector2d queried_at = Eigen::Vector2d::Zero();
    std::array<std::size_t, kCandidates> candidates{};
    std::size_t count = 0;      // 0: not asked yet
    double slack_squared = -1;        // moved less than this (squared) from queried_at, a candidate is the nearest
    double first_slack_squared = -1;  // and the first one
  };

  struct Candidate {
    IcpTarget::Nearest nearest;
    bool unique = true;           // no other candidate exactly as near
    double farthest_squared = 0;  // of the candidates: at least the kth nearest distance of any point
  };
  Candidate nearest_candidate(const Known& k, const Eigen::Vector2d& moved) const {
    Candidate c;
    c.nearest = {k.candidates[0], (moved - target_.points()[k.candidates[0]]).squaredNorm()};
    c.farthest_squared = c.nearest.squared_distance;
    for (std::size_t i = 1; i < k.count; ++i) {
      const double squared = (moved - target_.points()[k.candidates[i]]).squaredNorm();
      c.farthest_squared = std::max(c.farthest_squared, squared);
      if (squared < c.nearest.squared_distance) {
        c.nearest = {k.candidates[i], squared};
        c.unique = true;
      } else if (squared == c.nearest.squared_distance && !same_point(k.candidates[i], c.nearest.index)) {
        c.unique = false;
      }
    }
    return c;
  }

  /// Copies of one point (keyframes have them) are interchangeable: the same
  /// offset, and the same normal (computed from the same neighbours).
  bool same_point(std::size_t a, std::size_t b) const { return target_.points()[a] == target_.points()[b]; }

  const IcpTarget& target_;
  std::vector<Known> known_;
};

Residual residual_of(const Eigen::Vector2d& moved, const IcpTarget::Nearest& n, const IcpTarget& target,
                     const IcpParams& params) {
  Residual r{moved - target.points()[n.index], target.normal(n.index)};
  if (std::sqrt(n.squared_distance) > params.line_neighbourhood_mm) r.normal.reset();
  return r;
}

/// One Gauss-Newton step for (tx, ty, theta) about the origin, from the
/// point-to-line and point-to-point rows of the pairs.
Eigen::Isometry2d solve_step(const std::vector<Eigen::Vector2d>& moved, const std::vector<Residual>& residuals) {
  // J^T J summed element by element over its upper triangle (the same sums
  // as J^T J += j j^T, a third less work; the products commute exactly).
  std::array<double, 6> upper{};  // (0,0) (0,1) (0,2) (1,1) (1,2) (2,2)
  Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
  const auto add_row = [&](const Eigen::Vector3d& j, double error) {
    upper[0] += j(0) * j(0);
    upper[1] += j(0) * j(1);
    upper[2] += j(0) * j(2);
    upper[3] += j(1) * j(1);
    upper[4] += j(1) * j(2);
    upper[5] += j(2) * j(2);
    rhs -= j * error;
  };
  for (std::size_t i = 0; i < moved.size(); ++i) {
    const Eigen::Vector2d perp(-moved[i].y(), moved[i].x());  // d(R p)/d theta at theta = 0
    if (const auto& n = residuals[i].normal) {
      add_row({n->x(), n->y(), n->dot(perp)}, residuals[i].offset.dot(*n));
    } else {
      add_row({1, 0, perp.x()}, residuals[i].offset.x());
      add_row({0, 1, perp.y()}, residuals[i].offset.y());
    }
  }
  Eigen::Matrix3d normal_matrix;
  normal_matrix << upper[0], upper[1], upper[2], upper[1], upper[3], upper[4], upper[2], upper[4], upper[5];
  const Eigen::Vector3d delta = normal_matrix.ldlt().solve(rhs);
  Eigen::Isometry2d step = Eigen::Isometry2d::Identity();
  if (!delta.allFinite()) return step;
  step.linear() = Eigen::Rotation2Dd(delta.z()).toRotationMatrix();
  step.translation() = delta.head<2>();
  return step;
}

/// How far a step moves points about 1 m away: translation plus the arc of
/// the rotation.
double step_size_mm(const Eigen::Isometry2d& step) {
  constexpr double kLeverMm = 1000;
  const double angle = std::atan2(step.linear()(1, 0), step.linear()(0, 0));
  return step.translation().norm() + std::abs(angle) * kLeverMm;
}

}  // namespace

std::vector<std::size_t> downsample_indices(std::span<const Eigen::Vector2d> points, double cell_mm) {
  std::vector<std::size_t> kept;
  kept.reserve(points.size());
  if (cell_mm <= 0) {
    for (std::size_t i = 0; i < points.size(); ++i) kept.push_back(i);
    return kept;
  }
  // The occupied cells in one open-addressing table at most half full: one
  // allocation per call instead of a node per cell (std::unordered_set).
  struct Slot {
    std::uint64_t key = 0;
    bool used = false;
  };
  std::size_t capacity = 16;
  while (capacity < 2 * points.size()) capacity *= 2;
  const std::size_t mask = capacity - 1;
  std::vector<Slot> occupied(capacity);
  for (std::size_t i = 0; i < points.size(); ++i) {
    const auto ix = static_cast<std::int32_t>(std::floor(points[i].x() / cell_mm));
    const auto iy = static_cast<std::int32_t>(std::floor(points[i].y() / cell_mm));
    const std::uint64_t key = (static_cast<std::uint64_t>(static_cast<std::uint32_t>(ix)) << 32) |
                              static_cast<std::uint32_t>(iy);
    std::uint64_t h = key;  // splitmix64's finaliser
    h = (h ^ (h >> 30)) * 0xbf58476d1ce4e5b9ULL;
    h = (h ^ (h >> 27)) * 0x94d049bb133111ebULL;
    h ^= h >> 31;
    std::size_t slot = static_cast<std::size_t>(h) & mask;
    while (occupied[slot].used && occupied[slot].key != key) slot = (slot + 1) & mask;
    if (occupied[slot].used) continue;  // the cell has its point
    occupied[slot] = {key, true};
    kept.push_back(i);
  }
  return kept;
}

std::vector<Eigen::Vector2d> downsample(std::span<const Eigen::Vector2d> points, double cell_mm) {
  std::vector<Eigen::Vector2d> kept;
  const auto indices = downsample_indices(points, cell_mm);
  kept.reserve(indices.size());
  for (const auto i : indices) kept.push_back(points[i]);
  return kept;
}

struct IcpTarget::Index {
  explicit Index(std::vector<Eigen::Vector2d> p)
      : points(std::move(p)), cloud{points}, tree(2, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(10)),
        normals(line_normals(points, tree)) {}
  std::vector<Eigen::Vector2d> points;
  PointCloud cloud;  // refers to points, the tree to cloud: an Index never moves
  KdTree tree;
  std::vector<std::optional<Eigen::Vector2d>> normals;
};

IcpTarget::IcpTarget(std::vector<Eigen::Vector2d> points) {
  if (points.empty()) throw std::invalid_argument("IcpTarget: an empty point set");
  index_ = std::make_unique<Index>(std::move(points));
}
IcpTarget::IcpTarget(IcpTarget&&) noexcept = default;
IcpTarget& IcpTarget::operator=(IcpTarget&&) noexcept = default;
IcpTarget::~IcpTarget() = default;

std::span<const Eigen::Vector2d> IcpTarget::points() const { return index_->points; }

const std::optional<Eigen::Vector2d>& IcpTarget::normal(std::size_t i) const { return index_->normals[i]; }

IcpTarget::Nearest IcpTarget::nearest(const Eigen::Vector2d& query) const {
  Nearest n;
  index_->tree.knnSearch(query.data(), 1, &n.index, &n.squared_distance);
  return n;
}

std::size_t IcpTarget::nearest(const Eigen::Vector2d& query, std::span<std::size_t> index,
                               std::span<double> squared_distance, double bound_squared) const {
  if (index.size() != squared_distance.size() || index.empty()) {
    throw std::invalid_argument("IcpTarget::nearest: index and distance spans of one size, not empty");
  }
  const std::size_t wanted = std::min(index.size(), size());
  if (std::isfinite(bound_squared)) {
    // Strictly beyond the bound, so that a point exactly at it is still found.
    BoundedKnnResult result(index.data(), squared_distance.data(), index.size(),
                            bound_squared * (1 + 1e-9) + 1e-9);
    index_->tree.findNeighbors(result, query.data(), nanoflann::SearchParams());
    if (result.size() == wanted) return wanted;  // else the bound was too tight: search unbounded
  }
  return index_->tree.knnSearch(query.data(), index.size(), index.data(), squared_distance.data());
}

IcpResult register_icp(std::span<const Eigen::Vector2d> source, const IcpTarget& target,
                       const Eigen::Isometry2d& initial_guess, const IcpParams& params) {
  if (source.empty()) throw std::invalid_argument("register_icp: an empty point set");
  IcpResult result;
  result.source_points = static_cast<int>(source.size());
  result.target_points = static_cast<int>(target.size());
  result.target_from_source = initial_guess;
  NeighbourCache neighbours(target, source.size());
  std::vector<Eigen::Vector2d> moved;
  std::vector<Residual> residuals;
  moved.reserve(source.size());
  residuals.reserve(source.size());
  for (int iteration = 0; iteration < params.max_iterations; ++iteration) {
    moved.clear();
    residuals.clear();
    for (std::size_t i = 0; i < source.size(); ++i) {
      const Eigen::Vector2d m = result.target_from_source * source[i];
      const auto r = residual_of(m, neighbours.nearest(i, m), target, params);
      if (r.offset.norm() > params.max_correspondence_mm) continue;
      moved.push_back(m);
      residuals.push_back(r);
    }
    if (moved.size() < 3) break;  // too little left to pull the transform
    const Eigen::Isometry2d step = solve_step(moved, residuals);
    result.target_from_source = step * result.target_from_source;
    result.iterations = iteration + 1;
    if (step_size_mm(step) < params.converged_mm) break;
  }
  double error_sum = 0;
  for (std::size_t i = 0; i < source.size(); ++i) {
    const Eigen::Vector2d m = result.target_from_source * source[i];
    error_sum += residual_of(m, neighbours.nearest(i, m), target, params).magnitude();
  }
  result.mean_absolute_error_mm = error_sum / static_cast<double>(source.size());
  return result;
}

IcpResult register_icp(std::span<const Eigen::Vector2d> source, std::span<const Eigen::Vector2d> target,
                       const Eigen::Isometry2d& initial_guess, const IcpParams& params) {
  if (source.empty() || target.empty()) throw std::invalid_argument("register_icp: an empty point set");
  return register_icp(source, IcpTarget({target.begin(), target.end()}), initial_guess, params);
}

double target_to_source_error_mm(const IcpTarget& target, std::span<const std::size_t> target_sample,
                                 std::span<const Eigen::Vector2d> registered_source, const IcpParams& params) {
  if (target_sample.empty() || registered_source.empty()) {
    throw std::invalid_argument("target_to_source_error_mm: an empty point set");
  }
  const PointCloud cloud{registered_source};
  const KdTree tree(2, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(10));
  double error_sum = 0;
  for (const auto i : target_sample) {
    const Eigen::Vector2d& point = target.points()[i];
    std::size_t nearest = 0;
    double squared = 0;
    tree.knnSearch(point.data(), 1, &nearest, &squared);
    const Eigen::Vector2d offset = registered_source[nearest] - point;
    const auto& normal = target.normal(i);
    const bool on_line = normal && std::sqrt(squared) <= params.line_neighbourhood_mm;
    error_sum += on_line ? std::abs(offset.dot(*normal)) : offset.norm();
  }
  return error_sum / static_cast<double>(target_sample.size());
}

}  // namespace slat::perception::keyframe
