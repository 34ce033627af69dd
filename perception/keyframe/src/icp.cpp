#include "slat/perception/keyframe/icp.hpp"

#include <Eigen/Eigenvalues>
#include <nanoflann.hpp>

#include <array>
#include <optional>

#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <unordered_set>
#include <utility>

namespace slat::perception::keyframe {
namespace {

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

Residual residual_of(const Eigen::Vector2d& moved, const IcpTarget& target, const IcpParams& params) {
  const auto n = target.nearest(moved);
  Residual r{moved - target.points()[n.index], target.normal(n.index)};
  if (std::sqrt(n.squared_distance) > params.line_neighbourhood_mm) r.normal.reset();
  return r;
}

/// One Gauss-Newton step for (tx, ty, theta) about the origin, from the
/// point-to-line and point-to-point rows of the pairs.
Eigen::Isometry2d solve_step(const std::vector<Eigen::Vector2d>& moved, const std::vector<Residual>& residuals) {
  Eigen::Matrix3d normal_matrix = Eigen::Matrix3d::Zero();
  Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
  const auto add_row = [&](const Eigen::Vector3d& jacobian, double error) {
    normal_matrix += jacobian * jacobian.transpose();
    rhs -= jacobian * error;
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

std::vector<Eigen::Vector2d> downsample(std::span<const Eigen::Vector2d> points, double cell_mm) {
  if (cell_mm <= 0) return {points.begin(), points.end()};
  std::vector<Eigen::Vector2d> kept;
  std::unordered_set<std::uint64_t> occupied;
  for (const auto& p : points) {
    const auto ix = static_cast<std::int32_t>(std::floor(p.x() / cell_mm));
    const auto iy = static_cast<std::int32_t>(std::floor(p.y() / cell_mm));
    const std::uint64_t key = (static_cast<std::uint64_t>(static_cast<std::uint32_t>(ix)) << 32) |
                              static_cast<std::uint32_t>(iy);
    if (occupied.insert(key).second) kept.push_back(p);
  }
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

IcpResult register_icp(std::span<const Eigen::Vector2d> source, const IcpTarget& target,
                       const Eigen::Isometry2d& initial_guess, const IcpParams& params) {
  if (source.empty()) throw std::invalid_argument("register_icp: an empty point set");
  IcpResult result;
  result.source_points = static_cast<int>(source.size());
  result.target_points = static_cast<int>(target.size());
  result.target_from_source = initial_guess;
  std::vector<Eigen::Vector2d> moved;
  std::vector<Residual> residuals;
  moved.reserve(source.size());
  residuals.reserve(source.size());
  for (int iteration = 0; iteration < params.max_iterations; ++iteration) {
    moved.clear();
    residuals.clear();
    for (const auto& p : source) {
      const Eigen::Vector2d m = result.target_from_source * p;
      const auto r = residual_of(m, target, params);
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
  for (const auto& p : source) error_sum += residual_of(result.target_from_source * p, target, params).magnitude();
  result.mean_absolute_error_mm = error_sum / static_cast<double>(source.size());
  return result;
}

IcpResult register_icp(std::span<const Eigen::Vector2d> source, std::span<const Eigen::Vector2d> target,
                       const Eigen::Isometry2d& initial_guess, const IcpParams& params) {
  if (source.empty() || target.empty()) throw std::invalid_argument("register_icp: an empty point set");
  return register_icp(source, IcpTarget({target.begin(), target.end()}), initial_guess, params);
}

}  // namespace slat::perception::keyframe
