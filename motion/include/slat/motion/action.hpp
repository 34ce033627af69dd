#pragma once
// What the body is doing and whether it stands: on the motion board, read by
// perception (the own kick), behavior and the sim. A types-only header of
// slat_motion_types, so its readers need not link the walk engine.
#include <array>
#include <cstdint>
#include <string_view>

#include "slat/core/enum_names.hpp"

namespace slat::motion {

/// What the body is doing (the motion board's state.action and status.action).
enum class Action : std::uint8_t {
  stand = 0, walk = 1, sit = 2, kick_left = 3, kick_right = 4,
  get_up_front = 5, get_up_back = 6, falling = 7, getting_ready = 8,  // the "stand" motion file
};
constexpr std::array<std::string_view, 9> enum_names(Action) {
  return {"stand", "walk", "sit", "kick_left", "kick_right", "get_up_front", "get_up_back", "falling",
          "getting_ready"};
}
inline std::string_view to_string(Action a) { return core::name_of(a); }

/// The fall detector's state (motion/fall_detector.hpp).
enum class FallState : std::uint8_t { upright, falling, lying_front, lying_back };
constexpr std::array<std::string_view, 4> enum_names(FallState) {
  return {"upright", "falling", "lying_front", "lying_back"};
}

}  // namespace slat::motion
