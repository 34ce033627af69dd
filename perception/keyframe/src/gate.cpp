#include "slat/perception/keyframe/gate.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "slat/perception/keyframe/baselines.hpp"

namespace slat::perception::keyframe {

double weighting(const core::OdometryDelta& since_keyframe, bool has_moving_candidates, const StillParams& still) {
  const bool moved = since_keyframe.translation().norm() >= still.translation_mm ||
                     std::abs(since_keyframe.theta()) >= still.rotation_rad;
  if (!moved) return 0.0;  // the view of the field cannot have changed
  return has_moving_candidates ? 0.5 : 1.0;
}

double threshold_for(const ThresholdParams& params, bool has_moving_candidates) {
  if (!params.adaptive) return params.tau;
  return has_moving_candidates ? params.adaptive_with_moving : params.adaptive_without_moving;
}

KeyframeReference::KeyframeReference(GateContent keyframe, const StationaryObjectParams& params)
    : content(std::move(keyframe)), lines(content.lines, params) {}

GateScore entropy_score(const KeyframeReference& keyframe, const GateFrame& current, const EntropyGateParams& params) {
  GateScore score;
  score.method = GateMethod::entropy;
  score.odometry_since_keyframe = keyframe.content.odometry.inverse() * current.odometry;
  const bool has_moving = !current.moving.empty();
  score.moving = moving_object_term(keyframe.content.moving, current.moving, current.self_velocity, params.moving);
  score.stationary =
      stationary_object_term(keyframe.lines, current.lines, score.odometry_since_keyframe, params.stationary);
  score.h_mo = score.moving.entropy;
  score.h_so = score.stationary.entropy;
  score.lambda = weighting(score.odometry_since_keyframe, has_moving, params.still);
  score.utility = (1.0 - score.lambda) * score.h_mo + score.lambda * score.h_so;  // eq. 3.1
  // Our addition: with a moving candidate in view the mean of the terms
  // cannot exceed 0.5 + H_MO / 2, so above tau 0.5 a robot standing in the
  // view hides that every line in it changed. H_SO alone is then enough.
  if (params.stationary_term_alone && score.lambda > 0 && score.lambda < 1) {
    score.utility = std::max(score.utility, score.h_so);
  }
  score.threshold = threshold_for(params.threshold, has_moving);
  score.keyframe = score.utility > score.threshold;
  return score;
}

GateScore entropy_score(const GateContent& keyframe, const GateFrame& current, const EntropyGateParams& params) {
  return entropy_score(KeyframeReference(keyframe, params.stationary), current, params);
}

namespace {

/// The thesis's gate: e_t against the last keyframe's candidates, whose line
/// points' k-d tree and normals are built once, when the keyframe is taken.
class EntropyGate final : public FrameGate {
 public:
  explicit EntropyGate(const EntropyGateParams& params) : params_(params) {}

  GateScore decide(const GateFrame& frame) override {
    GateScore score;
    if (reference_) {
      score = entropy_score(*reference_, frame, params_);
      score.frames_since_keyframe = ++frames_since_;
      if (frames_since_ < params_.min_frames_between) score.keyframe = false;
      const int cap = params_.max_frames_between;
      if (cap > 0 && frames_since_ >= cap) score.keyframe = true;
      if (frames_since_ >= params_.min_frames_between && walked_far(score.odometry_since_keyframe)) {
        score.keyframe = true;
      }
    } else {
      score.keyframe = true;  // the first frame
      score.threshold = threshold_for(params_.threshold, !frame.moving.empty());
    }
    if (score.keyframe) {
      reference_.emplace(GateContent{{frame.moving.begin(), frame.moving.end()},
                                     {frame.lines.begin(), frame.lines.end()},
                                     frame.odometry},
                         params_.stationary);
      frames_since_ = 0;
    }
    return score;
  }

  void restart() override {
    reference_.reset();
    frames_since_ = 0;
  }

 private:
  bool walked_far(const core::OdometryDelta& since) const {
    const double walk = params_.max_walk_between_mm, turn = params_.max_turn_between_rad;
    return (walk > 0 && std::hypot(since.x(), since.y()) >= walk) || (turn > 0 && std::abs(since.theta()) >= turn);
  }

  EntropyGateParams params_;
  std::optional<KeyframeReference> reference_;
  int frames_since_ = 0;
};

}  // namespace

std::unique_ptr<FrameGate> make_gate(const GateParams& params) {
  switch (params.method) {
    case GateMethod::entropy:
      return std::make_unique<EntropyGate>(params.entropy);
    case GateMethod::histogram:
      return std::make_unique<HistogramGate>(params.histogram);
    case GateMethod::orb:
      return std::make_unique<OrbGate>(params.orb);
    case GateMethod::fixed_rate:
      return std::make_unique<FixedRateGate>(params.fixed_rate);
  }
  return std::make_unique<EntropyGate>(params.entropy);
}

std::vector<RobotPoint> ground_points(const MovingObjectCandidates& candidates) {
  std::vector<RobotPoint> points;
  const auto count = std::min<std::size_t>(candidates.count, candidates.candidates.size());
  for (std::size_t i = 0; i < count; ++i) {
    if (candidates.candidates[i].ground_valid) points.push_back(candidates.candidates[i].ground);
  }
  return points;
}

std::vector<RobotPoint> ground_points(const LineCandidates& candidates) {
  std::vector<RobotPoint> points;
  const auto count = std::min<std::size_t>(candidates.count, candidates.points.size());
  points.reserve(count);
  for (std::size_t i = 0; i < count; ++i) points.push_back(candidates.points[i].ground);
  return points;
}

}  // namespace slat::perception::keyframe
