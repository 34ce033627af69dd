#include "slat/perception/keyframe/stationary_objects.hpp"

#include <cmath>

#include "slat/perception/keyframe/entropy.hpp"

namespace slat::perception::keyframe {
namespace {

std::vector<Eigen::Vector2d> sampled(std::span<const RobotPoint> points, double cell_mm) {
  std::vector<Eigen::Vector2d> raw;
  raw.reserve(points.size());
  for (const auto& p : points) raw.push_back(p.vec());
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
KeyframeLines::KeyframeLines(std::span<const RobotPoint> lines) {
  if (!lines.empty()) target_.emplace(sampled(lines, 0));
}

StationaryObjectTerm stationary_object_term(const KeyframeLines& keyframe, std::span<const RobotPoint> current,
                                            const core::OdometryDelta& odometry_since_keyframe,
                                            const StationaryObjectParams& params) {
  const auto source = sampled(current, params.icp.downsample_cell_mm);
  const auto min_points = static_cast<std::size_t>(params.min_points);
  const bool keyframe_has = keyframe.size() >= min_points;
  const bool current_has = source.size() >= min_points;
  if (!keyframe_has || !current_has) return from_similarity(keyframe_has == current_has ? 1.0 : 0.0);

  const auto icp = register_icp(source, *keyframe.target(), odometry_since_keyframe.to_isometry(), params.icp);
  auto term = from_similarity(std::exp(-params.c * icp.mean_absolute_error_mm));  // eq. 4.8
  term.icp_error_mm = icp.mean_absolute_error_mm;
  term.icp_iterations = icp.iterations;
  return term;
}

StationaryObjectTerm stationary_object_term(std::span<const RobotPoint> keyframe, std::span<const RobotPoint> current,
                                            const core::OdometryDelta& odometry_since_keyframe,
                                            const StationaryObjectParams& params) {
  return stationary_object_term(KeyframeLines(keyframe), current, odometry_since_keyframe, params);
}

}  // namespace slat::perception::keyframe
