#pragma once
// Multiple hypothesis tracking: each hypothesis is one AugmentedEkf over
// [own robot, teammates, tracks] with its data associations and a log
// weight. The robot slots name their players; the object slots are the
// tracks, in the same order. After each update the set is pruned, merged
// and capped (manage_hypotheses).
#include "slat/core/time.hpp"
#include "slat/perception/localization/augmented_ekf.hpp"
#include "slat/perception/localization/object_models.hpp"
#include "slat/perception/localization/params.hpp"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace slat::perception::localization {

/// A moving-object track of a hypothesis: an IMM of two models, the moving
/// one's estimate in the EKF, the standing one's here.
struct Track {
  std::uint32_t id = 0;
  std::uint8_t team = 0;  // jersey team, 0 unknown
  double log_odds = 0.0;
  double below_zero_s = 0.0;
  double moving_probability = 0.5;  // of the constant-velocity model
  // The standing model's estimate (the moving model's is in the EKF).
  StandingEstimate standing;
  double since_hit_s = 0.0;
  core::Nanoseconds first_seen = 0;
  core::Nanoseconds last_seen = 0;
  bool seen = false;  // in the keyframe being processed
};

/// What one update did in a hypothesis (own keyframes feed the statistics).
struct UpdateTally {
  double nis_sum = 0.0;
  int dof_sum = 0;
  std::uint32_t associated = 0;
  std::uint32_t unassociated = 0;
  std::uint32_t within_95 = 0;
  std::uint32_t map_measurements = 0;
  std::uint32_t map_associated = 0;
};

struct Hypothesis {
  AugmentedEkf ekf;
  std::vector<int> players;  // player number of each robot slot; slot 0 is the own robot
  std::vector<Track> tracks;  // one per object slot
  double log_weight = 0.0;
  std::size_t lost_streak = 0;               // own keyframes in a row whose field measurements mostly failed
  std::size_t lost_streak_measurements = 0;  // their field measurements
  UpdateTally tally;  // of the latest update

  int slot_of(int player) const;
};

/// After an update: the hypotheses sorted by weight, the unlikely ones
/// pruned, those whose own poses agree merged, at most max_hypotheses kept;
/// the best one's log weight is 0.
void manage_hypotheses(std::vector<Hypothesis>& hypotheses, const AssociationParams& params);

/// After an own keyframe: the lost streak grows when most of its field
/// measurements found no feature of the map, and ends when most did.
void count_lost_streak(Hypothesis& h, double lost_association_ratio);

}  // namespace slat::perception::localization
