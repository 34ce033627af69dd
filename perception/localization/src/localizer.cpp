#include "slat/perception/localization/localizer.hpp"

#include "slat/core/angle.hpp"
#include "slat/core/chi_square.hpp"
#include "slat/perception/localization/pose_from_one_frame.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <utility>

namespace slat::perception::localization {

namespace {

constexpr std::uint8_t kNotOwnTeam = 255;  // an opponent whose jersey is not known
constexpr std::uint32_t kRestartJump = 64;  // as net::TeamTracker: a sender that restarted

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

double log_add(double a, double b) {
  const double m = std::max(a, b);
  return m + std::log(std::exp(a - m) + std::exp(b - m));
}

Eigen::Matrix3d matrix3(const std::array<double, 9>& a) {
  Eigen::Matrix3d m;
  m << a[0], a[1], a[2], a[3], a[4], a[5], a[6], a[7], a[8];
  return m;
}

template <class M>
void store(const M& m, double* out) {
  for (int r = 0; r < m.rows(); ++r) {
    for (int c = 0; c < m.cols(); ++c) out[r * m.cols() + c] = m(r, c);
  }
}

PolarMeasurement wire_polar(const net::RangeBearing& m) {
  PolarMeasurement p;
  p.z << m.range_mm, m.bearing_rad;
  p.R << std::max(m.covariance[0], 1.0), m.covariance[1], m.covariance[1], std::max(m.covariance[2], 1e-6);
  return p;
}

/// The field point a polar measurement names, seen from `observer`, and its
/// covariance with the observer's pose uncertainty.
BallMeasurement on_field(const AugmentedEkf& ekf, int observer, const PolarMeasurement& m) {
  return ball_in_field(0, ekf.robot_pose(observer), ekf.robot_covariance(observer), m);
}

/// A track's moving model: its block of the EKF.
MovingEstimate moving_model(const AugmentedEkf& ekf, int object) {
  return {ekf.object_state(object), ekf.object_covariance(object)};
}

bool is_corner(LandmarkKind k) {
  return k == LandmarkKind::l_corner || k == LandmarkKind::t_corner || k == LandmarkKind::x_corner;
}

}  // namespace

// --- what a measurement is, before association ------------------------------

struct Localizer::Observation {
  enum class Kind { landmark, line, robot };
  Kind kind = Kind::landmark;
  int observer = 0;  // robot slot
  bool own = true;   // the own keyframe (statistics, lost detection, view)
  LandmarkKind landmark = LandmarkKind::l_corner;
  bool has_direction = false;
  double direction = 0.0;  // robot frame
  std::array<PolarMeasurement, 2> points{};
  int point_count = 1;
  std::uint8_t team = 0;  // robots: jersey, 0 unknown, kNotOwnTeam
  std::size_t index = 0;  // position in the update (shared new-track ids)
};

struct Localizer::Candidate {
  enum class Target { map_point, map_line, robot, track };
  Target target = Target::map_point;
  int index = 0;  // feature, robot slot or track
  Innovation innovation;
};

int Hypothesis::slot_of(int player) const {
  const auto it = std::find(players.begin(), players.end(), player);
  return it == players.end() ? -1 : static_cast<int>(it - players.begin());
}

// --- set-up -----------------------------------------------------------------

Localizer::Localizer(const LocalizationParams& params, const core::FieldModel& field, int own_player,
                     std::uint8_t own_jersey)
    : params_(params), field_(&field), own_player_(own_player), own_jersey_(own_jersey), ball_(params.ball, ball_area(field)) {
  if (own_player < 1 || own_player > static_cast<int>(WorldModel::kMaxTeammates)) {
    throw std::invalid_argument("Localizer: player must be in [1,7], got " + std::to_string(own_player));
  }
  gate_1dof_ = one_dof_gate(params_.association.gate);
  carpet_ = field.carpet_area();
  auto kind_of = [](core::CornerType t) {
    switch (t) {
      case core::CornerType::L: return LandmarkKind::l_corner;
      case core::CornerType::T: return LandmarkKind::t_corner;
      case core::CornerType::X: return LandmarkKind::x_corner;
    }
    return LandmarkKind::l_corner;
  };
  for (const auto& c : field.corners()) {
    const double period = c.type == core::CornerType::X ? core::kPi / 2.0 : 2.0 * core::kPi;
    point_features_[static_cast<std::size_t>(kind_of(c.type))].push_back(
        {c.position.vec(), true, c.direction, period});
    // A T whose stem detection saw run on past the bar (into a goal's net,
    // seen from inside the goal) is detected as an X: an X may be a T, its
    // direction then known up to quarter turns like an X's.
    if (c.type == core::CornerType::T) {
      point_features_[static_cast<std::size_t>(LandmarkKind::x_corner)].push_back(
          {c.position.vec(), true, c.direction, core::kPi / 2.0});
    }
  }
  point_features_[static_cast<std::size_t>(LandmarkKind::centre_circle)].push_back(
      {field.centre_circle().centre.vec(), false, 0.0, 0.0});
  for (const auto& m : field.penalty_marks()) {
    point_features_[static_cast<std::size_t>(LandmarkKind::penalty_mark)].push_back({m.vec(), false, 0.0, 0.0});
  }
  for (const auto& p : field.goal_posts()) {
    point_features_[static_cast<std::size_t>(LandmarkKind::goal_post)].push_back(
        {p.position.vec(), false, 0.0, 0.0});
  }
  for (const auto& l : field.lines()) {
    const Eigen::Vector2d d = l.segment.direction();
    line_features_.push_back({l.segment.a.vec(), d, Eigen::Vector2d(-d.y(), d.x()), l.segment.length()});
  }
  reset(StartSituation::ready_sidelines, 0);
}

void Localizer::reset(StartSituation situation, core::Nanoseconds stamp) {
  reset(initial_poses(situation, own_player_, params_.initial_poses, *field_), stamp, false);
}

bool Localizer::restart_unless_there(StartSituation situation, core::Nanoseconds stamp) {
  const auto guesses = initial_poses(situation, own_player_, params_.initial_poses, *field_);
  const auto& ekf = best().ekf;
  const core::RobotPose own = ekf.robot_pose(0);
  const Eigen::Matrix3d own_covariance = ekf.robot_covariance(0);
  for (const auto& g : guesses) {
    const Eigen::Vector3d error(own.x() - g.pose.x(), own.y() - g.pose.y(),
                                core::normalize_angle(own.theta() - g.pose.theta()));
    const Eigen::LDLT<Eigen::Matrix3d> ldlt(own_covariance + g.covariance);
    if (ldlt.info() == Eigen::Success && error.dot(ldlt.solve(error)) <= core::kChiSquare3Dof99) return false;
  }
  reset(guesses, stamp, false);
  return true;
}

void Localizer::reset(const std::vector<PoseGuess>& guesses, core::Nanoseconds stamp, bool with_mirror) {
  if (guesses.empty()) throw std::invalid_argument("Localizer::reset: no pose hypotheses");
  // The odometry's calibration belongs to the robot, not to where it stands:
  // it outlives a new start.
  const std::optional<OdometryCalibration> calibration = odometry_calibration_for_reset();
  hypotheses_.clear();
  for (const auto& g : guesses) {
    for (int m = 0; m < (with_mirror ? 2 : 1); ++m) {
      Hypothesis h;
      h.ekf = AugmentedEkf(m == 0 ? g.pose : mirrored(g.pose), g.covariance);
      if (calibration) h.ekf.add_odometry_calibration(*calibration);
      h.players = {own_player_};
      hypotheses_.push_back(std::move(h));
    }
  }
  if (hypotheses_.size() > params_.association.max_hypotheses) hypotheses_.resize(params_.association.max_hypotheses);
  log_.clear();
  snapshots_.clear();
  if (stamp > now_) now_ = stamp;
  started_ = started_ || stamp > 0;
}

std::optional<OdometryCalibration> Localizer::odometry_calibration_for_reset() const {
  const auto& cp = params_.odometry.calibration;
  if (!cp.enabled) return std::nullopt;
  if (!hypotheses_.empty() && best().ekf.calibrated()) return best().ekf.odometry_calibration();
  OdometryCalibration prior;
  const double scale = cp.scale_sigma * cp.scale_sigma;
  prior.covariance.diagonal() << scale, scale, scale, cp.drift_sigma_rad_per_m * cp.drift_sigma_rad_per_m;
  return prior;
}

void Localizer::relocalize(bool with_mirror) {
  Hypothesis base = hypotheses_.front();
  const Eigen::Matrix3d wide =
      pose_covariance(params_.association.relocalize_sigma_mm, params_.association.relocalize_sigma_mm,
               params_.association.relocalize_sigma_rad);
  const core::RobotPose pose = base.ekf.robot_pose(0);
  base.ekf.reset_robot(0, pose, wide);
  base.log_weight = 0.0;
  base.lost_streak = 0;
  base.lost_streak_measurements = 0;
  hypotheses_ = {base};
  if (with_mirror) {
    Hypothesis mirror = std::move(base);
    mirror.ekf.reset_robot(0, mirrored(pose), wide);
    hypotheses_.push_back(std::move(mirror));
  }
  if (!replaying_) ++stats_.relocalizations;
}

ViewCone Localizer::default_view() const {
  return {0.0, params_.tracks.view_half_angle_rad, params_.tracks.view_max_range_mm};
}

PolarMeasurement Localizer::polar(const RangeBearing& m) {
  PolarMeasurement p;
  p.z << m.range_mm, m.bearing_rad;
  const double var_r = std::max(static_cast<double>(m.var_range), 1.0);
  const double var_b = std::max(static_cast<double>(m.var_bearing), 1e-6);
  const double cov = m.cov_range_bearing;
  p.R << var_r, cov, cov, var_b;
  return p;
}

Eigen::Matrix3d Localizer::odometry_noise(const core::OdometryDelta& delta, double dt) const {
  const auto sigma = odometry_sigma(params_.odometry, delta, dt);
  return pose_covariance(sigma.translation_mm, sigma.translation_mm, sigma.rotation_rad);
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
  append(std::move(e));
  ball_.predict(stamp);
}

void Localizer::update_keyframe(core::Nanoseconds stamp, const Detections& detections) {
  update_keyframe(stamp, detections, default_view());
}

void Localizer::update_keyframe(core::Nanoseconds stamp, const Detections& detections, const ViewCone& view) {
  if (!started_ || stamp > now_) predict(stamp, core::OdometryDelta());
  stamp = std::max(stamp, now_);
  append({{stamp, 1, next_order_++},
          KeyframeEvent{std::make_shared<const Detections>(detections), view,
                        last_own_keyframe_ ? std::optional(core::to_seconds(stamp - *last_own_keyframe_))
                                           : std::nullopt}});
  last_own_keyframe_ = stamp;
  if (detections.ball.valid) {
    const auto& ekf = best().ekf;
    ball_.update(ball_in_field(stamp, ekf.robot_pose(0), ekf.robot_covariance(0), polar(detections.ball.measurement)));
  }
}

bool Localizer::kicked_by(const Hypothesis& h, int slot, core::Nanoseconds kick_stamp) const {
  // Our ball lay where the teammate could reach it when it kicked (its pose
  // and our ball each within about three sigmas): else it kicked a ball we
  // do not know of, and setting ours rolling would only mislead. Where the
  // ball lay then, not now: by the time the message comes, we may have
  // seen it roll away from the teammate's feet already.
  const auto then = ball_.position_at(kick_stamp);
  const Eigen::Vector2d ball = then ? then->first : Eigen::Vector2d(ball_.state().head<2>());
  const Eigen::Matrix2d ball_P = then ? then->second : Eigen::Matrix2d(ball_.covariance().topLeftCorner<2, 2>());
  const Eigen::Vector2d mate = h.ekf.robot_pose(slot).translation();
  const double spread = std::sqrt(h.ekf.robot_covariance(slot).topLeftCorner<2, 2>().trace() + ball_P.trace());
  return (ball - mate).norm() <= params_.ball.own_kick.ahead_max_mm + 3.0 * spread;
}

std::optional<BallKick> Localizer::own_kick(core::Nanoseconds stamp, bool left_foot) {
  if (!started_ || !ball_.valid()) return std::nullopt;
  const auto& kick = params_.ball.own_kick;
  const auto& ekf = best().ekf;
  const core::RobotPose own = ekf.robot_pose(0);
  const Eigen::Vector2d ball = ball_.state().head<2>();
  const auto in_robot = own.inverse() * core::Point2<core::FieldFrame>(ball.x(), ball.y());
  const double foot_y = left_foot ? kick.foot_offset_mm : -kick.foot_offset_mm;
  if (in_robot.x < kick.ahead_min_mm || in_robot.x > kick.ahead_max_mm ||
      std::abs(in_robot.y - foot_y) > kick.across_mm) {
    return std::nullopt;  // the foot swung at nothing the estimate knows of
  }
  // Along the heading at the kick's speed; across it, the kick's spread
  // and the heading's own uncertainty.
  const Eigen::Vector2d along(std::cos(own.theta()), std::sin(own.theta()));
  const Eigen::Vector2d across(-along.y(), along.x());
  const double direction_var = std::pow(core::deg_to_rad(kick.direction_sigma_deg), 2) + ekf.robot_covariance(0)(2, 2);
  const double across_sigma2 = kick.speed_mm_s * kick.speed_mm_s * direction_var;
  BallKick k;
  k.stamp = stamp;
  k.velocity = kick.speed_mm_s * along;
  k.velocity_covariance = kick.speed_sigma_mm_s * kick.speed_sigma_mm_s * along * along.transpose() +
                          across_sigma2 * across * across.transpose();
  if (!ball_.kick(k)) return std::nullopt;
  return k;
}

MessageResult Localizer::add_teammate_message(const net::TeamMeasurement& m) {
  if (m.player < 1 || m.player > static_cast<int>(WorldModel::kMaxTeammates) || m.player == own_player_ ||
      !started_) {
    return MessageResult::ignored;
  }
  MateBook& book = mates_[static_cast<std::size_t>(m.player - 1)];
  const bool restart = book.seen && m.sequence + kRestartJump < book.sequence;
  if (book.seen && !restart && (m.sequence <= book.sequence || m.stamp_ns <= book.stamp)) {
    ++stats_.dropped_duplicates;
    return MessageResult::duplicate;
  }
  std::uint32_t lost = book.pending_lost;
  if (book.seen && !restart) lost += m.sequence - book.sequence - 1;
  const double since = book.seen && !restart ? core::to_seconds(m.stamp_ns - book.stamp) : 0.0;
  const EventKey key{std::min(m.stamp_ns, now_), 2, next_order_++};
  const bool late = !log_.empty() && key < log_.back().key;
  const bool too_old = key.stamp < now_ - core::from_seconds(params_.history.duration_s) ||
                       (late && (snapshots_.empty() || key < snapshots_.front().before));
  book.seen = true;
  book.sequence = m.sequence;
  book.stamp = m.stamp_ns;
  if (too_old) {
    // Its odometry is lost to us: the next message's random walk covers it.
    book.pending_lost = lost + 1;
    ++stats_.dropped_too_old;
    return MessageResult::too_old;
  }
  book.pending_lost = 0;
  Event e{key, TeamEvent{std::make_shared<const net::TeamMeasurement>(m), since, lost}};
  if (!late) {
    append(std::move(e));
  } else {
    // Split the odometry step that spans the message's stamp at the stamp.
    for (std::size_t i = 0; i < log_.size(); ++i) {
      auto* odo = std::get_if<OdometryEvent>(&log_[i].payload);
      if (!odo || !(odo->from < key.stamp && key.stamp < log_[i].key.stamp)) continue;
      const double s = static_cast<double>(key.stamp - odo->from) / static_cast<double>(log_[i].key.stamp - odo->from);
      const core::OdometryDelta first = core::interpolate(core::OdometryDelta(), odo->delta, s);
      const core::OdometryDelta rest = first.inverse() * odo->delta;
      Event head{{key.stamp, 0, log_[i].key.order}, OdometryEvent{odo->from, first}};
      odo->from = key.stamp;
      odo->delta = rest;
      log_.insert(log_.begin() + static_cast<std::ptrdiff_t>(i), std::move(head));
      break;
    }
    const auto pos = std::upper_bound(log_.begin(), log_.end(), key,
                                      [](const EventKey& k, const Event& ev) { return k < ev.key; });
    log_.insert(pos, std::move(e));
    replay_from(key);
    ++stats_.late_messages;
  }
  ++stats_.teammate_messages;
  const auto& h = best();
  const int slot = h.slot_of(m.player);
  if (m.kick_stamp_ns != 0 && slot >= 0 && ball_.valid() && kicked_by(h, slot, m.kick_stamp_ns)) {
    // The teammate's kick, as it took it itself (its velocity in the field).
    BallKick kick;
    kick.stamp = m.kick_stamp_ns;
    kick.velocity = {m.kick_vx_mm_s, m.kick_vy_mm_s};
    const auto& c = m.kick_velocity_covariance;
    kick.velocity_covariance << c[0], c[1], c[1], c[2];
    ball_.kick(kick);
  }
  if (slot >= 0 && m.ball_count > 0) {
    ball_.update(ball_in_field(key.stamp, h.ekf.robot_pose(slot), h.ekf.robot_covariance(slot), wire_polar(m.ball[0])));
  }
  return late ? MessageResult::applied_late : MessageResult::applied;
}

// --- history ----------------------------------------------------------------

void Localizer::append(Event e) {
  take_snapshot_if_due(e.key);
  process(e);
  log_.push_back(std::move(e));
  forget_old_history();
}

void Localizer::take_snapshot_if_due(const EventKey& next) {
  if (snapshots_.empty() ||
      next.stamp - snapshots_.back().before.stamp >= core::from_seconds(params_.history.snapshot_period_s)) {
    snapshots_.push_back({next, hypotheses_});
  }
}

void Localizer::forget_old_history() {
  const core::Nanoseconds horizon = now_ - core::from_seconds(params_.history.duration_s);
  while (snapshots_.size() >= 2 && snapshots_[1].before.stamp <= horizon) snapshots_.pop_front();
  while (!log_.empty() && !snapshots_.empty() && log_.front().key < snapshots_.front().before) log_.pop_front();
}

void Localizer::replay_from(const EventKey& key) {
  std::size_t s = 0;
  while (s + 1 < snapshots_.size() && snapshots_[s + 1].before <= key) ++s;
  snapshots_.resize(s + 1);
  hypotheses_ = snapshots_.back().hypotheses;
  const EventKey start = snapshots_.back().before;
  replaying_ = true;
  bool first = true;
  for (const Event& e : log_) {
    if (e.key < start) continue;
    if (!first) take_snapshot_if_due(e.key);
    first = false;
    process(e);
  }
  replaying_ = false;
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

// --- prediction -------------------------------------------------------------

void Localizer::process_odometry(core::Nanoseconds to, const OdometryEvent& e) {
  const double dt = std::max(core::to_seconds(to - e.from), 0.0);
  const auto& mo = params_.moving_objects;
  const auto& tm = params_.teammates;
  const Eigen::Matrix3d Q = odometry_noise(e.delta, dt);
  const Eigen::Matrix3d walk = pose_covariance(tm.walk_sigma_mm_per_sqrt_s, tm.walk_sigma_mm_per_sqrt_s,
                                        tm.turn_sigma_rad_per_sqrt_s) * dt;
  ObjectModelParams standing_step;
  standing_step.switch_probability = 1.0 - std::exp(-mo.switch_rate_per_s * dt);
  standing_step.stationary_variance = mo.stationary_sigma_mm_per_sqrt_s * mo.stationary_sigma_mm_per_sqrt_s * dt;
  standing_step.min_probability = mo.min_model_probability;
  const double change = params_.odometry.calibration.change_per_sqrt_s;
  const Eigen::Matrix4d calibration_noise = Eigen::Matrix4d::Identity() * (change * change * dt);
  for (auto& h : hypotheses_) {
    h.ekf.predict_odometry(0, e.delta, Q);
    h.ekf.add_calibration_noise(calibration_noise);
    for (int r = 1; r < h.ekf.robot_count(); ++r) h.ekf.add_robot_noise(r, walk);
    for (std::size_t j = 0; j < h.tracks.size(); ++j) {
      Track& t = h.tracks[j];
      const int object = static_cast<int>(j);
      predict_standing(t.moving_probability, t.standing, moving_model(h.ekf, object), standing_step);
      h.ekf.predict_object(object, dt, mo.accel_sigma_mm_s2);
      t.since_hit_s += dt;
    }
    manage_tracks(h, dt);
  }
}

void Localizer::manage_tracks(Hypothesis& h, double dt) {
  const auto& tp = params_.tracks;
  std::vector<MovingEstimate> estimates;
  estimates.reserve(h.tracks.size());
  for (std::size_t j = 0; j < h.tracks.size(); ++j) estimates.push_back(track_estimate(h, j));
  std::vector<bool> duplicate(h.tracks.size(), false);
  for (std::size_t j = 0; j < h.tracks.size(); ++j) duplicate[j] = stale_duplicate(h, estimates, j);
  for (std::size_t j = h.tracks.size(); j-- > 0;) {
    Track& t = h.tracks[j];
    t.below_zero_s = t.log_odds < 0.0 ? t.below_zero_s + dt : 0.0;
    const MovingEstimate& e = estimates[j];
    const double sigma = std::sqrt(std::max(e.covariance(0, 0), e.covariance(1, 1)));
    // No robot stands beyond the carpet: a track predicted there has left.
    const core::Point2<core::FieldFrame> at(e.state.head<2>());
    if (t.below_zero_s >= tp.removal_time_s || t.since_hit_s >= tp.forget_after_s ||
        sigma > tp.max_position_sigma_mm || !carpet_.contains(at) || duplicate[j]) {
      h.ekf.remove_object(static_cast<int>(j));
      h.tracks.erase(h.tracks.begin() + static_cast<std::ptrdiff_t>(j));
      if (!replaying_ && &h == &hypotheses_.front()) ++stats_.tracks_removed;
    }
  }
}

bool Localizer::stale_duplicate(const Hypothesis& h, const std::vector<MovingEstimate>& estimates,
                                std::size_t j) const {
  const auto& tp = params_.tracks;
  const Track& stale = h.tracks[j];
  if (stale.since_hit_s < tp.duplicate_after_s) return false;
  for (std::size_t k = 0; k < h.tracks.size(); ++k) {
    // The fresh one must have been seen more than at its birth: one false
    // detection beside a robot that is hidden for a moment does not replace it.
    const Track& fresh = h.tracks[k];
    if (k == j || fresh.since_hit_s >= tp.duplicate_after_s || fresh.log_odds <= tp.log_odds_initial) continue;
    // Hidden behind the fresh one from here: not seen, but not the same robot.
    if (hidden_behind(estimates[j].state.head<2>(), estimates[k].state.head<2>(), h.ekf.robot_pose(0))) continue;
    const Eigen::Vector2d d = estimates[j].state.head<2>() - estimates[k].state.head<2>();
    const Eigen::Matrix2d S = estimates[j].covariance.topLeftCorner<2, 2>() + estimates[k].covariance.topLeftCorner<2, 2>();
    if (d.dot(S.ldlt().solve(d)) <= params_.association.gate) return true;
  }
  return false;
}

// --- measurement updates ----------------------------------------------------

void Localizer::add_correlated_camera_error(std::vector<Observation>& observations,
                                            std::optional<double> since_previous_s) const {
  // The noise model's camera part counts (1 + rho) / (1 - rho) times: that
  // many frames of an AR(1) error rho apart tell as much as one independent
  // one. The first keyframe, or one long after the previous, is as it was;
  // one at the same instant gets max_scale.
  const auto& c = params_.association.camera_error;
  if (c.correlation_s <= 0.0 || !since_previous_s) return;
  const double rho = std::exp(-std::max(*since_previous_s, 0.0) / c.correlation_s);
  const double extra = (rho < 1.0 ? std::min((1.0 + rho) / (1.0 - rho), c.max_scale) : c.max_scale) - 1.0;
  if (extra <= 0.0) return;
  for (Observation& o : observations) {
    for (int k = 0; k < o.point_count; ++k) {
      auto& p = o.points[static_cast<std::size_t>(k)];
      const double range_sigma = c.range_shift_mm(c.tilt_sigma_rad, p.z[0]);
      p.R(0, 0) += extra * range_sigma * range_sigma;
      p.R(1, 1) += extra * c.yaw_sigma_rad * c.yaw_sigma_rad;
    }
  }
}

std::vector<Localizer::Observation> Localizer::own_observations(const Detections& d,
                                                                std::optional<double> since_previous_s) const {
  const auto& ap = params_.association;
  std::vector<Observation> out;
  auto usable = [&](const PolarMeasurement& p) { return p.z[0] >= ap.min_range_mm; };
  for (std::uint32_t i = 0; i < std::min<std::uint32_t>(d.landmark_count, Detections::kMaxLandmarks); ++i) {
    const auto& l = d.landmarks[i];
    Observation o;
    o.kind = Observation::Kind::landmark;
    o.landmark = l.kind;
    o.has_direction = is_corner(l.kind);
    o.direction = l.direction;
    o.points[0] = polar(l.measurement);
    if (usable(o.points[0])) out.push_back(o);
  }
  for (std::uint32_t i = 0; i < std::min<std::uint32_t>(d.line_count, Detections::kMaxLines); ++i) {
    const auto& l = d.lines[i];
    Observation o;
    o.kind = Observation::Kind::line;
    if (core::distance(l.a, l.b) >= ap.min_line_length_mm) {
      // Both end points lie on the field line: two point-to-line residuals
      // that also fix the heading.
      const auto& n = ap.line_point_noise;
      int k = 0;
      for (const RobotPoint& p : {l.a, l.b}) {
        const double r = p.norm();
        const double sr = n.range_base_mm + n.range_per_mm2 * r * r;
        o.points[static_cast<std::size_t>(k)].z << r, p.angle();
        o.points[static_cast<std::size_t>(k)].R << sr * sr, 0.0, 0.0, n.bearing_rad * n.bearing_rad;
        ++k;
      }
      o.point_count = 2;
      if (!usable(o.points[0]) || !usable(o.points[1])) continue;
    } else {
      o.points[0] = polar(l.closest);
      if (!usable(o.points[0])) continue;
    }
    out.push_back(o);
  }
  for (std::uint32_t i = 0; i < std::min<std::uint32_t>(d.robot_count, Detections::kMaxRobots); ++i) {
    Observation o;
    o.kind = Observation::Kind::robot;
    o.team = d.robots[i].team;
    o.points[0] = polar(d.robots[i].measurement);
    if (usable(o.points[0])) out.push_back(o);
  }
  add_correlated_camera_error(out, since_previous_s);
  for (std::size_t i = 0; i < out.size(); ++i) out[i].index = i;
  return out;
}

std::vector<Localizer::Observation> Localizer::team_observations(const net::TeamMeasurement& m, int observer,
                                                                 std::optional<double> since_previous_s) const {
  std::vector<Observation> out;
  auto add = [&](Observation o) {
    o.observer = observer;
    o.own = false;
    if (o.points[0].z[0] >= params_.association.min_range_mm) out.push_back(o);
  };
  for (std::uint32_t i = 0; i < std::min(m.landmark_count, net::TeamMeasurement::kMaxLandmarks); ++i) {
    const auto& w = m.landmarks[i];
    Observation o;
    o.points[0] = wire_polar(w);
    o.kind = Observation::Kind::landmark;
    switch (static_cast<net::MeasurementKind>(w.kind)) {
      case net::MeasurementKind::line: o.kind = Observation::Kind::line; break;
      case net::MeasurementKind::center_circle: o.landmark = LandmarkKind::centre_circle; break;
      case net::MeasurementKind::corner_l: o.landmark = LandmarkKind::l_corner; break;
      case net::MeasurementKind::corner_t: o.landmark = LandmarkKind::t_corner; break;
      case net::MeasurementKind::corner_x: o.landmark = LandmarkKind::x_corner; break;
      case net::MeasurementKind::penalty_mark: o.landmark = LandmarkKind::penalty_mark; break;
      case net::MeasurementKind::goal_post: o.landmark = LandmarkKind::goal_post; break;
      default: continue;
    }
    add(o);
  }
  auto add_robot = [&](const net::RangeBearing& w, std::uint8_t team) {
    Observation o;
    o.kind = Observation::Kind::robot;
    o.team = team;
    o.points[0] = wire_polar(w);
    add(o);
  };
  for (std::uint32_t i = 0; i < std::min(m.robot_count, net::TeamMeasurement::kMaxRobots); ++i) {
    const auto& w = m.robots[i];
    switch (static_cast<net::MeasurementKind>(w.kind)) {
      case net::MeasurementKind::teammate: add_robot(w, own_jersey_); break;
      case net::MeasurementKind::opponent: add_robot(w, kNotOwnTeam); break;
      default: add_robot(w, w.id); break;  // robot: id is the jersey team, 0 unknown
    }
  }
  for (std::uint32_t i = 0; i < std::min(m.moving_object_count, net::TeamMeasurement::kMaxMovingObjects); ++i) {
    add_robot(m.moving_objects[i], 0);
  }
  add_correlated_camera_error(out, since_previous_s);
  for (std::size_t i = 0; i < out.size(); ++i) out[i].index = i;
  return out;
}

void Localizer::teammate_carried(int player) {
  for (auto& h : hypotheses_) {
    const int slot = h.slot_of(player);
    if (slot <= 0) continue;
    h.ekf.remove_robot(slot);
    h.players.erase(h.players.begin() + slot);
  }
}

void Localizer::process_keyframe(core::Nanoseconds stamp, const KeyframeEvent& e) {
  run_update(stamp, own_observations(*e.detections, e.since_previous_s), &e.view);
  const auto& ap = params_.association;
  if (best().lost_streak >= ap.lost_keyframes && best().lost_streak_measurements >= ap.lost_min_measurements) {
    relocalize_near(*e.detections, e.view);
  }
}

void Localizer::relocalize_near(const Detections& d, const ViewCone& view) {
  // Lost while walking: the robot is still near where it was believed, not
  // on the mirrored field (that takes being carried), so no mirror here.
  relocalize(false);
  // One widened Gaussian snaps to whichever explanation of the next frame
  // lies nearest its drifted mean (on a goal line, a T corner one metre
  // off). The explanations of this frame near it are hypotheses of their
  // own, and the next keyframes weigh them.
  const auto& ap = params_.association;
  const Hypothesis base = hypotheses_.front();
  const core::RobotPose believed = base.ekf.robot_pose(0);
  // Searched around the belief moved onto the carpet, at least a grid cell
  // each way, so that the clipped area is never empty.
  OneFrameSearch search;
  const double cell = search.grid_mm;
  const core::RobotPose at(std::clamp(believed.x(), carpet_.x_min + cell, carpet_.x_max - cell),
                           std::clamp(believed.y(), carpet_.y_min + cell, carpet_.y_max - cell), believed.theta());
  const double reach = std::max(cell, 2.0 * ap.relocalize_sigma_mm);
  // Nobody stands off the carpet: in the goal, the search would otherwise
  // reach 1.5 m behind it, where the net's clutter found explanations.
  search.area = {std::max(carpet_.x_min, at.x() - reach), std::min(carpet_.x_max, at.x() + reach),
                 std::max(carpet_.y_min, at.y() - reach), std::min(carpet_.y_max, at.y() + reach)};
  search.heading_rad = at.theta();
  search.heading_half_range_rad = 2.0 * ap.relocalize_sigma_rad;
  for (const auto& found : poses_from_one_frame(params_, *field_, d, view, search)) {
    if (hypotheses_.size() >= ap.max_hypotheses) break;
    Hypothesis h = base;
    h.ekf.reset_robot(0, found.pose, 4.0 * found.covariance);
    hypotheses_.push_back(std::move(h));
  }
}

void Localizer::process_team(core::Nanoseconds stamp, const TeamEvent& e) {
  const auto& m = *e.message;
  const auto& tm = params_.teammates;
  const Eigen::Matrix3d reported_cov = matrix3(m.pose_covariance);
  const core::RobotPose reported(m.pose_x_mm, m.pose_y_mm, m.pose_theta_rad);
  const bool confident = std::sqrt(std::max(reported_cov(0, 0), reported_cov(1, 1))) <= tm.max_reported_sigma_mm &&
                         reported_cov.determinant() > 0.0;
  const core::OdometryDelta delta(m.odom_dx_mm, m.odom_dy_mm, m.odom_dtheta_rad);
  int slot = -1;
  for (auto& h : hypotheses_) {
    slot = h.slot_of(m.player);
    if (slot < 0) {
      if (!confident) continue;  // its measurements need its pose
      slot = h.ekf.add_robot(reported, reported_cov);
      h.players.push_back(m.player);
      continue;  // its first message anchors it; the measurements follow
    }
    h.ekf.predict_odometry(slot, delta, odometry_noise(delta, e.since_previous_s));
    if (e.lost > 0) {
      const double s = tm.lost_message_sigma_mm;
      h.ekf.add_robot_noise(slot, pose_covariance(s, s, tm.turn_sigma_rad_per_sqrt_s) * static_cast<double>(e.lost));
    }
    if (confident) {
      // Moved by a referee, or messages lost: our estimate of it no longer
      // holds, its own does.
      Eigen::Vector3d d = Eigen::Vector3d(reported.x(), reported.y(), reported.theta()) -
                          h.ekf.state().segment<3>(h.ekf.robot_index(slot));
      d[2] = core::normalize_angle(d[2]);
      const Eigen::Matrix3d S = h.ekf.robot_covariance(slot) + reported_cov;
      if (d.dot(S.ldlt().solve(d)) > tm.reanchor_mahalanobis) h.ekf.reset_robot(slot, reported, reported_cov);
    }
  }
  if (slot < 0) return;
  // A teammate's messages are its keyframes; 0 is its first (a repeated stamp was dropped).
  run_update(stamp,
             team_observations(m, slot, e.since_previous_s > 0.0 ? std::optional(e.since_previous_s) : std::nullopt),
             nullptr);
  if (m.view_range_mm > 0) {
    const ViewCone view{m.view_bearing_rad, m.view_half_angle_rad, m.view_range_mm};
    for (auto& h : hypotheses_) {
      if (const int observer = h.slot_of(m.player); observer > 0) miss_unseen_tracks(h, observer, view);
    }
  }
}

void Localizer::run_update(core::Nanoseconds stamp, const std::vector<Observation>& observations,
                           const ViewCone* own_view) {
  new_track_ids_.assign(observations.size(), 0);
  std::size_t budget = params_.association.max_branches_per_update;
  std::vector<Hypothesis> all;
  for (auto& h : hypotheses_) {
    h.tally = {};
    for (auto& t : h.tracks) t.seen = false;
    std::vector<Hypothesis> branches;
    associate(h, observations, 0, stamp, branches, budget);
    all.push_back(std::move(h));
    for (auto& b : branches) all.push_back(std::move(b));
  }
  const auto& ap = params_.association;
  for (auto& h : all) {
    if (own_view) {
      miss_unseen_tracks(h, 0, *own_view);
      // A keyframe that measured nothing of the field leaves the streak as
      // it is; one or two measurements count too, summed over the streak
      // (near a goal one sees a corner and a line: a robot pushed there
      // stood 1 m off with a 15 mm sigma while each keyframe was too small
      // to count).
      if (h.tally.map_measurements > 0) {
        const bool lost = static_cast<double>(h.tally.map_associated) <
                          ap.lost_association_ratio * static_cast<double>(h.tally.map_measurements);
        h.lost_streak = lost ? h.lost_streak + 1 : 0;
        h.lost_streak_measurements = lost ? h.lost_streak_measurements + h.tally.map_measurements : 0;
      }
    }
    h.ekf.symmetrize();
  }
  hypotheses_ = std::move(all);
  manage_hypotheses();
  if (!own_view) return;
  if (!replaying_) {
    const UpdateTally& t = best().tally;
    ++stats_.keyframes;
    stats_.last_keyframe_measurements = t.associated;
    stats_.last_keyframe_unassociated = t.unassociated;
    stats_.measurements += t.associated;
    stats_.within_gate_95 += t.within_95;
    if (t.dof_sum > 0) {
      const double per_dof = t.nis_sum / t.dof_sum;
      stats_.last_keyframe_nis_per_dof = static_cast<float>(per_dof);
      stats_.nis_per_dof_mean += (per_dof - stats_.nis_per_dof_mean) / static_cast<double>(stats_.keyframes);
    }
  }
}

void Localizer::associate(Hypothesis& h, const std::vector<Observation>& obs, std::size_t start,
                          core::Nanoseconds stamp, std::vector<Hypothesis>& branches, std::size_t& branch_budget) {
  for (std::size_t k = start; k < obs.size(); ++k) {
    const Observation& o = obs[k];
    if (o.kind == Observation::Kind::robot) {
      // Robots come last: they are assigned jointly (one detection per target).
      associate_robots(h, obs, k, stamp, branches, branch_budget, std::nullopt);
      return;
    }
    if (o.observer >= h.ekf.robot_count() || !on_the_map(h, o)) continue;
    const auto cands = candidates(h, o);
    if (cands.empty()) {
      unassociated(h, o, stamp);
      continue;
    }
    if (cands.size() >= 2 && branch_budget > 0 &&
        cands[1].innovation.log_likelihood() - cands[0].innovation.log_likelihood() >=
            std::log(params_.association.branch_likelihood_ratio)) {
      // Ambiguous: a branch takes the second association and goes on alone.
      --branch_budget;
      Hypothesis child = h;
      apply(child, o, cands[1], stamp);
      associate(child, obs, k + 1, stamp, branches, branch_budget);
      branches.push_back(std::move(child));
    }
    apply(h, o, cands[0], stamp);
  }
}

void Localizer::associate_robots(Hypothesis& h, const std::vector<Observation>& obs, std::size_t first,
                                 core::Nanoseconds stamp, std::vector<Hypothesis>& branches,
                                 std::size_t& branch_budget, std::optional<std::pair<std::size_t, std::size_t>> forced) {
  // Greedy global nearest neighbour: the most likely (detection, target)
  // pairs first, each detection and target used once; a forced pair (a
  // branch's alternative) goes before all others.
  const std::size_t n = obs.size() - first;
  std::vector<std::vector<Candidate>> cands(n);
  struct Pair {
    double log_likelihood;
    std::size_t obs;
    std::size_t cand;
  };
  std::vector<Pair> pairs;
  for (std::size_t i = 0; i < n; ++i) {
    const Observation& o = obs[first + i];
    if (o.observer >= h.ekf.robot_count()) continue;
    // Detections at a goal are the goal: they neither update a track nor start one.
    if (!may_be_a_robot(on_field(h.ekf, o.observer, o.points[0]))) continue;
    cands[i] = candidates(h, o);
    for (std::size_t c = 0; c < cands[i].size(); ++c) pairs.push_back({cands[i][c].innovation.log_likelihood(), i, c});
  }
  std::sort(pairs.begin(), pairs.end(), [](const Pair& a, const Pair& b) { return a.log_likelihood > b.log_likelihood; });
  if (forced) {
    pairs.insert(pairs.begin(), {0.0, forced->first, forced->second});
  }
  std::vector<int> assigned(n, -1);
  std::vector<std::pair<Candidate::Target, int>> used;
  std::vector<std::size_t> order;
  for (const Pair& p : pairs) {
    const Candidate& c = cands[p.obs][p.cand];
    const std::pair<Candidate::Target, int> target{c.target, c.index};
    if (assigned[p.obs] >= 0 || std::find(used.begin(), used.end(), target) != used.end()) continue;
    assigned[p.obs] = static_cast<int>(p.cand);
    used.push_back(target);
    order.push_back(p.obs);
  }
  // Ambiguous: another target nearly as likely for an assigned detection.
  bool branched = false;
  for (const std::size_t i : order) {
    if (branched || branch_budget == 0) break;  // one branch point per update of the robots
    if (forced && i == forced->first) continue;
    const auto& best = cands[i][static_cast<std::size_t>(assigned[i])];
    for (std::size_t c = 0; c < cands[i].size() && !branched; ++c) {
      if (static_cast<int>(c) == assigned[i] ||
          cands[i][c].innovation.log_likelihood() - best.innovation.log_likelihood() <
              std::log(params_.association.branch_likelihood_ratio)) {
        continue;
      }
      --branch_budget;
      branched = true;
      Hypothesis child = h;
      associate_robots(child, obs, first, stamp, branches, branch_budget, std::pair{i, c});
      branches.push_back(std::move(child));
    }
  }
  for (const std::size_t i : order) apply(h, obs[first + i], cands[i][static_cast<std::size_t>(assigned[i])], stamp);
  for (std::size_t i = 0; i < n; ++i) {
    if (assigned[i] < 0 && obs[first + i].observer < h.ekf.robot_count()) unassociated(h, obs[first + i], stamp);
  }
}

std::vector<Localizer::Candidate> Localizer::candidates(Hypothesis& h, const Observation& o) const {
  const auto& ap = params_.association;
  std::vector<Candidate> out;
  auto& ekf = h.ekf;
  const core::RobotPose observer = ekf.robot_pose(o.observer);
  switch (o.kind) {
    case Observation::Kind::landmark: {
      const auto& features = point_features_[static_cast<std::size_t>(o.landmark)];
      for (std::size_t f = 0; f < features.size(); ++f) {
        const auto& pf = features[f];
        if (o.has_direction && pf.has_direction) {
          const double measured = o.direction + observer.theta();
          const double diff = std::remainder(measured - pf.direction, pf.direction_period);
          if (std::abs(diff) > ap.corner_direction_tolerance_rad) continue;
        }
        const auto inn = ekf.range_bearing(o.observer, -1, pf.position, o.points[0], false);
        if (inn && inn->nis <= ap.gate) out.push_back({Candidate::Target::map_point, static_cast<int>(f), *inn});
      }
      break;
    }
    case Observation::Kind::line: {
      std::array<Eigen::Vector2d, 2> field_points;
      for (int i = 0; i < o.point_count; ++i) {
        const core::Point2<core::RobotFrame> local(polar_to_point(o.points[static_cast<std::size_t>(i)].z));
        field_points[static_cast<std::size_t>(i)] = (observer * local).vec();
      }
      for (std::size_t f = 0; f < line_features_.size(); ++f) {
        const auto& lf = line_features_[f];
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
      break;
    }
    case Observation::Kind::robot: {
      if (o.team == own_jersey_ || o.team == 0) {
        for (int r = 0; r < ekf.robot_count(); ++r) {
          if (r == o.observer) continue;
          const auto inn = ekf.range_bearing(o.observer, ekf.robot_index(r), Eigen::Vector2d::Zero(), o.points[0], false);
          if (inn && inn->nis <= ap.gate) out.push_back({Candidate::Target::robot, r, *inn});
        }
      }
      if (o.team != own_jersey_) {
        for (std::size_t j = 0; j < h.tracks.size(); ++j) {
          const auto& t = h.tracks[j];
          if (t.seen) continue;  // one detection per track and update
          if (t.team != 0 && o.team != 0 && o.team != kNotOwnTeam && t.team != o.team) continue;
          const auto inn = ekf.range_bearing(o.observer, ekf.object_index(static_cast<int>(j)), Eigen::Vector2d::Zero(), o.points[0], false);
          if (inn && inn->nis <= ap.gate) out.push_back({Candidate::Target::track, static_cast<int>(j), *inn});
        }
      }
      break;
    }
  }
  std::sort(out.begin(), out.end(), [](const Candidate& a, const Candidate& b) {
    return a.innovation.log_likelihood() > b.innovation.log_likelihood();
  });
  return out;
}

void Localizer::apply(Hypothesis& h, const Observation& o, const Candidate& c, core::Nanoseconds stamp) {
  auto& ekf = h.ekf;
  Innovation inn;
  switch (c.target) {
    case Candidate::Target::map_point:
      inn = *ekf.range_bearing(o.observer, -1,
                               point_features_[static_cast<std::size_t>(o.landmark)][static_cast<std::size_t>(c.index)].position,
                               o.points[0], true);
      break;
    case Candidate::Target::map_line: {
      const auto& lf = line_features_[static_cast<std::size_t>(c.index)];
      inn = ekf.points_on_line(o.observer, o.points.data(), o.point_count, lf.a, lf.normal, true);
      break;
    }
    case Candidate::Target::robot:
      inn = *ekf.range_bearing(o.observer, ekf.robot_index(c.index), Eigen::Vector2d::Zero(), o.points[0], true);
      break;
    case Candidate::Target::track: {
      Track& t = h.tracks[static_cast<std::size_t>(c.index)];
      const BallMeasurement z = on_field(ekf, o.observer, o.points[0]);
      update_standing(t.moving_probability, t.standing, moving_model(ekf, c.index),
                      z.position, z.covariance, params_.moving_objects.min_model_probability);
      inn = *ekf.range_bearing(o.observer, ekf.object_index(c.index), Eigen::Vector2d::Zero(), o.points[0], true);
      t.since_hit_s = 0.0;
      t.log_odds = std::min(t.log_odds + params_.tracks.log_odds_hit, params_.tracks.log_odds_max);
      t.seen = true;
      t.last_seen = std::max(t.last_seen, stamp);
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

/// A goal (its posts, and the net behind them) looks like robots to
/// detection: upright and not green; its frame on the ground looks like
/// lines. The world beyond the field border has no robots in play and no
/// field lines.
bool Localizer::in_clutter(const Eigen::Vector2d& at, const GoalClutterZone& zone) const {
  const auto area = field_->field_area();
  const double m = zone.beyond_field_mm;
  if (at.x() < area.x_min - m || at.x() > area.x_max + m || at.y() < area.y_min - m || at.y() > area.y_max + m) {
    return true;
  }
  const auto& posts = field_->goal_posts();
  for (const auto& post : posts) {
    if (std::hypot(at.x() - post.position.x, at.y() - post.position.y) < zone.post_radius_mm) return true;
  }
  // In a goal behind its line, its frame included (a keeper in front of it stays).
  const double goal_half_width = std::abs(posts[0].position.y) + field_->dimensions().goal_post_diameter;
  return std::abs(at.x()) > area.x_max + zone.behind_goal_line_mm && std::abs(at.y()) < goal_half_width;
}

/// A far detection's foot point is uncertain along the ray (a goal's net
/// seen from the other half lands half a metre in front of the goal line):
/// the goal's zone grows by twice its spread.
bool Localizer::may_be_a_robot(const BallMeasurement& at) const {
  const double spread = 2.0 * std::sqrt(Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(at.covariance).eigenvalues().maxCoeff());
  GoalClutterZone zone = params_.tracks.clutter;
  zone.post_radius_mm += spread;
  zone.behind_goal_line_mm -= spread;
  return !in_clutter(at.position, zone);
}

/// Lines and corners where the goal's frame lies are not the field's lines
/// (goal posts are measured: they are on the map). Nor is a line with an
/// end in a goal or beyond the field: detection joined a field line with the
/// net behind it (the net's white, projected to the ground, lies farther
/// out along the ray). Only its middle is checked against the posts: a goal
/// line seen up to a post is still the goal line.
bool Localizer::on_the_map(const Hypothesis& h, const Observation& o) const {
  const bool line_or_corner =
      o.kind == Observation::Kind::line || (o.kind == Observation::Kind::landmark && is_corner(o.landmark));
  if (!line_or_corner) return true;
  const GoalClutterZone& zone = params_.association.map_clutter;
  const Eigen::Vector2d a = on_field(h.ekf, o.observer, o.points[0]).position;
  if (o.point_count < 2) return !in_clutter(a, zone);
  const Eigen::Vector2d b = on_field(h.ekf, o.observer, o.points[1]).position;
  GoalClutterZone ends = zone;
  ends.post_radius_mm = 0.0;
  return !in_clutter(0.5 * (a + b), zone) && !in_clutter(a, ends) && !in_clutter(b, ends);
}

void Localizer::unassociated(Hypothesis& h, const Observation& o, core::Nanoseconds stamp) {
  if (o.kind == Observation::Kind::robot && !may_be_a_robot(on_field(h.ekf, o.observer, o.points[0]))) {
    return;  // the goal, not a robot
  }
  if (o.kind == Observation::Kind::robot && o.team != own_jersey_) {
    // A new candidate: it starts a track (the same id in every hypothesis).
    if (h.tracks.size() >= params_.tracks.max_tracks) return;
    // Not next to a track: that is the track, predicted badly (it recovers
    // in the next updates); a second track there would steal its detections.
    const Eigen::Vector2d at = on_field(h.ekf, o.observer, o.points[0]).position;
    for (std::size_t j = 0; j < h.tracks.size(); ++j) {
      if ((track_estimate(h, j).state.head<2>() - at).norm() < params_.tracks.new_track_min_distance_mm) return;
    }
    std::uint32_t& id = new_track_ids_[o.index];
    if (id == 0) {
      id = next_track_id_++;
      if (!replaying_) ++stats_.tracks_created;
    }
    const auto& mo = params_.moving_objects;
    const int j = h.ekf.add_object(o.observer, o.points[0], mo.initial_velocity_sigma_mm_s * mo.initial_velocity_sigma_mm_s);
    Track t;
    t.id = id;
    t.team = o.team == kNotOwnTeam ? 0 : o.team;
    t.log_odds = params_.tracks.log_odds_initial;
    t.moving_probability = mo.initial_moving_probability;
    t.standing.position = h.ekf.object_state(j).head<2>();
    t.standing.covariance = h.ekf.object_covariance(j).topLeftCorner<2, 2>();
    t.first_seen = t.last_seen = stamp;
    t.seen = true;
    h.tracks.push_back(t);
    return;
  }
  h.log_weight -= params_.association.unassociated_log_penalty;
  if (o.own) {
    ++h.tally.unassociated;
    if (o.kind != Observation::Kind::robot) ++h.tally.map_measurements;
  }
}

void Localizer::miss_unseen_tracks(Hypothesis& h, int observer, const ViewCone& view) {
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
      t.log_odds -= params_.tracks.log_odds_miss;
    }
  }
}

bool Localizer::hidden_behind(const Eigen::Vector2d& behind, const Eigen::Vector2d& front,
                              const core::RobotPose& observer) const {
  const auto& tp = params_.tracks;
  const auto b = observer.inverse() * core::Point2<core::FieldFrame>(behind);
  const auto f = observer.inverse() * core::Point2<core::FieldFrame>(front);
  const double rb = b.norm(), rf = f.norm();
  if (rf < 1.0 || rb < rf + tp.occlusion_min_depth_mm) return false;
  const double overlap = std::atan2(tp.occluder_half_width_mm, rf) + std::atan2(tp.occluder_half_width_mm, rb);
  return std::abs(core::angle_difference(b.angle(), f.angle())) <= overlap;
}

void Localizer::manage_hypotheses() {
  auto& hs = hypotheses_;
  std::sort(hs.begin(), hs.end(), [](const Hypothesis& a, const Hypothesis& b) { return a.log_weight > b.log_weight; });
  const double top = hs.front().log_weight;
  for (auto& h : hs) h.log_weight -= top;
  const auto& ap = params_.association;
  std::erase_if(hs, [&](const Hypothesis& h) { return h.log_weight < ap.prune_log_weight; });
  // Merge hypotheses whose own poses agree: the better one stays and takes
  // the other's weight (their tracks may differ; keeping the better one's
  // whole state avoids averaging over different associations).
  for (std::size_t i = 0; i < hs.size(); ++i) {
    const core::RobotPose a = hs[i].ekf.robot_pose(0);
    for (std::size_t j = hs.size(); j-- > i + 1;) {
      const core::RobotPose b = hs[j].ekf.robot_pose(0);
      if (core::distance(a.position(), b.position()) <= ap.merge_distance_mm &&
          std::abs(core::angle_difference(a.theta(), b.theta())) <= ap.merge_angle_rad &&
          hs[i].players == hs[j].players) {
        hs[i].log_weight = log_add(hs[i].log_weight, hs[j].log_weight);
        hs.erase(hs.begin() + static_cast<std::ptrdiff_t>(j));
      }
    }
  }
  if (hs.size() > ap.max_hypotheses) hs.resize(ap.max_hypotheses);
  std::sort(hs.begin(), hs.end(), [](const Hypothesis& a, const Hypothesis& b) { return a.log_weight > b.log_weight; });
  const double best_weight = hs.front().log_weight;
  for (auto& h : hs) h.log_weight -= best_weight;
}

// --- output -----------------------------------------------------------------

MovingEstimate Localizer::track_estimate(const Hypothesis& h, std::size_t track) {
  const Track& t = h.tracks[track];
  return combined_estimate(t.moving_probability, t.standing, moving_model(h.ekf, static_cast<int>(track)));
}

core::OdometryDelta Localizer::corrected_odometry(const core::OdometryDelta& delta) const {
  const AugmentedEkf& ekf = best().ekf;
  return ekf.calibrated() ? ekf.odometry_calibration().corrected(delta) : delta;
}

WorldModel Localizer::world_model() const {
  WorldModel w;
  w.stamp_ns = now_;
  const Hypothesis& h = best();
  w.own.valid = 1;
  w.own.pose = h.ekf.robot_pose(0);
  store(h.ekf.robot_covariance(0), w.own.covariance.data());
  if (h.ekf.calibrated()) {
    const OdometryCalibration c = h.ekf.odometry_calibration();
    auto& out = w.odometry_calibration;
    out.valid = 1;
    out.forward_scale = static_cast<float>(c.mean[OdometryCalibration::kForwardScale]);
    out.lateral_scale = static_cast<float>(c.mean[OdometryCalibration::kLateralScale]);
    out.turn_scale = static_cast<float>(c.mean[OdometryCalibration::kTurnScale]);
    out.drift_rad_per_m = static_cast<float>(c.mean[OdometryCalibration::kDriftRadPerM]);
    for (int i = 0; i < 4; ++i) out.sigma[static_cast<std::size_t>(i)] = static_cast<float>(std::sqrt(c.covariance(i, i)));
  }
  for (int r = 1; r < h.ekf.robot_count(); ++r) {
    const int player = h.players[static_cast<std::size_t>(r)];
    auto& t = w.teammates[static_cast<std::size_t>(player - 1)];
    t.valid = 1;
    t.player = static_cast<std::uint8_t>(player);
    t.last_message_ns = mates_[static_cast<std::size_t>(player - 1)].stamp;
    t.pose = h.ekf.robot_pose(r);
    store(h.ekf.robot_covariance(r), t.covariance.data());
  }
  for (std::size_t j = 0; j < h.tracks.size() && w.track_count < WorldModel::kMaxTracks; ++j) {
    const Track& t = h.tracks[j];
    if (t.log_odds < params_.tracks.report_min_log_odds) continue;
    auto& out = w.tracks[w.track_count++];
    const MovingEstimate e = track_estimate(h, j);
    const Eigen::Vector4d& x = e.state;
    const Eigen::Matrix4d& P = e.covariance;
    out.id = t.id;
    out.team = t.team;
    out.position = FieldPoint(x.head<2>());
    out.vx = x[2];
    out.vy = x[3];
    store(Eigen::Matrix2d(P.topLeftCorner<2, 2>()), out.position_covariance.data());
    store(Eigen::Matrix2d(P.bottomRightCorner<2, 2>()), out.velocity_covariance.data());
    out.log_odds = static_cast<float>(t.log_odds);
    out.moving_probability = static_cast<float>(t.moving_probability);
    out.first_seen_ns = t.first_seen;
    out.last_seen_ns = t.last_seen;
  }
  if (ball_.valid()) {
    w.ball.valid = 1;
    w.ball.position = FieldPoint(ball_.state().head<2>());
    w.ball.vx = ball_.state()[2];
    w.ball.vy = ball_.state()[3];
    store(Eigen::Matrix2d(ball_.covariance().topLeftCorner<2, 2>()), w.ball.position_covariance.data());
    w.ball.last_seen_ns = ball_.last_seen();
  }
  double total = 0.0;
  for (const auto& hyp : hypotheses_) total += std::exp(hyp.log_weight);
  w.hypothesis_count = static_cast<std::uint32_t>(hypotheses_.size());
  for (std::size_t i = 0; i < hypotheses_.size() && i < WorldModel::kMaxHypotheses; ++i) {
    w.hypotheses[i].pose = hypotheses_[i].ekf.robot_pose(0);
    w.hypotheses[i].weight = static_cast<float>(std::exp(hypotheses_[i].log_weight) / total);
    w.hypotheses[i].track_count = static_cast<std::uint32_t>(hypotheses_[i].tracks.size());
  }
  w.statistics = stats_;
  return w;
}

}  // namespace slat::perception::localization
