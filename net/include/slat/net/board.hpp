#pragma once
// The team board, <ns>.<team>.<player>.team, written only by slat-net:
//   teammates - TeamStatus: the latest message of each teammate with its
//               receive time and counts (received, lost, rejected, latency)
//   game      - GameControllerState: the latest GameController packet
#include <array>
#include <cstdint>
#include <string_view>
#include <tuple>

#include "slat/net/game_state.hpp"
#include "slat/net/team_measurement.hpp"
#include "slat/runtime/board.hpp"

namespace slat::net {

inline constexpr std::int32_t kMaxPlayers = 7;  // player numbers 1..7 (SPL: up to 7 on the field)

struct Teammate {
  std::uint8_t active = 0;        // 1: a message from this player arrived
  std::int64_t receive_ns = 0;    // when the latest message arrived (receiver's clock)
  std::int64_t latency_ns = 0;    // receive_ns - stamp_ns of the latest message
  std::uint64_t received = 0;     // accepted messages
  std::uint64_t lost = 0;         // sum of the sequence gaps
  std::uint64_t deadline_missed = 0;  // DDS reader deadline misses (silence of 2-3 periods)
  TeamMeasurement message;        // the latest accepted message

  SLAT_REPRESENTATION(Teammate, 1, active, receive_ns, latency_ns, received, lost, deadline_missed, message)
};

/// Why an incoming team message was not written to the board.
enum class RejectReason : std::uint8_t {
  foreign_team = 0,
  own_echo,
  unknown_player,
  invalid_value,  // NaN, infinite, out of range, counts beyond the bounds
  from_future,
  too_old,
  duplicate,      // a sequence number already seen (or older)
  malformed,      // could not be decoded
};
inline constexpr std::size_t kRejectReasons = 8;
std::string_view to_string(RejectReason reason);

struct RejectCounts {
  std::uint64_t foreign_team = 0;
  std::uint64_t own_echo = 0;
  std::uint64_t unknown_player = 0;
  std::uint64_t invalid_value = 0;
  std::uint64_t from_future = 0;
  std::uint64_t too_old = 0;
  std::uint64_t duplicate = 0;
  std::uint64_t malformed = 0;

  std::uint64_t& operator[](RejectReason reason);
  std::uint64_t total() const {
    return foreign_team + own_echo + unknown_player + invalid_value + from_future + too_old + duplicate +
           malformed;
  }

  SLAT_REPRESENTATION(RejectCounts, 1, foreign_team, own_echo, unknown_player, invalid_value, from_future,
                      too_old, duplicate, malformed)
};

struct TeamStatus {
  std::array<Teammate, kMaxPlayers> teammates{};  // index: player - 1 (own slot stays empty)
  std::uint64_t received = 0;   // accepted from all teammates
  std::uint64_t published = 0;  // own messages sent
  std::uint64_t not_sent = 0;   // own messages the transport or the budget dropped
  std::uint64_t withheld = 0;   // of those, the keyframes the SPL budget governor held back
  std::uint64_t measurements_dropped = 0;  // own measurements that did not fit the compact message
  std::uint32_t last_message_bytes = 0;    // payload of the last own message on the wire
  std::uint32_t last_published_sequence = 0;  // sequence number of the last own message sent
  std::int64_t last_published_ns = 0;         // and when it was sent (lockstep: the sim's time)
  std::uint64_t delivery_timeouts = 0;        // lockstep: teammates' messages given up for lost
  std::uint64_t published_bytes = 0;       // payload of all own messages sent
  RejectCounts rejected;
  double latency_mean_ms = 0;   // over all accepted messages
  double latency_max_ms = 0;

  const Teammate& of(std::int32_t player) const { return teammates[static_cast<std::size_t>(player - 1)]; }
  Teammate& of(std::int32_t player) { return teammates[static_cast<std::size_t>(player - 1)]; }

  SLAT_REPRESENTATION(TeamStatus, 4, teammates, received, published, not_sent, withheld, measurements_dropped,
                      last_message_bytes, last_published_sequence, last_published_ns, delivery_timeouts,
                      published_bytes, rejected, latency_mean_ms, latency_max_ms)
};

inline constexpr std::size_t kGcMaxPlayers = 20;  // MAX_NUM_PLAYERS of the GameController

struct GcRobot {
  std::uint8_t penalty = 0;
  std::uint8_t secs_till_unpenalised = 0;
  SLAT_REPRESENTATION(GcRobot, 1, penalty, secs_till_unpenalised)
};

struct GcTeam {
  std::uint8_t team_number = 0;
  std::uint8_t field_player_colour = 0;
  std::uint8_t goalkeeper_colour = 0;
  std::uint8_t goalkeeper = 0;
  std::uint8_t score = 0;
  std::uint8_t penalty_shot = 0;
  std::uint16_t single_shots = 0;
  std::uint16_t message_budget = 0;
  std::array<GcRobot, kGcMaxPlayers> players{};
  SLAT_REPRESENTATION(GcTeam, 1, team_number, field_player_colour, goalkeeper_colour, goalkeeper, score,
                      penalty_shot, single_shots, message_budget, players)
};

/// The fields of RoboCupGameControlData (version 18), and receive statistics.
struct GameControllerState {
  std::uint8_t valid = 0;          // 1: a packet for our team arrived
  std::int64_t receive_ns = 0;
  std::uint8_t packet_number = 0;
  std::uint8_t players_per_team = 0;
  std::uint8_t competition_phase = 0;
  std::uint8_t competition_type = 0;
  std::uint8_t game_phase = 0;
  GameState state = GameState::initial;
  std::uint8_t set_play = 0;
  std::uint8_t first_half = 0;
  std::uint8_t kicking_team = 0;   // a team number, 255: none
  std::int16_t secs_remaining = 0;
  std::int16_t secondary_time = 0;
  std::array<GcTeam, 2> teams{};
  std::uint8_t own_team_index = 0;  // which of teams[] is ours
  std::uint64_t packets = 0;        // accepted
  std::uint64_t rejected_header = 0;
  std::uint64_t rejected_version = 0;
  std::uint64_t rejected_size = 0;
  std::uint64_t rejected_team = 0;  // neither team is ours
  std::uint64_t returns_sent = 0;

  const GcTeam& own_team() const { return teams[own_team_index]; }

  SLAT_REPRESENTATION(GameControllerState, 1, valid, receive_ns, packet_number, players_per_team,
                      competition_phase, competition_type, game_phase, state, set_play, first_half,
                      kicking_team, secs_remaining, secondary_time, teams, own_team_index, packets,
                      rejected_header, rejected_version, rejected_size, rejected_team, returns_sent)
};

/// The team board (entries above), written only by slat-net.
using TeamBoard = runtime::ProcessBoard<"team", shm::Latest<"teammates", TeamStatus>,
                                        shm::Latest<"game", GameControllerState>>;

}  // namespace slat::net

SLAT_SHM_SCHEMA_ELSEWHERE(slat::net::TeamStatus);
SLAT_SHM_SCHEMA_ELSEWHERE(slat::net::GameControllerState);
