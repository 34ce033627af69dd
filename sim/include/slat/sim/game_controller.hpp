#pragma once
// The sim's GameController: a scenario's `game:` timeline (states, penalties,
// the kick-off) as the RoboCupGameControlData a real GameController
// broadcasts. slat-sim sends it over UDP (net/gamecontroller), so the robots'
// slat-net receives it exactly as on a field.
//
//   game:
//     kicking_team: 1               # whose kick-off (slat team 1 or 2)
//     states:                       # in time order, from the first
//       - {at_s: 0, state: initial}
//       - {at_s: 1, state: ready}   # initial ready set playing finished standby
//     penalties:
//       - {at_s: 30, duration_s: 15, team: 1, player: 3}
//     ball_out_replaced_after_s: 2  # the referee puts an out ball back (World)
#include <cstdint>
#include <vector>

#include "slat/core/config.hpp"
#include "slat/net/board.hpp"

namespace slat::sim {

struct GameStateChange {
  double at_s = 0;
  net::GameState state = net::GameState::initial;
};

struct ScriptedPenalty {
  double at_s = 0;
  double duration_s = 45;
  int team = 1;
  int player = 1;
  std::uint8_t penalty = 2;  // PENALTY_SPL_PLAYER_PUSHING
};

struct GameScript {
  std::vector<GameStateChange> states;  // empty: the scenario has no GameController
  std::vector<ScriptedPenalty> penalties;
  int kicking_team = 1;
  int players_per_team = 7;
  double half_duration_s = 600;
  // A ball out of the field (or in a goal) this long is put back by the
  // referee; a game without a GameController leaves it where it lies.
  double ball_out_replaced_after_s = 2;
  bool enabled() const { return !states.empty(); }
};

/// Reads `game:` (errors name file:line: key).
GameScript parse_game_script(const core::ConfigNode& node);

/// What the GameController says at time t (slat team n is team number n).
net::GameControllerState game_at(const GameScript& script, double t_s, std::uint8_t packet_number);

}  // namespace slat::sim
