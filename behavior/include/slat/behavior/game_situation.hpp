#pragma once
// What the GameController's latest packet means for one robot: the game's
// phase, whether this robot is penalised, whose kick-off it is. Plain data,
// read from net's GameControllerState (the net board's "game" entry).
#include <bitset>
#include <cstdint>

#include "slat/net/board.hpp"

namespace slat::behavior {


struct GameSituation {
  net::GameState phase = net::GameState::playing;
  bool penalised = false;
  bool own_kickoff = true;         // also true while no team has the kick-off
  bool from_gamecontroller = false;
  int goalkeeper = 1;              // the own team's goalkeeper (player number)
  std::uint8_t set_play = 0;       // SET_PLAY_*: 0 none, 1 goal kick, 2 pushing free kick, 3 corner, 4 kick-in, 5 penalty kick
  bool set_play_ours = false;      // the own team takes it
  std::bitset<net::kGcMaxPlayers + 1> penalised_players;  // of the own team, by player number
};

/// The situation for (team, player). Without a packet (state.valid == 0) the
/// robot plays: there is no GameController on a training field.
GameSituation read_situation(const net::GameControllerState& state, int team, int player);

}  // namespace slat::behavior
