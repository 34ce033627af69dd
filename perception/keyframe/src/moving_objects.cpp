#include "slat/perception/keyframe/moving_objects.hpp"

#include "slat/perception/keyframe/assignment.hpp"
#include "slat/perception/keyframe/entropy.hpp"

#include <optional>

namespace slat::perception::keyframe {

double predicted_range(const Eigen::Vector2d& path, const Eigen::Vector2d& self_velocity,
                       const MovingObjectParams& params) {
  const double horizon_s = params.predicted_range_mm / params.max_speed_mm_s;
  const double own_speed = self_velocity.norm();
  const double path_length = path.norm();
  if (own_speed == 0.0 || path_length == 0.0) return params.predicted_range_mm;
  const double cos_angle = path.dot(self_velocity) / (path_length * own_speed);
  return (params.max_speed_mm_s - own_speed * cos_angle) * horizon_s;
}

double similarity(const RobotPoint& keyframe_candidate, const RobotPoint& current_candidate,
                  const Eigen::Vector2d& self_velocity, const MovingObjectParams& params) {
  const Eigen::Vector2d path = current_candidate - keyframe_candidate;
  const double d = path.norm();
  if (d == 0.0) return 1.0;
  const double r = predicted_range(path, self_velocity, params);
  if (r <= 0.0 || d > r) return 0.0;
  return 1.0 - d / r;
}

namespace {

/// Eq. 4.5 over a set of `outcomes`: (1 - s)/|X| for a matched candidate,
/// 1/|X| for a new one.
double candidate_probability(std::optional<double> matched_similarity, int outcomes) {
  const double share = 1.0 / outcomes;
  return matched_similarity ? share * (1.0 - *matched_similarity) : share;
}

}  // namespace

MovingObjectTerm moving_object_term(std::span<const RobotPoint> keyframe, std::span<const RobotPoint> current,
                                    const Eigen::Vector2d& self_velocity, const MovingObjectParams& params) {
  MovingObjectTerm term;
  const auto l = current.size();
  term.candidate_probability.assign(l, 0.0);
  term.merged.assign(l, false);
  if (l == 0) return term;  // X = {background}: nothing new, H_MO = 0

  // §4.2.1: similarity graph and its most similar one-to-one pairing.
  Eigen::MatrixXd weights(static_cast<Eigen::Index>(l), static_cast<Eigen::Index>(keyframe.size()));
  for (std::size_t i = 0; i < l; ++i) {
    for (std::size_t j = 0; j < keyframe.size(); ++j) {
      weights(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) =
          similarity(keyframe[j], current[i], self_velocity, params);
    }
  }
  const auto partner = max_weight_assignment(weights);
  std::vector<std::optional<double>> matched(l);
  for (std::size_t i = 0; i < l; ++i) {
    if (partner[i] < 0) continue;
    const double s = weights(static_cast<Eigen::Index>(i), partner[i]);
    matched[i] = s;
    term.matches.push_back({static_cast<int>(i), partner[i], s});
  }

  // §4.2.2 with the epsilon merge. Our reading: candidates with
  // p(u) <= epsilon over X join the background, and the distribution is
  // recomputed over the reduced set X' with 1/|X'|. The literal alternative
  // (keep the first probabilities, drop the merged ones) leaves one new robot
  // next to two still ones at p = 1/4 and H_MO = 0.41, below tau = 0.8: the
  // very failure (Figure 4.5) that the merge is there to fix.
  const int all_outcomes = static_cast<int>(l) + 1;
  int kept = 0;
  for (std::size_t i = 0; i < l; ++i) {
    term.merged[i] = candidate_probability(matched[i], all_outcomes) <= params.epsilon;
    if (!term.merged[i]) ++kept;
  }
  term.outcomes = kept + 1;
  std::vector<double> distribution{1.0};
  for (std::size_t i = 0; i < l; ++i) {
    if (term.merged[i]) continue;
    const double p = candidate_probability(matched[i], term.outcomes);
    term.candidate_probability[i] = p;
    distribution.front() -= p;  // eq. 4.6: the background takes the rest
    distribution.push_back(p);
  }
  term.background = distribution.front();
  term.entropy = normalized_entropy(distribution);
  return term;
}

}  // namespace slat::perception::keyframe
