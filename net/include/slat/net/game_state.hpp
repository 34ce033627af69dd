#pragma once
// The game's state as the GameController sends it (RoboCupGameControlData's
// state): one type for the team board, behavior, localization and the sim.
#include <array>
#include <cstdint>
#include <string_view>

#include "slat/core/enum_names.hpp"

namespace slat::net {

/// STATE_* of the GameController (v18; v15 has no standby).
enum class GameState : std::uint8_t { initial = 0, ready = 1, set = 2, playing = 3, finished = 4, standby = 5 };
constexpr std::array<std::string_view, 6> enum_names(GameState) {
  return {"initial", "ready", "set", "playing", "finished", "standby"};
}
inline std::string_view to_string(GameState state) { return core::name_of(state); }

}  // namespace slat::net
