#include "slat/perception/keyframe/stationary_objects.hpp"

#include <cmath>
#include <limits>
#include <utility>

#include "slat/perception/keyframe/entropy.hpp"

namespace slat::perception::keyframe {
namespace {

std::vector<Eigen::Vector2d> sampled(std::span<const RobotPoint> points, double max_range_mm, double cell_mm) {
  std::vector<Eigen::Vector2d> raw;
  raw.reserve(points.size());
  const double max_squared = max_range_mm > 0 ? max_range_mm * max_range_mm : std::numeric_limits<double>::infinity();
  for (const auto& p : points) {
    if (p.vec().squaredNorm() <= max_squared) raw.push_back(p.vec());
  }
  return downsample(raw, cell_mm);
}

StationaryObjectTerm from_similarity(double s) {
  StationaryObjectTerm term;
  term.similarity = s;
  term.p_current = 0.5 * (1.0 - s);
  term.entropy = binary_entropy(term.p_current);
  return term;
}

}  // namespace

// Only the current frame's points are thinned: the keyframe's stay dense in
// the k-d tree, so a point on the same line finds a neighbour close by and E
// measures what changed, not how the two samplings fall.
KeyframeLines::KeyframeLines(std::span<const RobotPoint> lines, const StationaryObjectParams& params) {
  auto kept = sampled(lines, params.max_range_mm, 0);
  if (kept.empty()) return;
  target_.emplace(std::move(kept));
  sample_ = downsample_indices(target_->points(), params.icp.downsample_cell_mm);
}

StationaryObjectTerm stationary_object_term(const KeyframeLines& keyframe, std::span<const RobotPoint> current,
                                            const core::OdometryDelta& odometry_since_keyframe,
                                            const StationaryObjectParams& params) {
  const auto source = sampled(current, params.max_range_mm, params.icp.downsample_cell_mm);
  const auto min_points = static_cast<std::size_t>(params.min_points);
  const bool keyframe_has = keyframe.size() >= min_points;
  const bool current_has = source.size() >= min_points;
  if (!keyframe_has || !current_has) return from_similarity(keyframe_has == current_has ? 1.0 : 0.0);

  const auto icp = register_icp(source, *keyframe.target(), odometry_since_keyframe.to_isometry(), params.icp);
  double error_mm = icp.mean_absolute_error_mm;
  std::optional<double> backwards_mm;
  if (params.symmetric_error) {
    std::vector<Eigen::Vector2d> registered;
    registered.reserve(source.size());
    for (const auto& p : source) registered.push_back(icp.target_from_source * p);
    backwards_mm = target_to_source_error_mm(*keyframe.target(), keyframe.sample(), registered, params.icp);
    // The mean over the points of both directions (both sides thinned alike).
    const auto forwards_n = static_cast<double>(source.size());
    const auto backwards_n = static_cast<double>(keyframe.sample().size());
    error_mm = (icp.mean_absolute_error_mm * forwards_n + *backwards_mm * backwards_n) / (forwards_n + backwards_n);
  }
  auto term = from_similarity(std::exp(-params.c * error_mm));  // eq. 4.8
  term.icp_error_mm = error_mm;
  if (params.symmetric_error) {
    term.current_to_keyframe_mm = icp.mean_absolute_error_mm;
    term.keyframe_to_current_mm = backwards_mm;
  }
  term.icp_iterations = icp.iterations;
  return term;
}

StationaryObjectTerm stationary_object_term(std::span<const RobotPoint> keyframe, std::span<const RobotPoint> current,
                                            const core::OdometryDelta& odometry_since_keyframe,
                                            const StationaryObjectParams& params) {
  return stationary_object_term(KeyframeLines(keyframe, params), current, odometry_since_keyframe, params);
}

}  // namespace slat::perception::keyframe
