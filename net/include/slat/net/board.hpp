#pragma once
// The team board, <ns>.<team>.<player>.team, written only by slat-net:
//   teammates - TeamStatus: the latest message of each teammate with its
//               receive time and counts (received, lost, rejected, latency)
//   game      - GameControllerState: the latest GameController packet
#include <array>
#include <cstdint>
#include <string_view>
#include <tuple>

#include "slat/net/team_measurement.hpp"
#include "slat/runtime/process_stats.hpp"
#include "slat/shm/board.hpp"

namespace slat::net {

inline constexpr std::string_view kBoard = "team";
inline constexpr std::int32_t kMaxPlayers = 7;  // player numbers 1..7 (SPL: up to 7 on the field)

struct Teammate {
  static constexpr std::string_view kTypeName = "Teammate";
  static constexpr std::uint32_t kSchemaVersion = 1;

  std::uint8_t active = 0;        // 1: a message from this player arrived
  std::int64_t receive_ns = 0;    // when the latest message arrived (receiver's clock)
  std::int64_t latency_ns = 0;    // receive_ns - stamp_ns of the latest message
  std::uint64_t received = 0;     // accepted messages
  std::uint64_t lost = 0;         // sum of the sequence gaps
  std::uint64_t deadline_missed = 0;  // DDS reader deadline misses (silence of 2-3 periods)
  TeamMeasurement message;        // the latest accepted message

  static constexpr auto fields() {
    using S = Teammate;
    return std::tuple{shm::field("active", &S::active),        shm::field("receive_ns", &S::receive_ns),
                      shm::field("latency_ns", &S::latency_ns), shm::field("received", &S::received),
                      shm::field("lost", &S::lost),            shm::field("deadline_missed", &S::deadline_missed),
                      shm::field("message", &S::message)};
  }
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
  static constexpr std::string_view kTypeName = "RejectCounts";
  static constexpr std::uint32_t kSchemaVersion = 1;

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

  static constexpr auto fields() {
    using S = RejectCounts;
    return std::tuple{shm::field("foreign_team", &S::foreign_team), shm::field("own_echo", &S::own_echo),
                      shm::field("unknown_player", &S::unknown_player),
                      shm::field("invalid_value", &S::invalid_value),
                      shm::field("from_future", &S::from_future), shm::field("too_old", &S::too_old),
                      shm::field("duplicate", &S::duplicate), shm::field("malformed", &S::malformed)};
  }
};

struct TeamStatus {
  static constexpr std::string_view kTypeName = "TeamStatus";
  static constexpr std::uint32_t kSchemaVersion = 4;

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

  static constexpr auto fields() {
    using S = TeamStatus;
    return std::tuple{shm::field("teammates", &S::teammates),   shm::field("received", &S::received),
                      shm::field("published", &S::published),   shm::field("not_sent", &S::not_sent),
                      shm::field("withheld", &S::withheld),
                      shm::field("measurements_dropped", &S::measurements_dropped),
                      shm::field("last_message_bytes", &S::last_message_bytes),
                      shm::field("last_published_sequence", &S::last_published_sequence),
                      shm::field("last_published_ns", &S::last_published_ns),
                      shm::field("delivery_timeouts", &S::delivery_timeouts),
                      shm::field("published_bytes", &S::published_bytes),
                      shm::field("rejected", &S::rejected),
                      shm::field("latency_mean_ms", &S::latency_mean_ms),
                      shm::field("latency_max_ms", &S::latency_max_ms)};
  }
};

inline constexpr std::size_t kGcMaxPlayers = 20;  // MAX_NUM_PLAYERS of the GameController

struct GcRobot {
  static constexpr std::string_view kTypeName = "GcRobot";
  static constexpr std::uint32_t kSchemaVersion = 1;
  std::uint8_t penalty = 0;
  std::uint8_t secs_till_unpenalised = 0;
  static constexpr auto fields() {
    return std::tuple{shm::field("penalty", &GcRobot::penalty),
                      shm::field("secs_till_unpenalised", &GcRobot::secs_till_unpenalised)};
  }
};

struct GcTeam {
  static constexpr std::string_view kTypeName = "GcTeam";
  static constexpr std::uint32_t kSchemaVersion = 1;
  std::uint8_t team_number = 0;
  std::uint8_t field_player_colour = 0;
  std::uint8_t goalkeeper_colour = 0;
  std::uint8_t goalkeeper = 0;
  std::uint8_t score = 0;
  std::uint8_t penalty_shot = 0;
  std::uint16_t single_shots = 0;
  std::uint16_t message_budget = 0;
  std::array<GcRobot, kGcMaxPlayers> players{};
  static constexpr auto fields() {
    using S = GcTeam;
    return std::tuple{shm::field("team_number", &S::team_number),
                      shm::field("field_player_colour", &S::field_player_colour),
                      shm::field("goalkeeper_colour", &S::goalkeeper_colour),
                      shm::field("goalkeeper", &S::goalkeeper),
                      shm::field("score", &S::score),
                      shm::field("penalty_shot", &S::penalty_shot),
                      shm::field("single_shots", &S::single_shots),
                      shm::field("message_budget", &S::message_budget),
                      shm::field("players", &S::players)};
  }
};

/// The fields of RoboCupGameControlData (version 18), and receive statistics.
struct GameControllerState {
  static constexpr std::string_view kTypeName = "GameControllerState";
  static constexpr std::uint32_t kSchemaVersion = 1;

  std::uint8_t valid = 0;          // 1: a packet for our team arrived
  std::int64_t receive_ns = 0;
  std::uint8_t packet_number = 0;
  std::uint8_t players_per_team = 0;
  std::uint8_t competition_phase = 0;
  std::uint8_t competition_type = 0;
  std::uint8_t game_phase = 0;
  std::uint8_t state = 0;          // 0 initial, 1 ready, 2 set, 3 playing, 4 finished, 5 standby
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

  static constexpr auto fields() {
    using S = GameControllerState;
    return std::tuple{shm::field("valid", &S::valid),
                      shm::field("receive_ns", &S::receive_ns),
                      shm::field("packet_number", &S::packet_number),
                      shm::field("players_per_team", &S::players_per_team),
                      shm::field("competition_phase", &S::competition_phase),
                      shm::field("competition_type", &S::competition_type),
                      shm::field("game_phase", &S::game_phase),
                      shm::field("state", &S::state),
                      shm::field("set_play", &S::set_play),
                      shm::field("first_half", &S::first_half),
                      shm::field("kicking_team", &S::kicking_team),
                      shm::field("secs_remaining", &S::secs_remaining),
                      shm::field("secondary_time", &S::secondary_time),
                      shm::field("teams", &S::teams),
                      shm::field("own_team_index", &S::own_team_index),
                      shm::field("packets", &S::packets),
                      shm::field("rejected_header", &S::rejected_header),
                      shm::field("rejected_version", &S::rejected_version),
                      shm::field("rejected_size", &S::rejected_size),
                      shm::field("rejected_team", &S::rejected_team),
                      shm::field("returns_sent", &S::returns_sent)};
  }
};

/// The board's entries (the list above), for its writer and every reader.
shm::BoardLayout board_layout();

}  // namespace slat::net

SLAT_SHM_SCHEMA_ELSEWHERE(slat::net::TeamStatus);
SLAT_SHM_SCHEMA_ELSEWHERE(slat::net::GameControllerState);
