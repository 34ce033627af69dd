#include "slat/behavior/game_situation.hpp"

namespace slat::behavior {

GameSituation read_situation(const net::GameControllerState& state, int team, int player) {
  GameSituation s;
  if (!state.valid) return s;
  s.from_gamecontroller = true;
  // STATE_* of RoboCupGameControlData: 0 initial .. 4 finished, 5 standby.
  s.phase = core::is_named<net::GameState>(static_cast<int>(state.state)) ? state.state : net::GameState::initial;
  const auto& own = state.own_team();
  for (std::size_t i = 0; i < net::kGcMaxPlayers; ++i) s.penalised_players[i + 1] = own.players[i].penalty != 0;
  if (player >= 1 && player <= static_cast<int>(net::kGcMaxPlayers)) {
    s.penalised = s.penalised_players[static_cast<std::size_t>(player)];
  }
  constexpr std::uint8_t kNoTeam = 255;  // "dropped ball": no one has the kick-off
  s.own_kickoff = state.kicking_team == team || state.kicking_team == kNoTeam;
  if (own.goalkeeper != 0) s.goalkeeper = own.goalkeeper;
  s.set_play = state.set_play;
  s.set_play_ours = state.set_play != 0 && state.kicking_team == team;
  return s;
}

}  // namespace slat::behavior
