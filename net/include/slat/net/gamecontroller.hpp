#pragma once
// The GameController's packets, parsed by hand from the byte layout of
// RoboCupGameControlData.h (struct version 18, little endian, no padding:
// every field sits at its natural alignment) and RoboCupGameControlReturnData
// (version 4).
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "slat/net/board.hpp"

namespace slat::net {

inline constexpr std::uint8_t kGcVersion = 18;
inline constexpr std::size_t kGcTeamInfoSize = 10 + 2 * kGcMaxPlayers;  // 50
inline constexpr std::size_t kGcDataSize = 18 + 2 * kGcTeamInfoSize;     // 118
inline constexpr std::uint8_t kGcReturnVersion = 4;
inline constexpr std::size_t kGcReturnSize = 32;

enum class GcParse { ok, bad_header, bad_version, bad_size, other_team };

/// Parses a packet into the game fields of `state` (counts untouched) when it
/// is a version-18 packet of the right size that names `team`.
GcParse parse_game_control(std::span<const std::byte> packet, int team, GameControllerState& state);
/// The packet a GameController sends for the game fields of `state` (the
/// inverse of parse_game_control; the sim's GameController uses it).
std::array<std::byte, kGcDataSize> encode_game_control(const GameControllerState& state);
/// Counts the outcome in `state`.
void count_parse(GcParse result, GameControllerState& state);

struct GcReturn {
  std::uint8_t player = 0;
  std::uint8_t team = 0;
  std::uint8_t fallen = 0;
  std::array<float, 3> pose{};  // x mm, y mm, theta rad, field frame
  float ball_age_s = -1.f;      // -1: not seen
  std::array<float, 2> ball{};  // mm, robot frame
};
std::array<std::byte, kGcReturnSize> encode_return(const GcReturn& r);
/// For tests and tools: the inverse of encode_return (false if not a version-4 "RGrt").
bool decode_return(std::span<const std::byte> packet, GcReturn& out);

}  // namespace slat::net
