#include "localization_stage.hpp"

#include <spdlog/spdlog.h>

#include <cmath>

#include "slat/motion/action.hpp"
#include "slat/net/validate.hpp"
#include "slat/perception/team/team_message.hpp"

namespace slat::perception {

namespace {

localization::Localizer make_localizer(const LocalizationSetup& setup, const core::FieldModel& field,
                                       localization::InitialPoseParams& start_params) {
  if (setup.player < 1 || setup.player > static_cast<int>(WorldModel::kMaxTeammates)) {
    throw std::invalid_argument("localization: --player must be 1.." + std::to_string(WorldModel::kMaxTeammates) +
                                ", not " + std::to_string(setup.player));
  }
  const auto params = localization::LocalizationParams::load(setup.config_dir);
  start_params = params.initial_poses;
  // In the sim, team t wears jersey colour t (detection.yaml's jerseys[t - 1]).
  const auto own_jersey = static_cast<std::uint8_t>(setup.team);
  return localization::Localizer(params, field, setup.player, own_jersey);
}

Eigen::Matrix3d covariance_of(const std::array<double, 9>& c) {
  return Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(c.data());
}

}  // namespace

LocalizationStage::LocalizationStage(const LocalizationSetup& setup)
    : player_(setup.player),
      field_(core::FieldModel::load(setup.config_dir)),
      localizer_(make_localizer(setup, field_, start_params_)),
      start_(setup.start),
      resume_(setup.resume) {}

void LocalizationStage::start(core::Nanoseconds stamp) {
  if (resume_ && resume_->valid) {
    spdlog::info("localization continues from its last estimate ({:.0f}, {:.0f})", resume_->pose.x(),
                 resume_->pose.y());
    localizer_.reset({{resume_->pose, covariance_of(resume_->covariance)}}, stamp);
  } else if (start_ && !resume_) {
    const double s = start_params_.known_start_sigma_mm;
    const double r = start_params_.known_start_sigma_rad;
    const Eigen::Matrix3d covariance = Eigen::Vector3d(s * s, s * s, r * r).asDiagonal();
    localizer_.reset({{*start_, covariance}}, stamp);
  } else {
    // Nothing known (or a restart whose predecessor knew nothing): the rules.
    localizer_.reset(localization::StartSituation::ready_sidelines, stamp);
  }
  started_ = true;
}

bool LocalizationStage::frame(core::Nanoseconds stamp,
                              const core::Pose2D<core::OdometryFrame, core::RobotFrame>& odometry,
                              const TeamInput& team, const std::optional<motion::MotionState>& body_state) {
  const bool restarted = follow_game_state(stamp, team.game);
  if (!started_) start(stamp);
  const core::OdometryDelta moved = last_odometry_ ? last_odometry_->inverse() * odometry : core::OdometryDelta();
  last_odometry_ = odometry;
  localizer_.predict(stamp, moved);
  read_teammates(team.teammates);
  // A penalised teammate is carried off: where we had it says nothing, and
  // its first message after the return anchors it again (every frame, so
  // that a late message re-applied from the history cannot bring it back).
  for (std::size_t i = 0; i < penalised_mates_.size(); ++i) {
    if (penalised_mates_[i]) localizer_.teammate_carried(static_cast<int>(i) + 1);
  }
  if (body_state) own_motion(*body_state);
  return restarted;
}

/// When a kick's swing passes its contact time (the motion's), the ball
/// tracker takes the own kick.
void LocalizationStage::own_motion(const motion::MotionState& state) {
  const auto action = state.action;
  const double contact_s = state.action_contact_s;
  const bool kicking = action == motion::Action::kick_left || action == motion::Action::kick_right;
  const bool swung = kicking && contact_s > 0 && state.action == last_action_ && last_action_elapsed_s_ < contact_s &&
                     state.action_elapsed_s >= contact_s;
  last_action_ = state.action;
  last_action_elapsed_s_ = state.action_elapsed_s;
  if (!swung || penalised_) return;
  const core::Nanoseconds contact =
      state.sample.stamp_ns - core::from_seconds(state.action_elapsed_s - contact_s);
  if (auto kick = localizer_.own_kick(contact, action == motion::Action::kick_left)) {
    spdlog::debug("own kick at {:.3f} s: the ball tracker takes it", core::to_seconds(contact));
    unsent_kick_ = *kick;
  }
}

/// The own kick not yet told to the teammates, if it happened by `stamp`
/// (the team message's); a kick older than the teammates would take is dropped.
std::optional<localization::BallKick> LocalizationStage::take_kick_for_message(core::Nanoseconds stamp) {
  if (!unsent_kick_ || unsent_kick_->stamp > stamp) return std::nullopt;
  const auto kick = *unsent_kick_;
  unsent_kick_.reset();
  if (stamp - kick.stamp > net::kMaxKickAgeNs) return std::nullopt;
  return kick;
}

void LocalizationStage::keyframe(core::Nanoseconds stamp, const Detections& detections,
                                 const localization::ViewCone& view) {
  if (penalised_) return;
  localizer_.update_keyframe(stamp, detections, view);
}

const WorldModel& LocalizationStage::world(core::Nanoseconds) {
  world_ = localizer_.world_model();
  if (penalised_) world_.own.valid = 0;
  return world_;
}

std::optional<net::TeamMeasurement> LocalizationStage::team_message(
    core::Nanoseconds stamp, const Detections& detections,
    const core::Pose2D<core::OdometryFrame, core::RobotFrame>& odometry, double utility,
    const localization::ViewCone& view) {
  if (penalised_) return std::nullopt;  // its measurements would mislead the team
  std::optional<core::OdometryDelta> moved;
  // Corrected by the own calibration: the teammates predict this robot
  // with it. (Applied to the whole step since the last message, not per
  // frame: a turn within it mixes forward and lateral scale a little.)
  if (last_message_odometry_) {
    moved = localizer_.corrected_odometry(last_message_odometry_->inverse() * odometry);
  }
  last_message_odometry_ = odometry;
  auto message = perception::team_message(detections, stamp, moved, utility, world_.own);
  if (const auto kick = take_kick_for_message(stamp)) add_kick(message, *kick);
  add_view(message, view);
  return message;
}

void LocalizationStage::read_teammates(const std::optional<shm::Sample<net::TeamStatus>>& status) {
  if (!status || status->info.version == teammates_seen_) return;
  teammates_seen_ = status->info.version;
  for (std::size_t i = 0; i < status->value.teammates.size(); ++i) {
    const auto& mate = status->value.teammates[i];
    // received counts the player's accepted messages: a new count is a new
    // message (the localizer also drops repeats and out-of-order ones).
    if (!mate.active || mate.received == teammates_.teammates[i].received) continue;
    localizer_.add_teammate_message(mate.message);
  }
  teammates_ = status->value;
}

/// Restarts where the SPL rules put the robot: READY after INITIAL (the
/// sidelines), SET without READY (a manual placement: the kick-off
/// position), and the end of the robot's own penalty (a sideline).
bool LocalizationStage::follow_game_state(core::Nanoseconds stamp, const std::optional<net::GameControllerState>& game) {
  if (!game || !game->valid) return false;
  const auto& gc = *game;
  const auto player = static_cast<std::size_t>(player_);
  const std::uint8_t penalty =
      player >= 1 && player <= gc.own_team().players.size() ? gc.own_team().players[player - 1].penalty : 0;
  std::optional<localization::StartSituation> restart;
  // v18: INITIAL -> STANDBY -> READY
  const bool from_start = last_game_state_ == net::GameState::initial || last_game_state_ == net::GameState::standby;
  if (gc.state == net::GameState::ready && from_start) restart = localization::StartSituation::ready_sidelines;
  if (gc.state == net::GameState::set && from_start) restart = localization::StartSituation::kickoff_positions;
  if (last_penalty_ != 0 && penalty == 0) restart = localization::StartSituation::penalty_return;
  last_game_state_ = gc.state;
  last_penalty_ = penalty;
  penalised_ = penalty != 0;
  for (std::size_t i = 0; i < penalised_mates_.size(); ++i) {
    penalised_mates_[i] = i < gc.own_team().players.size() && gc.own_team().players[i].penalty != 0;
  }
  if (!restart) return false;
  const char* why = *restart == localization::StartSituation::penalty_return ? "back from a penalty"
                    : *restart == localization::StartSituation::ready_sidelines ? "READY: the sidelines"
                                                                                : "SET: the kick-off position";
  try {
    if (localizer_.restart_unless_there(*restart, stamp)) {
      spdlog::info("localization restarts from the game state ({})", why);
    } else {
      spdlog::info("localization keeps its estimate: it agrees with the game state ({})", why);
    }
    started_ = true;
  } catch (const std::invalid_argument& e) {
    spdlog::warn("localization keeps its estimate: {}", e.what());
  }
  return true;  // placed, whether or not the estimate had to move
}

}  // namespace slat::perception
