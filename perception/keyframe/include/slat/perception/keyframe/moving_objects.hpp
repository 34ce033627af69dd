#pragma once
// The moving-object term H_MO of the gate (thesis §4.2, eq. 4.2-4.7).
//
// The candidates of both frames are ground points in the robot's own frame
// at their own time. The keyframe's candidates are deliberately not moved by
// the odometry since the keyframe: the relative velocity model (eq. 4.4)
// widens or narrows each candidate's predicted range by the robot's own
// motion instead (thesis Figure 4.3).
#include <Eigen/Core>

#include <span>
#include <vector>

#include "slat/perception/representations.hpp"

namespace slat::perception::keyframe {

struct MovingObjectParams {
  double predicted_range_mm = 900;  // PR: how far a candidate may move in the horizon dt
  double max_speed_mm_s = 300;      // v_max, a walking NAO (thesis, after [17])
  double epsilon = 0.05;            // candidates with p(u) <= epsilon merge into the background
};

/// Eq. 4.4: r = (v_max - v_s cos dtheta) dt with dt = PR / v_max, for a
/// candidate whose path (from its keyframe position to the current one) is
/// `path`, seen by a robot moving with `self_velocity` (robot frame, mm/s).
/// Without own motion, or for a zero path, r = PR.
double predicted_range(const Eigen::Vector2d& path, const Eigen::Vector2d& self_velocity,
                       const MovingObjectParams& params);

/// Eq. 4.2-4.3: 1 - d/r for d <= r, else 0 (and 0 for r <= 0); d = 0 gives 1.
double similarity(const RobotPoint& keyframe_candidate, const RobotPoint& current_candidate,
                  const Eigen::Vector2d& self_velocity, const MovingObjectParams& params);

struct CandidateMatch {
  int current = 0;   // index into the current frame's candidates
  int keyframe = 0;  // index into the keyframe's candidates
  double similarity = 0;
};

struct MovingObjectTerm {
  double entropy = 0;  // H_MO, normalised over the reduced set X'
  std::vector<CandidateMatch> matches;  // one-to-one, similarity > 0
  // The distribution over X' = {background} + the candidates kept: per
  // current candidate its probability, or 0 where it was merged into the
  // background (p(u) <= epsilon at the first pass).
  double background = 1;
  std::vector<double> candidate_probability;
  std::vector<bool> merged;
  int outcomes = 1;  // |X'|
};

MovingObjectTerm moving_object_term(std::span<const RobotPoint> keyframe, std::span<const RobotPoint> current,
                                    const Eigen::Vector2d& self_velocity, const MovingObjectParams& params);

}  // namespace slat::perception::keyframe
