#include "slat/perception/localization/tracks.hpp"

#include "slat/core/angle.hpp"
#include "slat/core/pose2d.hpp"

#include <Eigen/Cholesky>

#include <algorithm>
#include <cmath>
#include <vector>

namespace slat::perception::localization {

namespace {

/// Whether `behind` lies hidden behind `front`, seen from `observer`
/// (TrackParams::occluder_half_width_mm, occlusion_min_depth_mm).
bool hidden_behind(const Eigen::Vector2d& behind, const Eigen::Vector2d& front, const core::RobotPose& observer,
                   const TrackParams& tp) {
  const auto b = observer.inverse() * core::Point2<core::FieldFrame>(behind);
  const auto f = observer.inverse() * core::Point2<core::FieldFrame>(front);
  const double rb = b.norm(), rf = f.norm();
  if (rf < 1.0 || rb < rf + tp.occlusion_min_depth_mm) return false;
  const double overlap = std::atan2(tp.occluder_half_width_mm, rf) + std::atan2(tp.occluder_half_width_mm, rb);
  return std::abs(core::angle_difference(b.angle(), f.angle())) <= overlap;
}

/// Track j has not been hit for duplicate_after_s and lies within the gate
/// of a track hit since and more than once: the same robot, seen anew
/// after j's prediction went astray (out of every view that would have
/// counted j's misses, or it would have gone by its log-odds).
bool stale_duplicate(const Hypothesis& h, const std::vector<MovingEstimate>& estimates, std::size_t j,
                     const TrackParams& tp, double gate) {
  const Track& stale = h.tracks[j];
  if (stale.since_hit_s < tp.duplicate_after_s) return false;
  for (std::size_t k = 0; k < h.tracks.size(); ++k) {
    // The fresh one must have been seen more than at its birth: one false
    // detection beside a robot that is hidden for a moment does not replace it.
    const Track& fresh = h.tracks[k];
    if (k == j || fresh.since_hit_s >= tp.duplicate_after_s || fresh.log_odds <= tp.log_odds_initial) continue;
    // Hidden behind the fresh one from here: not seen, but not the same robot.
    if (hidden_behind(estimates[j].state.head<2>(), estimates[k].state.head<2>(), h.ekf.robot_pose(0), tp)) continue;
    const Eigen::Vector2d d = estimates[j].state.head<2>() - estimates[k].state.head<2>();
    const Eigen::Matrix2d S = estimates[j].covariance.topLeftCorner<2, 2>() + estimates[k].covariance.topLeftCorner<2, 2>();
    if (d.dot(S.ldlt().solve(d)) <= gate) return true;
  }
  return false;
}

}  // namespace

MovingEstimate moving_model(const AugmentedEkf& ekf, int object) {
  return {ekf.object_state(object), ekf.object_covariance(object)};
}

MovingEstimate track_estimate(const Hypothesis& h, std::size_t track) {
  const Track& t = h.tracks[track];
  return combined_estimate(t.moving_probability, t.standing, moving_model(h.ekf, static_cast<int>(track)));
}

void predict_tracks(Hypothesis& h, double dt, const ObjectModelParams& standing_step, double accel_sigma) {
  for (std::size_t j = 0; j < h.tracks.size(); ++j) {
    Track& t = h.tracks[j];
    const int object = static_cast<int>(j);
    predict_standing(t.moving_probability, t.standing, moving_model(h.ekf, object), standing_step);
    h.ekf.predict_object(object, dt, accel_sigma);
    t.since_hit_s += dt;
  }
}

std::size_t remove_lost_tracks(Hypothesis& h, double dt, const TrackParams& tp, double gate,
                               const core::FieldRect& carpet) {
  std::vector<MovingEstimate> estimates;
  estimates.reserve(h.tracks.size());
  for (std::size_t j = 0; j < h.tracks.size(); ++j) estimates.push_back(track_estimate(h, j));
  std::vector<bool> duplicate(h.tracks.size(), false);
  for (std::size_t j = 0; j < h.tracks.size(); ++j) duplicate[j] = stale_duplicate(h, estimates, j, tp, gate);
  std::size_t removed = 0;
  for (std::size_t j = h.tracks.size(); j-- > 0;) {
    Track& t = h.tracks[j];
    t.below_zero_s = t.log_odds < 0.0 ? t.below_zero_s + dt : 0.0;
    const MovingEstimate& e = estimates[j];
    const double sigma = std::sqrt(std::max(e.covariance(0, 0), e.covariance(1, 1)));
    // No robot stands beyond the carpet: a track predicted there has left.
    const core::Point2<core::FieldFrame> at(e.state.head<2>());
    if (t.below_zero_s >= tp.removal_time_s || t.since_hit_s >= tp.forget_after_s ||
        sigma > tp.max_position_sigma_mm || !carpet.contains(at) || duplicate[j]) {
      h.ekf.remove_object(static_cast<int>(j));
      h.tracks.erase(h.tracks.begin() + static_cast<std::ptrdiff_t>(j));
      ++removed;
    }
  }
  return removed;
}

void miss_unseen_tracks(Hypothesis& h, int observer, const ViewCone& view, const TrackParams& tp) {
  const core::RobotPose pose = h.ekf.robot_pose(observer);
  for (std::size_t j = 0; j < h.tracks.size(); ++j) {
    Track& t = h.tracks[j];
    if (t.seen) continue;
    // Occlusion is not modelled here: a track behind another one also counts
    // as should-have-been-seen. (Leaving out the hidden ones, also from the
    // own view only, kept false tracks behind real ones alive until they were
    // forgotten: the default game's opponents, seed 2, 95 -> 168 mm.) The
    // duplicate test does model it (stale_duplicate).
    const Eigen::Vector2d p = track_estimate(h, j).state.head<2>();
    const auto local = pose.inverse() * core::Point2<core::FieldFrame>(p);
    if (local.norm() <= view.max_range_mm &&
        std::abs(core::angle_difference(local.angle(), view.centre_bearing_rad)) <= view.half_angle_rad) {
      t.log_odds -= tp.log_odds_miss;
    }
  }
}

bool next_to_a_track(const Hypothesis& h, const Eigen::Vector2d& at, double min_distance_mm) {
  for (std::size_t j = 0; j < h.tracks.size(); ++j) {
    if ((track_estimate(h, j).state.head<2>() - at).norm() < min_distance_mm) return true;
  }
  return false;
}

void start_track(Hypothesis& h, const Observation& o, std::uint32_t id, core::Nanoseconds stamp,
                 const TrackParams& tp, const MovingObjectParams& mo) {
  const int j = h.ekf.add_object(o.observer, o.points[0], mo.initial_velocity_sigma_mm_s * mo.initial_velocity_sigma_mm_s);
  Track t;
  t.id = id;
  t.team = o.team == kNotOwnTeam ? 0 : o.team;
  t.log_odds = tp.log_odds_initial;
  t.moving_probability = mo.initial_moving_probability;
  t.standing.position = h.ekf.object_state(j).head<2>();
  t.standing.covariance = h.ekf.object_covariance(j).topLeftCorner<2, 2>();
  t.first_seen = t.last_seen = stamp;
  t.seen = true;
  h.tracks.push_back(t);
}

void count_hit(Track& t, core::Nanoseconds stamp, const TrackParams& tp) {
  t.since_hit_s = 0.0;
  t.log_odds = std::min(t.log_odds + tp.log_odds_hit, tp.log_odds_max);
  t.seen = true;
  t.last_seen = std::max(t.last_seen, stamp);
}

}  // namespace slat::perception::localization
