#pragma once
// The SPL-legal compact team message: a TeamMeasurement bit-packed into at
// most 128 bytes (the rules' limit for one team message on UDP port
// 10000 + team).
//
// What fits (bits; the bit stream is LSB first, zero padded to whole bytes):
//   header       24  magic 0xA7 (8), format version (4), team (8), player 1..7 (3),
//                    keyframe flag (1)
//   sequence     16  the low 16 bits; the receiver unwraps against the last one
//   stamp        24  in 10 us units modulo 2^24 (168 s); the receiver takes the
//                    stamp nearest its own clock (the team shares one clock base)
//   e_t          12  [0, 8) in steps of 1/512; larger values are sent as 8 - 1/512
//   odometry     41  dx, dy: 14 bits each, 1 mm (+-8191 mm); dtheta: 13 bits over
//                    +-4 pi (3.1 mrad)
//   pose         40  x, y: 14 bits each, 1 mm (+-8191 mm); theta: 12 bits,
//                    wrapped to [-pi, pi) (1.5 mrad)
//   pose cov     45  sigma_x, sigma_y: 8 bits log over [0.1 mm, 10 m] (+-2.3 %);
//                    sigma_theta: 8 bits log over [1e-4, 10] rad (+-2.3 %);
//                    correlations xy, xt, yt: 7 bits each, rounded toward zero (1/63)
//   counts       14  landmarks 0..16 (5), robots 0..8 (4), moving objects 0..8 (4),
//                    ball 0..1 (1)
//   kick flag     1  the sender kicked since its last message
//   view         20  what the camera covered: its centre's bearing (8 bits, wrapped
//                    to [-pi, pi)), half angle (6 bits of 0.025 rad, 0..1.575 rad),
//                    range (6 bits of 200 mm, 0..12.6 m; 0: not sent). It is not
//                    sent when robots or moving objects were dropped: the
//                    receiver would take them for robots not seen.
//   = 237 bits of fixed part, then with the kick flag 36 bits of kick: its age
//   before the stamp (8 bits of 10 ms, 0..2.55 s), the ball's speed (8 bits
//   of 40 mm/s) and direction (8 bits, wrapped to [-pi, pi)), the velocity's
//   sigma along and across its direction (6 bits log over [1, 1e4] mm/s each;
//   the kicker's covariance has its axes there, a cross term is dropped);
//   then 47 bits per range/bearing
//   measurement: kind (4), id 0..15 (4; a larger id is sent as 0, unknown),
//   range 12 bits of 4 mm (0..16380 mm), bearing 10 bits wrapped to [-pi, pi)
//   (6.1 mrad), sigma_range 6 bits log over [1 mm, 10 m] (+-7.6 %),
//   sigma_bearing 6 bits log over [1e-4, pi] rad (+-8.7 %), the correlation
//   5 bits rounded toward zero (1/15).
// So at most 16 of the 33 measurements a TeamMeasurement can hold fit
// (237 + 16 * 47 = 989 bits = 124 bytes), 15 with a kick. What does not fit is dropped in
// this order of keeping: the ball, then the robots, then the landmarks (in
// the order perception listed them: landmarks before lines), then the moving
// objects; each list keeps its head. Dropped as well: the sequence number's
// high bits and the stamp below 10 us (the receiver rebuilds both), standard
// deviations below a range's bottom (sent as the bottom; exactly 0 stays 0)
// or above its top (sent as the top: a heading sigma above 10 rad or a
// bearing sigma above pi carries no information anyway).
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>

#include "slat/net/team_measurement.hpp"

namespace slat::net {

inline constexpr std::size_t kCompactMaxBytes = 128;
inline constexpr std::uint8_t kCompactMagic = 0xA7;
inline constexpr std::uint8_t kCompactVersion = 3;
inline constexpr std::size_t kCompactFixedBits = 237;
inline constexpr std::size_t kCompactKickBits = 36;
inline constexpr std::size_t kCompactMeasurementBits = 47;
/// How many measurements fit, with a kick or without.
constexpr std::size_t compact_max_measurements(bool kick) {
  return (kCompactMaxBytes * 8 - kCompactFixedBits - (kick ? kCompactKickBits : 0)) / kCompactMeasurementBits;
}
inline constexpr std::size_t kCompactMaxMeasurements = compact_max_measurements(false);  // 16
inline constexpr std::int64_t kCompactStampUnitNs = 10'000;

/// Bytes of a compact message with `measurements` range/bearing measurements.
constexpr std::size_t compact_size(std::size_t measurements, bool kick = false) {
  return (kCompactFixedBits + (kick ? kCompactKickBits : 0) + measurements * kCompactMeasurementBits + 7) / 8;
}
static_assert(compact_size(kCompactMaxMeasurements) <= kCompactMaxBytes);
static_assert(compact_size(compact_max_measurements(true), true) <= kCompactMaxBytes);

struct CompactPacket {
  std::array<std::byte, kCompactMaxBytes> bytes{};
  std::size_t size = 0;
  /// Measurements that did not fit, per list.
  std::uint32_t dropped_landmarks = 0;
  std::uint32_t dropped_robots = 0;
  std::uint32_t dropped_moving_objects = 0;
  std::uint32_t dropped() const { return dropped_landmarks + dropped_robots + dropped_moving_objects; }
  std::span<const std::byte> data() const { return {bytes.data(), size}; }
};

/// Encodes `m`; nullopt when it cannot be sent (a value that values_valid
/// refuses, a team outside 0..255 or a player outside 1..7).
std::optional<CompactPacket> encode_compact(const TeamMeasurement& m);

enum class CompactDecode { ok, bad_magic, bad_version, bad_size, bad_count, bad_padding };
std::string_view to_string(CompactDecode result);

/// Decodes a packet into `out`. `out.sequence` holds only the low 16 bits
/// (see unwrap_sequence); the stamp is the one nearest now_ns. The values are
/// not checked beyond what the format bounds (check_message does that).
CompactDecode decode_compact(std::span<const std::byte> packet, std::int64_t now_ns, TeamMeasurement& out);

/// The full sequence number nearest `last` (the last one of that sender)
/// whose low 16 bits are `low`; `low` itself without a last one.
std::uint32_t unwrap_sequence(std::uint16_t low, std::optional<std::uint32_t> last);

}  // namespace slat::net
