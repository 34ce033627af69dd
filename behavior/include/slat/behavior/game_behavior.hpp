#pragma once
// The game behavior (thesis §3.1): the GameController's state decides what
// a robot does, the planner assigns the roles in PLAYING, and the role's
// state machine gives the motion request.
//   INITIAL, FINISHED, STANDBY, penalised: stand (head still)
//   READY:   walk to the own kick-off position (config/behavior.yaml)
//   SET:     stand, watching the ball
//   PLAYING: keeper, defender, supporter or striker (roles.hpp); in the
//            opponent's set play the striker waits outside the rules' distance
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "slat/behavior/game_situation.hpp"
#include "slat/behavior/role_behaviors.hpp"
#include "slat/behavior/roles.hpp"
#include "slat/behavior/team_view.hpp"
#include "slat/core/field.hpp"

namespace slat::behavior {

struct GameParams {
  RoleParams roles;
  StrikerParams striker;
  WalkToParams walk;
  TeamViewParams view;
  /// READY's targets by player number - 1, own team's field frame.
  std::vector<core::RobotPose> ready_own_kickoff;
  std::vector<core::RobotPose> ready_their_kickoff;
};

/// config_dir/behavior.yaml (errors name file:line: key).
GameParams load_game_params(const std::filesystem::path& config_dir, const core::FieldDimensions& field);

struct BehaviorOutput {
  motion::MotionRequest request;
  std::string role;   // "keeper" .. "striker", or "none" outside PLAYING
  std::string state;  // the role's state, or the game phase
  core::RobotPose target;
};

class GameBehavior {
 public:
  GameBehavior(core::FieldDimensions field, GameParams params);

  /// One cycle. action: what motion does now (for the striker's kick).
  BehaviorOutput step(const GameSituation& game, const TeamView& view, motion::Action action, double time_s);

  /// The ready position of a player (1-based) for this kick-off.
  core::RobotPose ready_pose(int player, bool own_kickoff) const;

 private:
  BehaviorOutput play(const GameSituation& game, const TeamView& view, motion::Action action, double time_s);

  core::FieldDimensions field_;
  GameParams params_;
  Striker striker_;
  std::optional<int> current_striker_;
};

}  // namespace slat::behavior
