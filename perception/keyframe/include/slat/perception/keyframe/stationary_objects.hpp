#pragma once
// The stationary-object term H_SO of the gate (thesis §4.3, eq. 4.8-4.9):
// how well the current frame's field-line points register onto the
// keyframe's.
#include <cstddef>
#include <optional>
#include <span>
#include <vector>

#include "slat/core/pose2d.hpp"
#include "slat/perception/keyframe/icp.hpp"
#include "slat/perception/representations.hpp"

namespace slat::perception::keyframe {

struct StationaryObjectParams {
  double c = 0.02;  // 1/mm: S = exp(-c E), "experimentally determined" in the thesis
  IcpParams icp;
  int min_points = 3;  // fewer line points on a side count as none
  // Our addition: E is the mean over both directions of the registration,
  // the current frame's points against the keyframe's and the keyframe's
  // against the current frame's. The thesis's E (false) is the first half
  // alone, and that is blind to a landmark that left the view: all five
  // events the gate missed on the line tour were landmarks leaving.
  bool symmetric_error = true;
  // Our addition: line points further than this from the robot are left out
  // of both frames (0: none). A pixel's footprint grows with the square of
  // the distance (about 50 mm at 4 m), so far points add error that is not
  // change, and cost.
  double max_range_mm = 3500;
};

struct StationaryObjectTerm {
  double entropy = 0;     // H_SO
  double similarity = 1;  // S
  double p_current = 0;   // p(c_SO_t) = 0.5 (1 - S)
  std::optional<double> icp_error_mm;  // E; none when a side had no line points
  // E's two halves, when symmetric: the current frame's points against the
  // keyframe's (ICP's own error) and the keyframe's against the current's.
  std::optional<double> current_to_keyframe_mm;
  std::optional<double> keyframe_to_current_mm;
  int icp_iterations = 0;
};

/// The keyframe's line points as the term registers onto them: all of them
/// (the keyframe's are not thinned), with their k-d tree and line normals
/// built once when the keyframe is taken; and a sample of them thinned as
/// the current frame's are (one per downsampling cell), for the other
/// direction of the error. Points beyond params.max_range_mm are left out.
class KeyframeLines {
 public:
  KeyframeLines(std::span<const RobotPoint> lines, const StationaryObjectParams& params);
  std::size_t size() const { return target_ ? target_->size() : 0; }
  /// None when the keyframe has no line points.
  const std::optional<IcpTarget>& target() const { return target_; }
  /// Indices into target()'s points.
  std::span<const std::size_t> sample() const { return sample_; }

 private:
  std::optional<IcpTarget> target_;
  std::vector<std::size_t> sample_;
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
