#pragma once
// The planner's role assignment (thesis §3.1: the planner updates roles from
// perception): every robot assigns the roles of the whole team from its own
// view of it, by one rule, so that teammates with the same view agree.
//   keeper:    the GameController's goalkeeper, while it plays
//   striker:   the field player with the shortest time to the ball; the
//              current striker's time counts less by a hysteresis, so that
//              the role does not flicker between two robots at the same distance
//   defender:  of the others, the one farthest back (nearest the own goal line)
//   supporter: everyone else
#include <map>
#include <optional>

#include "slat/behavior/game_situation.hpp"
#include "slat/behavior/team_view.hpp"

namespace slat::behavior {

enum class Role { keeper, defender, supporter, striker };
const char* to_string(Role role);

struct RoleParams {
  double walk_speed_mm_s = 200;   // for the time to the ball
  double turn_speed_rad_s = 1.0;
  double striker_bonus_s = 2.0;   // hysteresis: the current striker's time counts this much less
};

/// The time robot `pose` needs to reach the ball: walking plus turning towards it.
double time_to_ball(const core::RobotPose& pose, const FieldPoint& ball, const RoleParams& params);

/// Roles of the own robot and of every teammate in view that is not
/// penalised, by player number. current_striker: this robot's latest
/// assignment's striker, if any.
std::map<int, Role> assign_roles(const TeamView& view, const GameSituation& game, std::optional<int> current_striker,
                                 const RoleParams& params);

}  // namespace slat::behavior
