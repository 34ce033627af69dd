#pragma once
// Data association of one update in one hypothesis (thesis §2.1.3): each
// observation goes to the most likely map feature, robot or track within
// the gate, and is applied; where a second target is about as likely
// (branch_likelihood_ratio), a branch of the hypothesis takes it and goes on
// alone. Robots are assigned jointly, one detection per target (greedy
// global nearest neighbour). A robot detection nothing explains starts a
// track; another unexplained observation costs the hypothesis weight.
#include "slat/core/field.hpp"
#include "slat/core/time.hpp"
#include "slat/perception/localization/hypotheses.hpp"
#include "slat/perception/localization/landmark_map.hpp"
#include "slat/perception/localization/observations.hpp"
#include "slat/perception/localization/params.hpp"

#include <cstddef>
#include <cstdint>
#include <optional>
#include <utility>
#include <vector>

namespace slat::perception::localization {

/// The ids of the tracks an update starts, one per observation: a detection
/// that starts a track in several hypotheses starts the same one there.
class NewTrackIds {
 public:
  /// A new update of this many observations: none has started a track yet.
  void begin_update(std::size_t observations) {
    ids_.assign(observations, 0);
    created_ = 0;
  }
  /// The id of the track observation `index` starts (a new one the first time).
  std::uint32_t id_for(std::size_t index);
  /// The ids given out since begin_update().
  std::uint32_t created() const { return created_; }

 private:
  std::vector<std::uint32_t> ids_;
  std::uint32_t next_ = 1;
  std::uint32_t created_ = 0;
};

class Association {
 public:
  /// own_jersey: the jersey team number detection reports for our team.
  Association(const LocalizationParams& params, const core::FieldModel& field, std::uint8_t own_jersey);

  /// One update's observations and what it shares across its hypotheses.
  struct Update {
    const std::vector<Observation>& observations;
    core::Nanoseconds stamp;
    std::size_t& branch_budget;  // branches the update may still make, in all hypotheses
    NewTrackIds& new_tracks;
  };

  /// Associates and applies the update's observations in h; returns the
  /// branches it made, each with the rest of the update applied.
  std::vector<Hypothesis> associate(Hypothesis& h, const Update& update) const;

 private:
  struct Candidate;
  using ForcedPair = std::optional<std::pair<std::size_t, std::size_t>>;

  void associate_from(Hypothesis& h, const Update& u, std::size_t start, std::vector<Hypothesis>& branches) const;
  /// Each detection's candidate taken (-1: none), and the detections in
  /// the order they were assigned.
  struct RobotAssignment {
    std::vector<int> assigned;
    std::vector<std::size_t> order;
  };

  /// obs[first..] are robots, assigned jointly; a forced pair (observation,
  /// candidate: a branch's alternative) goes before all others.
  void associate_robots(Hypothesis& h, const Update& u, std::size_t first, std::vector<Hypothesis>& branches,
                        ForcedPair forced) const;
  static RobotAssignment assign_robots(const std::vector<std::vector<Candidate>>& cands, ForcedPair forced);
  /// At most one branch per update of the robots: the first assigned
  /// detection with another target about as likely takes it there.
  void branch_robots(const Hypothesis& h, const Update& u, std::size_t first, std::vector<Hypothesis>& branches,
                     ForcedPair forced, const std::vector<std::vector<Candidate>>& cands,
                     const RobotAssignment& a) const;
  /// The targets within the gate, most likely first.
  std::vector<Candidate> candidates(Hypothesis& h, const Observation& o) const;
  void add_point_candidates(AugmentedEkf& ekf, const Observation& o, std::vector<Candidate>& out) const;
  void add_line_candidates(AugmentedEkf& ekf, const Observation& o, std::vector<Candidate>& out) const;
  void add_robot_candidates(Hypothesis& h, const Observation& o, std::vector<Candidate>& out) const;
  void apply(Hypothesis& h, const Observation& o, const Candidate& c, core::Nanoseconds stamp) const;
  void unassociated(Hypothesis& h, const Observation& o, const Update& u) const;

  AssociationParams params_;
  TrackParams tracks_;
  MovingObjectParams moving_;
  const core::FieldModel* field_;
  LandmarkMap map_;
  double gate_1dof_;  // the same tail probability as params_.gate (2 dof)
  std::uint8_t own_jersey_;
};

}  // namespace slat::perception::localization
