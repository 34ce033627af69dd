#include "slat/perception/localization/localizer.hpp"

#include "slat/perception/localization/ball_kicks.hpp"
#include "slat/perception/localization/odometry_calibration.hpp"
#include "slat/perception/localization/prediction.hpp"
#include "slat/perception/localization/relocalization.hpp"
#include "slat/perception/localization/tracks.hpp"
#include "slat/perception/localization/world_model_output.hpp"

#include <algorithm>
#include <memory>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <variant>

namespace slat::perception::localization {

// --- set-up -----------------------------------------------------------------

Localizer::Localizer(const LocalizationParams& params, const core::FieldModel& field, int own_player,
                     std::uint8_t own_jersey)
    : params_(params),
      field_(&field),
      association_(params, field, own_jersey),
      own_player_(own_player),
      own_jersey_(own_jersey),
      ball_(params.ball, ball_area(field)),
      history_(params.history) {
  if (own_player < 1 || own_player > static_cast<int>(WorldModel::kMaxTeammates)) {
    throw std::invalid_argument("Localizer: player must be in [1,7], got " + std::to_string(own_player));
  }
  carpet_ = field.carpet_area();
  reset(StartSituation::ready_sidelines, 0);
}

void Localizer::reset(StartSituation situation, core::Nanoseconds stamp) {
  reset(initial_poses(situation, own_player_, params_.initial_poses, *field_), stamp, false);
}

bool Localizer::restart_unless_there(StartSituation situation, core::Nanoseconds stamp) {
  const auto guesses = initial_poses(situation, own_player_, params_.initial_poses, *field_);
  if (stands_at_one_of(best().ekf, guesses)) return false;
  reset(guesses, stamp, false);
  return true;
}

void Localizer::reset(const std::vector<PoseGuess>& guesses, core::Nanoseconds stamp, bool with_mirror) {
  if (guesses.empty()) throw std::invalid_argument("Localizer::reset: no pose hypotheses");
  // The odometry's calibration belongs to the robot, not to where it stands:
  // it outlives a new start.
  const std::optional<OdometryCalibration> calibration =
      calibration_for_restart(params_.odometry.calibration, hypotheses_);
  hypotheses_ = start_hypotheses(guesses, with_mirror, calibration, own_player_, params_.association.max_hypotheses);
  history_.clear();
  if (stamp > now_) now_ = stamp;
  started_ = started_ || stamp > 0;
}

void Localizer::relocalize(bool with_mirror) {
  hypotheses_ = widened(hypotheses_.front(), with_mirror, params_.association);
  if (!history_.replaying()) ++stats_.relocalizations;
}

ViewCone Localizer::default_view() const {
  return {0.0, params_.tracks.view_half_angle_rad, params_.tracks.view_max_range_mm};
}

// --- inputs -----------------------------------------------------------------

void Localizer::predict(core::Nanoseconds stamp, const core::OdometryDelta& odometry) {
  if (!started_) {
    now_ = stamp;
    started_ = true;
  }
  if (stamp < now_) return;  // time only goes forward
  Event e{{stamp, 0, next_order_++}, OdometryEvent{now_, odometry}};
  now_ = stamp;
  history_.append(std::move(e), hypotheses_, now_, process_events());
  ball_.predict(stamp);
}

void Localizer::update_keyframe(core::Nanoseconds stamp, const Detections& detections) {
  update_keyframe(stamp, detections, default_view());
}

void Localizer::update_keyframe(core::Nanoseconds stamp, const Detections& detections, const ViewCone& view) {
  if (!started_ || stamp > now_) predict(stamp, core::OdometryDelta());
  stamp = std::max(stamp, now_);
  history_.append({{stamp, 1, next_order_++},
                   KeyframeEvent{std::make_shared<const Detections>(detections), view,
                                 last_own_keyframe_ ? std::optional(core::to_seconds(stamp - *last_own_keyframe_))
                                                    : std::nullopt}},
                  hypotheses_, now_, process_events());
  last_own_keyframe_ = stamp;
  if (detections.ball.valid) {
    const auto& ekf = best().ekf;
    ball_.update(ball_in_field(stamp, ekf.robot_pose(0), ekf.robot_covariance(0), polar(detections.ball.measurement)));
  }
}

std::optional<BallKick> Localizer::own_kick(core::Nanoseconds stamp, bool left_foot) {
  if (!started_ || !ball_.valid()) return std::nullopt;
  const std::optional<BallKick> k = own_kick_of(best().ekf, ball_, stamp, left_foot, params_.ball.own_kick);
  if (!k || !ball_.kick(*k)) return std::nullopt;
  return k;
}

MessageResult Localizer::add_teammate_message(const net::TeamMeasurement& m) {
  if (m.player < 1 || m.player > static_cast<int>(WorldModel::kMaxTeammates) || m.player == own_player_ ||
      !started_) {
    return MessageResult::ignored;
  }
  TeammateBook& book = mates_[static_cast<std::size_t>(m.player - 1)];
  const std::optional<TeammateBook::News> news = book.news(m);
  if (!news) {
    ++stats_.dropped_duplicates;
    return MessageResult::duplicate;
  }
  const EventKey key{std::min(m.stamp_ns, now_), 2, next_order_++};
  const bool late = history_.is_late(key);
  const bool too_old = history_.too_old(key, now_);
  // Too old, its odometry is lost to us: the next message's random walk covers it.
  book.record(m, too_old ? news->lost + 1 : 0);
  if (too_old) {
    ++stats_.dropped_too_old;
    return MessageResult::too_old;
  }
  Event e{key, TeamEvent{std::make_shared<const net::TeamMeasurement>(m), news->since_previous_s, news->lost}};
  if (!late) {
    history_.append(std::move(e), hypotheses_, now_, process_events());
  } else {
    history_.insert_late(std::move(e), hypotheses_, process_events());
    ++stats_.late_messages;
  }
  ++stats_.teammate_messages;
  take_teammates_ball(m, key.stamp);
  return late ? MessageResult::applied_late : MessageResult::applied;
}

void Localizer::take_teammates_ball(const net::TeamMeasurement& m, core::Nanoseconds stamp) {
  const auto& h = best();
  const int slot = h.slot_of(m.player);
  if (m.kick_stamp_ns != 0 && slot >= 0 && ball_.valid() &&
      kicked_by(h.ekf, slot, ball_, m.kick_stamp_ns, params_.ball.own_kick)) {
    ball_.kick(reported_kick(m));
  }
  if (slot >= 0 && m.ball_count > 0) {
    ball_.update(ball_in_field(stamp, h.ekf.robot_pose(slot), h.ekf.robot_covariance(slot), wire_polar(m.ball[0])));
  }
}

void Localizer::teammate_carried(int player) { forget_teammate(hypotheses_, player); }

// --- the history's events -----------------------------------------------------

MeasurementHistory::Apply Localizer::process_events() {
  return [this](const Event& e) { process(e); };
}

void Localizer::process(const Event& e) {
  std::visit(
      [&](const auto& payload) {
        using T = std::decay_t<decltype(payload)>;
        if constexpr (std::is_same_v<T, OdometryEvent>) {
          process_odometry(e.key.stamp, payload);
        } else if constexpr (std::is_same_v<T, KeyframeEvent>) {
          process_keyframe(e.key.stamp, payload);
        } else {
          process_team(e.key.stamp, payload);
        }
      },
      e.payload);
}

void Localizer::process_odometry(core::Nanoseconds to, const OdometryEvent& e) {
  const double dt = std::max(core::to_seconds(to - e.from), 0.0);
  const PredictionStep step = prediction_step(params_, e.delta, dt);
  for (auto& h : hypotheses_) {
    predict_hypothesis(h, step);
    const std::size_t removed = remove_lost_tracks(h, dt, params_.tracks, params_.association.gate, carpet_);
    if (!history_.replaying() && &h == &hypotheses_.front()) stats_.tracks_removed += removed;
  }
}

void Localizer::process_keyframe(core::Nanoseconds stamp, const KeyframeEvent& e) {
  run_update(stamp, own_observations(*e.detections, e.since_previous_s, params_.association), &e.view);
  const auto& ap = params_.association;
  if (best().lost_streak >= ap.lost_keyframes && best().lost_streak_measurements >= ap.lost_min_measurements) {
    relocalize_near(*e.detections, e.view);
  }
}

void Localizer::relocalize_near(const Detections& d, const ViewCone& view) {
  // Lost while walking: the robot is still near where it was believed, not
  // on the mirrored field (that takes being carried), so no mirror here.
  relocalize(false);
  add_explanations_nearby(hypotheses_, d, view, params_, *field_, carpet_);
}

void Localizer::process_team(core::Nanoseconds stamp, const TeamEvent& e) {
  const auto& m = *e.message;
  const int slot = follow_teammate(hypotheses_, m, e.since_previous_s, e.lost, params_.odometry, params_.teammates);
  if (slot < 0) return;
  // A teammate's messages are its keyframes; 0 is its first (a repeated stamp was dropped).
  const std::optional<double> since_previous =
      e.since_previous_s > 0.0 ? std::optional(e.since_previous_s) : std::nullopt;
  run_update(stamp, team_observations(m, slot, since_previous, params_.association, own_jersey_), nullptr);
  if (m.view_range_mm > 0) {
    const ViewCone view{m.view_bearing_rad, m.view_half_angle_rad, m.view_range_mm};
    for (auto& h : hypotheses_) {
      if (const int observer = h.slot_of(m.player); observer > 0) miss_unseen_tracks(h, observer, view, params_.tracks);
    }
  }
}

void Localizer::run_update(core::Nanoseconds stamp, const std::vector<Observation>& observations,
                           const ViewCone* own_view) {
  new_tracks_.begin_update(observations.size());
  std::size_t budget = params_.association.max_branches_per_update;
  const Association::Update update{observations, stamp, budget, new_tracks_};
  std::vector<Hypothesis> all;
  for (auto& h : hypotheses_) {
    h.tally = {};
    for (auto& t : h.tracks) t.seen = false;
    std::vector<Hypothesis> branches = association_.associate(h, update);
    all.push_back(std::move(h));
    for (auto& b : branches) all.push_back(std::move(b));
  }
  if (!history_.replaying()) stats_.tracks_created += new_tracks_.created();
  for (auto& h : all) {
    if (own_view) {
      miss_unseen_tracks(h, 0, *own_view, params_.tracks);
      count_lost_streak(h, params_.association.lost_association_ratio);
    }
    h.ekf.symmetrize();
  }
  hypotheses_ = std::move(all);
  manage_hypotheses(hypotheses_, params_.association);
  if (own_view && !history_.replaying()) count_keyframe(stats_, best().tally);
}

// --- output -----------------------------------------------------------------

core::OdometryDelta Localizer::corrected_odometry(const core::OdometryDelta& delta) const {
  return localization::corrected_odometry(best().ekf, delta);
}

WorldModel Localizer::world_model() const {
  return make_world_model(now_, hypotheses_, ball_, mates_, stats_, params_.tracks.report_min_log_odds);
}

}  // namespace slat::perception::localization
