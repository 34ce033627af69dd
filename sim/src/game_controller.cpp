#include "slat/sim/game_controller.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "slat/sim/scenario.hpp"

namespace slat::sim {

namespace {

net::GameState parse_state(const core::ConfigNode& n) {
  constexpr auto names = enum_names(net::GameState{});
  const auto name = n.require<std::string>("state", core::one_of({names.begin(), names.end()}));
  return *core::enum_from_name<net::GameState>(name);
}

}  // namespace

GameScript parse_game_script(const core::ConfigNode& node) {
  GameScript g;
  g.kicking_team = node.get<int>("kicking_team", g.kicking_team, core::in_closed(1, 2));
  g.half_duration_s = node.get<double>("half_duration_s", g.half_duration_s, core::in_closed(1.0, 3600.0));
  g.ball_out_replaced_after_s =
      node.get<double>("ball_out_replaced_after_s", g.ball_out_replaced_after_s, core::in_closed(0.0, 600.0));
  for (const auto& s : node.sequence("states")) {
    GameStateChange change{s.require<double>("at_s", core::at_least(0.0)), parse_state(s)};
    if (!g.states.empty() && change.at_s < g.states.back().at_s) s.fail("at_s", "states must be in time order");
    g.states.push_back(change);
  }
  if (g.states.empty()) node.fail("states", "a game needs at least one state");
  if (node.has("penalties")) {
    for (const auto& p : node.sequence("penalties")) {
      ScriptedPenalty penalty;
      penalty.at_s = p.require<double>("at_s", core::at_least(0.0));
      penalty.duration_s = p.get<double>("duration_s", penalty.duration_s, core::in_closed(1.0, 255.0));
      penalty.team = p.require<int>("team", core::in_closed(1, 2));
      penalty.player = p.require<int>("player", core::in_closed(1, kMaxRobotsPerTeam));
      g.penalties.push_back(penalty);
    }
  }
  node.check_no_unknown_keys();
  return g;
}

net::GameControllerState game_at(const GameScript& script, double t_s, std::uint8_t packet_number) {
  net::GameControllerState g;
  g.packet_number = packet_number;
  g.players_per_team = static_cast<std::uint8_t>(script.players_per_team);
  g.first_half = 1;
  g.kicking_team = static_cast<std::uint8_t>(script.kicking_team);
  double playing_since_s = 0;
  for (const auto& change : script.states) {
    if (change.at_s > t_s) break;
    g.state = change.state;
    if (change.state == net::GameState::playing) playing_since_s = change.at_s;
  }
  const bool playing = g.state == net::GameState::playing;
  g.secs_remaining = static_cast<std::int16_t>(
      std::lround(script.half_duration_s - (playing ? t_s - playing_since_s : 0.0)));
  for (int i = 0; i < 2; ++i) {
    auto& team = g.teams[static_cast<std::size_t>(i)];
    team.team_number = static_cast<std::uint8_t>(i + 1);
    team.field_player_colour = static_cast<std::uint8_t>(i == 0 ? 0 : 1);  // blue, red
    team.goalkeeper_colour = static_cast<std::uint8_t>(i == 0 ? 2 : 3);
    team.goalkeeper = 1;
    team.message_budget = 1200;
  }
  for (const auto& p : script.penalties) {
    if (t_s < p.at_s || t_s >= p.at_s + p.duration_s) continue;
    auto& robot = g.teams[static_cast<std::size_t>(p.team - 1)].players[static_cast<std::size_t>(p.player - 1)];
    robot.penalty = p.penalty;
    robot.secs_till_unpenalised = static_cast<std::uint8_t>(std::ceil(p.at_s + p.duration_s - t_s));
  }
  return g;
}

}  // namespace slat::sim
