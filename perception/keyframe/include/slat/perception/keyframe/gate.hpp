#pragma once
// The keyframe gate (thesis §3.3, eq. 3.1): for frame t and the last
// keyframe k,
//   e_t = (1 - lambda) H_MO + lambda H_SO,
// and t is a keyframe when e_t exceeds the threshold; the first frame is a
// keyframe. A keyframe becomes the new reference.
//
// Every gate (the entropy utility and its baselines) takes a GateFrame and
// returns a GateScore, so perception and the experiments can swap them.
#include <Eigen/Core>
#include <opencv2/core/mat.hpp>

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "slat/core/pose2d.hpp"
#include "slat/perception/keyframe/moving_objects.hpp"
#include "slat/perception/keyframe/params.hpp"
#include "slat/perception/keyframe/stationary_objects.hpp"
#include "slat/perception/representations.hpp"

namespace slat::perception::keyframe {

using OdometryPose = core::Pose2D<core::OdometryFrame, core::RobotFrame>;

/// What a gate sees of one frame: image preprocessing's candidates as
/// ground points (robot frame at the frame's time, mm), the robot's motion,
/// and (for the image baselines only) the grey image.
struct GateFrame {
  std::span<const RobotPoint> moving;
  std::span<const RobotPoint> lines;
  OdometryPose odometry;              // the robot's odometry at the frame's time
  Eigen::Vector2d self_velocity{0, 0};  // robot frame, mm/s
  cv::Mat grey;                       // 8-bit, one channel; empty when not needed
};

/// The candidates a gate compares (a frame's, or the keyframe's kept copy).
struct GateContent {
  std::vector<RobotPoint> moving;
  std::vector<RobotPoint> lines;
  OdometryPose odometry;
};

/// Everything the gate computed for one frame.
struct GateScore {
  GateMethod method = GateMethod::entropy;
  bool keyframe = false;
  double utility = 0;    // e_t (baselines: their own measure, compared like e_t)
  double threshold = 0;  // what the utility had to exceed
  // The entropy gate's terms.
  double h_mo = 0;
  double h_so = 0;
  double lambda = 0;
  MovingObjectTerm moving;
  StationaryObjectTerm stationary;
  core::OdometryDelta odometry_since_keyframe;
  int frames_since_keyframe = 0;
};

/// A keyframe as the entropy gate keeps it: its candidates and its line
/// points prepared for registration (k-d tree and line normals), built once
/// when the keyframe is taken and reused for every frame scored against it.
struct KeyframeReference {
  KeyframeReference(GateContent keyframe, const StationaryObjectParams& params);
  GateContent content;
  KeyframeLines lines;  // of content.lines
};

/// Eq. 3.1 and its weighting for one frame against a keyframe (no state).
GateScore entropy_score(const KeyframeReference& keyframe, const GateFrame& current, const EntropyGateParams& params);

/// The same for a one-off comparison: prepares the keyframe first.
GateScore entropy_score(const GateContent& keyframe, const GateFrame& current, const EntropyGateParams& params);

/// lambda (end of §4.3): 0 when the robot has not moved since the keyframe,
/// else 1 when the frame has no moving-object candidates, else 0.5.
double weighting(const core::OdometryDelta& since_keyframe, bool has_moving_candidates, const StillParams& still);

/// tau, or tau_a of eq. 5.1.
double threshold_for(const ThresholdParams& params, bool has_moving_candidates);

/// A gate with its reference keyframe.
class FrameGate {
 public:
  virtual ~FrameGate() = default;
  /// Scores the frame against the reference; a keyframe becomes the new one.
  virtual GateScore decide(const GateFrame& frame) = 0;
  /// Forgets the reference: the next frame is a keyframe, as the first is.
  /// For a robot that was carried (a referee's placement): what it sees is
  /// new to localization, though its odometry says it stood still.
  virtual void restart() = 0;
  /// Whether the gate reads GateFrame::grey.
  virtual bool needs_image() const { return false; }
};

/// The gate params.method selects.
std::unique_ptr<FrameGate> make_gate(const GateParams& params);

/// Ground points of the candidates whose foot lies on the ground.
std::vector<RobotPoint> ground_points(const MovingObjectCandidates& candidates);
std::vector<RobotPoint> ground_points(const LineCandidates& candidates);

}  // namespace slat::perception::keyframe
