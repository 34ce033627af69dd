#pragma once
// The stationary-object term H_SO of the gate (thesis §4.3, eq. 4.8-4.9):
// how well the current frame's field-line points register onto the
// keyframe's.
#include <cstddef>
#include <optional>
#include <span>

#include "slat/core/pose2d.hpp"
#include "slat/perception/keyframe/icp.hpp"
#include "slat/perception/representations.hpp"

namespace slat::perception::keyframe {

struct StationaryObjectParams {
  double c = 0.02;  // 1/mm: S = exp(-c E), "experimentally determined" in the thesis
  IcpParams icp;
  int min_points = 3;  // fewer line points on a side count as none
};

struct StationaryObjectTerm {
  double entropy = 0;     // H_SO
  double similarity = 1;  // S
  double p_current = 0;   // p(c_SO_t) = 0.5 (1 - S)
  std::optional<double> icp_error_mm;  // E; none when a side had no line points
  int icp_iterations = 0;
};

/// The keyframe's line points as the term registers onto them: all of them
/// (the keyframe's are not thinned), with their k-d tree and line normals
/// built once when the keyframe is taken.
class KeyframeLines {
 public:
  explicit KeyframeLines(std::span<const RobotPoint> lines);
  std::size_t size() const { return target_ ? target_->size() : 0; }
  /// None when the keyframe has no line points.
  const std::optional<IcpTarget>& target() const { return target_; }

 private:
  std::optional<IcpTarget> target_;
};

/// `odometry_since_keyframe` (the current robot frame in the keyframe's) is
/// ICP's initial guess, so that what ICP is left to explain is what changed
/// in the view, not how far the robot walked. Where the thesis is silent: no
/// line points in one frame means the frames differ (S = 0), none in both
/// means they agree (S = 1); then there is no ICP error.
StationaryObjectTerm stationary_object_term(const KeyframeLines& keyframe, std::span<const RobotPoint> current,
                                            const core::OdometryDelta& odometry_since_keyframe,
                                            const StationaryObjectParams& params);

/// The same for a one-off comparison: prepares the keyframe's lines first.
StationaryObjectTerm stationary_object_term(std::span<const RobotPoint> keyframe, std::span<const RobotPoint> current,
                                            const core::OdometryDelta& odometry_since_keyframe,
                                            const StationaryObjectParams& params);

}  // namespace slat::perception::keyframe
