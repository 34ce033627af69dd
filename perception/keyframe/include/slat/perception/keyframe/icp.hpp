#pragma once
// 2D ICP on a nanoflann k-d tree: registers the current frame's line points
// onto the keyframe's (thesis §4.3). Field lines are sampled where scan
// lines cross them, and the samples fall elsewhere in every frame; a
// point-to-point metric would see that as error and lock onto wrong
// pairings (its fixed points on regularly sampled lines are millimetres
// off). So where the keyframe's points around a neighbour form a line, the
// error of a point is its distance to that line (point-to-line ICP, as
// point-to-plane in 3D); elsewhere it is the distance to the neighbour.
#include <Eigen/Geometry>

#include <cstddef>
#include <limits>
#include <memory>
#include <optional>
#include <span>
#include <vector>

namespace slat::perception::keyframe {

struct IcpParams {
  int max_iterations = 20;
  double max_correspondence_mm = 500;  // pairs further apart do not pull on the transform
  double converged_mm = 0.5;           // stop when the transform moves the points less than this
  double line_neighbourhood_mm = 100;  // beyond this from its neighbour a point is off the line
  double downsample_cell_mm = 50;      // the current frame's points: one per grid cell of this size (0: all)
};

struct IcpResult {
  Eigen::Isometry2d target_from_source = Eigen::Isometry2d::Identity();
  double mean_absolute_error_mm = 0;  // E: mean distance of all source points to the keyframe's lines
  int iterations = 0;
  int source_points = 0;  // after downsampling
  int target_points = 0;
};

/// One point per occupied cell (the first one seen), order kept.
std::vector<Eigen::Vector2d> downsample(std::span<const Eigen::Vector2d> points, double cell_mm);
/// The same as indices into points.
std::vector<std::size_t> downsample_indices(std::span<const Eigen::Vector2d> points, double cell_mm);

/// The keyframe's side of the registration: its points, their k-d tree and,
/// where a point's 6 nearest neighbours form a line, that line's normal.
/// None of it depends on the frame registered onto it, so a gate builds it
/// once when it takes a keyframe and registers every later frame onto the
/// same target. Movable, not copyable (the tree refers to the points).
class IcpTarget {
 public:
  /// At least one point.
  explicit IcpTarget(std::vector<Eigen::Vector2d> points);
  IcpTarget(IcpTarget&&) noexcept;
  IcpTarget& operator=(IcpTarget&&) noexcept;
  ~IcpTarget();

  std::span<const Eigen::Vector2d> points() const;
  std::size_t size() const { return points().size(); }
  /// The line normal at point i, if its neighbourhood is a line.
  const std::optional<Eigen::Vector2d>& normal(std::size_t i) const;

  struct Nearest {
    std::size_t index = 0;
    double squared_distance = 0;
  };
  Nearest nearest(const Eigen::Vector2d& query) const;
  /// The index.size() nearest points, nearest first (the first as the
  /// one-point query finds it); returns how many (fewer when the target holds
  /// fewer points). A finite bound_squared, known to be at least the squared
  /// distance of the index.size()-th nearest point, only speeds the search up.
  std::size_t nearest(const Eigen::Vector2d& query, std::span<std::size_t> index, std::span<double> squared_distance,
                      double bound_squared = std::numeric_limits<double>::infinity()) const;

 private:
  struct Index;
  std::unique_ptr<Index> index_;
};

/// Registers source onto the target from the initial guess. Source must
/// hold at least one point.
IcpResult register_icp(std::span<const Eigen::Vector2d> source, const IcpTarget& target,
                       const Eigen::Isometry2d& initial_guess, const IcpParams& params);

/// The same for a one-off registration: builds the target from its points
/// (both sets must hold at least one point).
IcpResult register_icp(std::span<const Eigen::Vector2d> source, std::span<const Eigen::Vector2d> target,
                       const Eigen::Isometry2d& initial_guess, const IcpParams& params);

/// The registration's other direction: the mean error of the target points
/// target_sample names against the registered source points (source points
/// already moved into the target's frame), the error of each as ICP's (to
/// its nearest source point, along the target point's line normal where the
/// neighbour lies within line_neighbourhood_mm). ICP's own error is blind to
/// what the target has and the source lacks: a landmark that left the view.
/// Both spans must hold at least one element.
double target_to_source_error_mm(const IcpTarget& target, std::span<const std::size_t> target_sample,
                                 std::span<const Eigen::Vector2d> registered_source, const IcpParams& params);

}  // namespace slat::perception::keyframe
