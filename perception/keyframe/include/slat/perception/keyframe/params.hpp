#pragma once
// The gate's parameters (config/keyframe.yaml), with the thesis's values as
// defaults where it gives them.
#include <filesystem>
#include <string_view>

#include "slat/core/config.hpp"
#include "slat/perception/keyframe/moving_objects.hpp"
#include "slat/perception/keyframe/stationary_objects.hpp"

namespace slat::perception::keyframe {

/// Which gate decides: the thesis's entropy utility or one of its baselines.
enum class GateMethod : std::uint8_t { entropy = 0, histogram = 1, orb = 2, fixed_rate = 3 };
std::string_view method_name(GateMethod method);

struct ThresholdParams {
  bool adaptive = false;  // tau_a of eq. 5.1 instead of a fixed tau
  double tau = 0.6;
  double adaptive_without_moving = 0.6;  // tau_a when the frame has no moving-object candidates
  double adaptive_with_moving = 0.8;     // and otherwise
};

/// Below both, the robot counts as not having moved since the keyframe
/// (lambda = 0: the view of the stationary objects cannot have changed).
struct StillParams {
  double translation_mm = 1;
  double rotation_rad = 1e-3;
};

struct EntropyGateParams {
  MovingObjectParams moving;
  StationaryObjectParams stationary;
  ThresholdParams threshold;
  StillParams still;
  /// Our addition, 0 (off) by default: a keyframe at the latest this many
  /// frames after the last one (ORB-SLAM's rule), so that localization does
  /// not predict from odometry alone for seconds while the view stays alike.
  int max_frames_between = 0;
  /// Our addition, 0 (off) by default: no keyframe sooner than this many
  /// frames after the last one. The gate compares against the last keyframe,
  /// so a candidate that flickers in and out, or a frame whose detections
  /// err, passes and becomes the reference, and the next frame, back to
  /// normal, differs from it again: keyframes come in bursts of near copies
  /// (of the same camera error) with long gaps between them.
  int min_frames_between = 0;
  /// Our addition, 0 (off) by default: a keyframe at the latest once the
  /// robot has walked this far (mm) or turned this much (rad) since the last
  /// one: odometry drifts with the way walked, not with the frames, and
  /// walking along a line the view does not change.
  double max_walk_between_mm = 0.0;
  double max_turn_between_rad = 0.0;
  /// Our addition, off by default: with moving-object candidates in view
  /// (lambda = 0.5), a keyframe also when H_SO alone exceeds the threshold
  /// (false: eq. 3.1's weighted mean only, as the thesis has it). Eq. 3.1's
  /// mean cannot exceed 0.5 + H_MO / 2 there, so above tau 0.5 a robot in
  /// view hides that the lines changed. On: more keyframes (three-robot run
  /// at tau 0.6: 27-31 % instead of 19-25 %), about the same own-pose error
  /// at the same share, and the walking opponent of Figure 5.1(b) tracked
  /// worse (263 mm against 247).
  bool stationary_term_alone = false;
};

/// Baseline: grey-level histogram entropy (thesis §4, Figures 4.1-4.2); a
/// keyframe when the frame's entropy differs from the keyframe's by more
/// than the threshold.
struct HistogramGateParams {
  double threshold_bits = 0.05;
};

/// Baseline: ORB features matched against the keyframe's; a keyframe when
/// the share of the keyframe's features still tracked drops below
/// min_tracked_share or after max_frames frames (the ORB-SLAM rule).
struct OrbGateParams {
  int features = 500;
  double min_tracked_share = 0.9;
  int max_frames = 30;
  int max_hamming_distance = 64;  // a match further than this is no match
  double ratio = 0.8;             // Lowe's ratio test against the second-best match
};

/// Baseline: every n-th frame.
struct FixedRateGateParams {
  int every = 4;
};

struct GateParams {
  GateMethod method = GateMethod::entropy;
  EntropyGateParams entropy;
  HistogramGateParams histogram;
  OrbGateParams orb;
  FixedRateGateParams fixed_rate;
};

/// Reads config_dir/keyframe.yaml (absent keys keep the defaults; unknown
/// keys and out-of-range values are errors naming file, line and key).
GateParams load_gate_params(const std::filesystem::path& config_dir);
GateParams parse_gate_params(const core::ConfigNode& root);

}  // namespace slat::perception::keyframe
