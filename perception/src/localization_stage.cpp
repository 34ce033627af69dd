#include "localization_stage.hpp"

#include <spdlog/spdlog.h>

#include <cmath>

#include "slat/motion/engine.hpp"
#include "slat/net/validate.hpp"

namespace slat::perception {

namespace {

// GameControllerState::state
constexpr std::uint8_t kStateInitial = 0;
constexpr std::uint8_t kStateReady = 1;
constexpr std::uint8_t kStateSet = 2;
constexpr std::uint8_t kStateStandby = 5;  // v18: INITIAL -> STANDBY -> READY

localization::Localizer make_localizer(runtime::Context& ctx, const core::FieldModel& field,
                                       localization::InitialPoseParams& start_params) {
  if (ctx.options().player < 1 || ctx.options().player > static_cast<int>(WorldModel::kMaxTeammates)) {
    throw std::invalid_argument("localization: --player must be 1.." + std::to_string(WorldModel::kMaxTeammates) +
                                ", not " + std::to_string(ctx.options().player));
  }
  const auto params = localization::LocalizationParams::load(ctx.config_dir());
  start_params = params.initial_poses;
  // In the sim, team t wears jersey colour t (detection.yaml's jerseys[t - 1]).
  const auto own_jersey = static_cast<std::uint8_t>(ctx.options().team);
  return localization::Localizer(params, field, ctx.options().player, own_jersey);
}

}  // namespace

LocalizationStage::LocalizationStage(runtime::Context& ctx, shm::BoardWriter& board,
                                     std::optional<core::RobotPose> start)
    : ctx_(ctx),
      field_(core::FieldModel::load(ctx.config_dir())),
      localizer_(make_localizer(ctx, field_, start_params_)),
      start_(start) {
  world_out_ = board.latest<WorldModel>("world");
}

bool LocalizationStage::frame(core::Nanoseconds stamp,
                              const core::Pose2D<core::OdometryFrame, core::RobotFrame>& odometry) {
  const bool restarted = follow_game_state(stamp);
  if (!started_) {
    if (start_) {
      const double s = start_params_.known_start_sigma_mm;
      const double r = start_params_.known_start_sigma_rad;
      const Eigen::Matrix3d covariance = Eigen::Vector3d(s * s, s * s, r * r).asDiagonal();
      localizer_.reset({{*start_, covariance}}, stamp);
    } else {
      localizer_.reset(localization::StartSituation::ready_sidelines, stamp);
    }
    started_ = true;
  }
  const core::OdometryDelta moved = last_odometry_ ? last_odometry_->inverse() * odometry : core::OdometryDelta();
  last_odometry_ = odometry;
  localizer_.predict(stamp, moved);
  read_teammates();
  // A penalised teammate is carried off: where we had it says nothing, and
  // its first message after the return anchors it again (every frame, so
  // that a late message re-applied from the history cannot bring it back).
  for (std::size_t i = 0; i < penalised_mates_.size(); ++i) {
    if (penalised_mates_[i]) localizer_.teammate_carried(static_cast<int>(i) + 1);
  }
  return restarted;
}

void LocalizationStage::own_motion(const motion::MotionState& state) {
  const auto action = static_cast<motion::Action>(state.action);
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

void LocalizationStage::publish(core::Nanoseconds stamp) {
  world_ = localizer_.world_model();
  if (penalised_) world_.own.valid = 0;
  world_out_.write(world_, stamp);
}

bool LocalizationStage::open_team_board() {
  if (team_board_) return true;
  team_board_ = shm::BoardReader::try_open(ctx_.board(std::string(net::kBoard)), net::board_layout());
  if (!team_board_) return false;  // slat-net is not (yet) running: localization goes on alone
  teammates_in_ = team_board_->latest<net::TeamStatus>("teammates");
  game_in_ = team_board_->latest<net::GameControllerState>("game");
  return true;
}

void LocalizationStage::read_teammates() {
  if (!open_team_board()) return;
  const auto status = teammates_in_.read();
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
bool LocalizationStage::follow_game_state(core::Nanoseconds stamp) {
  if (!open_team_board()) return false;
  const auto game = game_in_.read();
  if (!game || !game->value.valid) return false;
  const auto& gc = game->value;
  const auto player = static_cast<std::size_t>(ctx_.options().player);
  const std::uint8_t penalty =
      player >= 1 && player <= gc.own_team().players.size() ? gc.own_team().players[player - 1].penalty : 0;
  std::optional<localization::StartSituation> restart;
  const bool from_start = last_game_state_ == kStateInitial || last_game_state_ == kStateStandby;
  if (gc.state == kStateReady && from_start) restart = localization::StartSituation::ready_sidelines;
  if (gc.state == kStateSet && from_start) restart = localization::StartSituation::kickoff_positions;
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
