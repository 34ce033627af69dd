#include "slat/perception/localization/association.hpp"

#include "slat/perception/localization/goal_clutter.hpp"
#include "slat/perception/localization/tracks.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace slat::perception::localization {

namespace {

double chi2_95(int dof) { return dof == 1 ? 3.841 : 5.991; }

/// The 1-dof squared Mahalanobis threshold with the same tail probability
/// exp(-T/2) as the 2-dof threshold T (bisection on erfc).
double one_dof_gate(double two_dof_gate) {
  const double tail = std::exp(-two_dof_gate / 2.0);
  double lo = 0.0;
  double hi = 100.0;
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    (std::erfc(std::sqrt(mid / 2.0)) > tail ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace

struct Association::Candidate {
  enum class Target { map_point, map_line, robot, track };
  Target target = Target::map_point;
  int index = 0;  // feature, robot slot or track
  Innovation innovation;
};

std::uint32_t NewTrackIds::id_for(std::size_t index) {
  std::uint32_t& id = ids_[index];
  if (id == 0) {
    id = next_++;
    ++created_;
  }
  return id;
}

Association::Association(const LocalizationParams& params, const core::FieldModel& field, std::uint8_t own_jersey)
    : params_(params.association),
      tracks_(params.tracks),
      moving_(params.moving_objects),
      field_(&field),
      map_(field),
      gate_1dof_(one_dof_gate(params.association.gate)),
      own_jersey_(own_jersey) {}

std::vector<Hypothesis> Association::associate(Hypothesis& h, const Update& update) const {
  std::vector<Hypothesis> branches;
  associate_from(h, update, 0, branches);
  return branches;
}

void Association::associate_from(Hypothesis& h, const Update& u, std::size_t start,
                                 std::vector<Hypothesis>& branches) const {
  const std::vector<Observation>& obs = u.observations;
  for (std::size_t k = start; k < obs.size(); ++k) {
    const Observation& o = obs[k];
    if (o.kind == Observation::Kind::robot) {
      // Robots come last: they are assigned jointly (one detection per target).
      associate_robots(h, u, k, branches, std::nullopt);
      return;
    }
    if (o.observer >= h.ekf.robot_count() || !on_the_map(*field_, params_.map_clutter, h.ekf, o)) continue;
    const auto cands = candidates(h, o);
    if (cands.empty()) {
      unassociated(h, o, u);
      continue;
    }
    if (cands.size() >= 2 && u.branch_budget > 0 &&
        cands[1].innovation.log_likelihood() - cands[0].innovation.log_likelihood() >=
            std::log(params_.branch_likelihood_ratio)) {
      // Ambiguous: a branch takes the second association and goes on alone.
      --u.branch_budget;
      Hypothesis child = h;
      apply(child, o, cands[1], u.stamp);
      associate_from(child, u, k + 1, branches);
      branches.push_back(std::move(child));
    }
    apply(h, o, cands[0], u.stamp);
  }
}

void Association::associate_robots(Hypothesis& h, const Update& u, std::size_t first,
                                   std::vector<Hypothesis>& branches, ForcedPair forced) const {
  const std::vector<Observation>& obs = u.observations;
  const std::size_t n = obs.size() - first;
  std::vector<std::vector<Candidate>> cands(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Observation& o = obs[first + i];
    if (o.observer >= h.ekf.robot_count()) continue;
    // Detections at a goal are the goal: they neither update a track nor start one.
    if (!may_be_a_robot(*field_, on_field(h.ekf, o.observer, o.points[0]), tracks_.clutter)) continue;
    cands[i] = candidates(h, o);
  }
  const RobotAssignment a = assign_robots(cands, forced);
  branch_robots(h, u, first, branches, forced, cands, a);
  for (const std::size_t i : a.order) apply(h, obs[first + i], cands[i][static_cast<std::size_t>(a.assigned[i])], u.stamp);
  for (std::size_t i = 0; i < n; ++i) {
    if (a.assigned[i] < 0 && obs[first + i].observer < h.ekf.robot_count()) unassociated(h, obs[first + i], u);
  }
}

Association::RobotAssignment Association::assign_robots(const std::vector<std::vector<Candidate>>& cands,
                                                        ForcedPair forced) {
  // Greedy global nearest neighbour: the most likely (detection, target)
  // pairs first, each detection and target used once; a forced pair (a
  // branch's alternative) goes before all others.
  struct Pair {
    double log_likelihood;
    std::size_t obs;
    std::size_t cand;
  };
  std::vector<Pair> pairs;
  for (std::size_t i = 0; i < cands.size(); ++i) {
    for (std::size_t c = 0; c < cands[i].size(); ++c) pairs.push_back({cands[i][c].innovation.log_likelihood(), i, c});
  }
  std::sort(pairs.begin(), pairs.end(), [](const Pair& a, const Pair& b) { return a.log_likelihood > b.log_likelihood; });
  if (forced) {
    pairs.insert(pairs.begin(), {0.0, forced->first, forced->second});
  }
  RobotAssignment out;
  out.assigned.assign(cands.size(), -1);
  std::vector<std::pair<Candidate::Target, int>> used;
  for (const Pair& p : pairs) {
    const Candidate& c = cands[p.obs][p.cand];
    const std::pair<Candidate::Target, int> target{c.target, c.index};
    if (out.assigned[p.obs] >= 0 || std::find(used.begin(), used.end(), target) != used.end()) continue;
    out.assigned[p.obs] = static_cast<int>(p.cand);
    used.push_back(target);
    out.order.push_back(p.obs);
  }
  return out;
}

void Association::branch_robots(const Hypothesis& h, const Update& u, std::size_t first,
                                std::vector<Hypothesis>& branches, ForcedPair forced,
                                const std::vector<std::vector<Candidate>>& cands, const RobotAssignment& a) const {
  // Ambiguous: another target nearly as likely for an assigned detection.
  bool branched = false;
  for (const std::size_t i : a.order) {
    if (branched || u.branch_budget == 0) break;  // one branch point per update of the robots
    if (forced && i == forced->first) continue;
    const auto& best = cands[i][static_cast<std::size_t>(a.assigned[i])];
    for (std::size_t c = 0; c < cands[i].size() && !branched; ++c) {
      if (static_cast<int>(c) == a.assigned[i] ||
          cands[i][c].innovation.log_likelihood() - best.innovation.log_likelihood() <
              std::log(params_.branch_likelihood_ratio)) {
        continue;
      }
      --u.branch_budget;
      branched = true;
      Hypothesis child = h;
      associate_robots(child, u, first, branches, std::pair{i, c});
      branches.push_back(std::move(child));
    }
  }
}

std::vector<Association::Candidate> Association::candidates(Hypothesis& h, const Observation& o) const {
  std::vector<Candidate> out;
  switch (o.kind) {
    case Observation::Kind::landmark: add_point_candidates(h.ekf, o, out); break;
    case Observation::Kind::line: add_line_candidates(h.ekf, o, out); break;
    case Observation::Kind::robot: add_robot_candidates(h, o, out); break;
  }
  std::sort(out.begin(), out.end(), [](const Candidate& a, const Candidate& b) {
    return a.innovation.log_likelihood() > b.innovation.log_likelihood();
  });
  return out;
}

void Association::add_point_candidates(AugmentedEkf& ekf, const Observation& o, std::vector<Candidate>& out) const {
  const core::RobotPose observer = ekf.robot_pose(o.observer);
  const auto& features = map_.points(o.landmark);
  for (std::size_t f = 0; f < features.size(); ++f) {
    const auto& pf = features[f];
    if (o.has_direction && pf.has_direction) {
      const double measured = o.direction + observer.theta();
      const double diff = std::remainder(measured - pf.direction, pf.direction_period);
      if (std::abs(diff) > params_.corner_direction_tolerance_rad) continue;
    }
    const auto inn = ekf.range_bearing(o.observer, -1, pf.position, o.points[0], false);
    if (inn && inn->nis <= params_.gate) out.push_back({Candidate::Target::map_point, static_cast<int>(f), *inn});
  }
}

void Association::add_line_candidates(AugmentedEkf& ekf, const Observation& o, std::vector<Candidate>& out) const {
  const auto& ap = params_;
  const core::RobotPose observer = ekf.robot_pose(o.observer);
  std::array<Eigen::Vector2d, 2> field_points;
  for (int i = 0; i < o.point_count; ++i) {
    const core::Point2<core::RobotFrame> local(polar_to_point(o.points[static_cast<std::size_t>(i)].z));
    field_points[static_cast<std::size_t>(i)] = (observer * local).vec();
  }
  const auto& lines = map_.lines();
  for (std::size_t f = 0; f < lines.size(); ++f) {
    const auto& lf = lines[f];
    if (o.point_count == 2) {
      const Eigen::Vector2d d = (field_points[1] - field_points[0]).normalized();
      if (std::abs(d.x() * lf.normal.x() + d.y() * lf.normal.y()) > std::sin(ap.line_angle_tolerance_rad)) continue;
    }
    bool within = true;
    for (int i = 0; i < o.point_count; ++i) {
      const double t = (field_points[static_cast<std::size_t>(i)] - lf.a).dot(lf.direction);
      within = within && t >= -ap.line_end_margin_mm && t <= lf.length + ap.line_end_margin_mm;
    }
    if (!within) continue;
    const Innovation inn = ekf.points_on_line(o.observer, o.points.data(), o.point_count, lf.a, lf.normal, false);
    const double gate = o.point_count == 2 ? ap.line_gate : gate_1dof_;
    if (inn.nis <= gate) out.push_back({Candidate::Target::map_line, static_cast<int>(f), inn});
  }
}

void Association::add_robot_candidates(Hypothesis& h, const Observation& o, std::vector<Candidate>& out) const {
  auto& ekf = h.ekf;
  if (o.team == own_jersey_ || o.team == 0) {
    for (int r = 0; r < ekf.robot_count(); ++r) {
      if (r == o.observer) continue;
      const auto inn = ekf.range_bearing(o.observer, ekf.robot_index(r), Eigen::Vector2d::Zero(), o.points[0], false);
      if (inn && inn->nis <= params_.gate) out.push_back({Candidate::Target::robot, r, *inn});
    }
  }
  if (o.team != own_jersey_) {
    for (std::size_t j = 0; j < h.tracks.size(); ++j) {
      const auto& t = h.tracks[j];
      if (t.seen) continue;  // one detection per track and update
      if (t.team != 0 && o.team != 0 && o.team != kNotOwnTeam && t.team != o.team) continue;
      const auto inn = ekf.range_bearing(o.observer, ekf.object_index(static_cast<int>(j)), Eigen::Vector2d::Zero(),
                                         o.points[0], false);
      if (inn && inn->nis <= params_.gate) out.push_back({Candidate::Target::track, static_cast<int>(j), *inn});
    }
  }
}

void Association::apply(Hypothesis& h, const Observation& o, const Candidate& c, core::Nanoseconds stamp) const {
  auto& ekf = h.ekf;
  Innovation inn;
  switch (c.target) {
    case Candidate::Target::map_point:
      inn = *ekf.range_bearing(o.observer, -1, map_.points(o.landmark)[static_cast<std::size_t>(c.index)].position,
                               o.points[0], true);
      break;
    case Candidate::Target::map_line: {
      const auto& lf = map_.lines()[static_cast<std::size_t>(c.index)];
      inn = ekf.points_on_line(o.observer, o.points.data(), o.point_count, lf.a, lf.normal, true);
      break;
    }
    case Candidate::Target::robot:
      inn = *ekf.range_bearing(o.observer, ekf.robot_index(c.index), Eigen::Vector2d::Zero(), o.points[0], true);
      break;
    case Candidate::Target::track: {
      Track& t = h.tracks[static_cast<std::size_t>(c.index)];
      const BallMeasurement z = on_field(ekf, o.observer, o.points[0]);
      update_standing(t.moving_probability, t.standing, moving_model(ekf, c.index), z.position, z.covariance,
                      moving_.min_model_probability);
      inn = *ekf.range_bearing(o.observer, ekf.object_index(c.index), Eigen::Vector2d::Zero(), o.points[0], true);
      count_hit(t, stamp, tracks_);
      break;
    }
  }
  h.log_weight += inn.log_likelihood();
  if (o.kind != Observation::Kind::robot && o.own) {
    ++h.tally.map_measurements;
    ++h.tally.map_associated;
  }
  if (o.own) {
    h.tally.nis_sum += inn.nis;
    h.tally.dof_sum += inn.dof;
    ++h.tally.associated;
    if (inn.nis <= chi2_95(inn.dof)) ++h.tally.within_95;
  }
}

void Association::unassociated(Hypothesis& h, const Observation& o, const Update& u) const {
  if (o.kind == Observation::Kind::robot && !may_be_a_robot(*field_, on_field(h.ekf, o.observer, o.points[0]), tracks_.clutter)) {
    return;  // the goal, not a robot
  }
  if (o.kind == Observation::Kind::robot && o.team != own_jersey_) {
    // A new candidate: it starts a track (the same id in every hypothesis).
    if (h.tracks.size() >= tracks_.max_tracks) return;
    // Not next to a track: that is the track, predicted badly (it recovers
    // in the next updates); a second track there would steal its detections.
    const Eigen::Vector2d at = on_field(h.ekf, o.observer, o.points[0]).position;
    if (next_to_a_track(h, at, tracks_.new_track_min_distance_mm)) return;
    start_track(h, o, u.new_tracks.id_for(o.index), u.stamp, tracks_, moving_);
    return;
  }
  h.log_weight -= params_.unassociated_log_penalty;
  if (o.own) {
    ++h.tally.unassociated;
    if (o.kind != Observation::Kind::robot) ++h.tally.map_measurements;
  }
}

}  // namespace slat::perception::localization
