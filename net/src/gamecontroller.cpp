#include "slat/net/gamecontroller.hpp"

#include <bit>
#include <cstring>

namespace slat::net {

namespace {

static_assert(std::endian::native == std::endian::little, "the GameController's packets are little endian");

/// Reads little-endian fields in sequence; the caller checked the size.
class ByteReader {
 public:
  explicit ByteReader(std::span<const std::byte> bytes) : bytes_(bytes) {}
  std::uint8_t u8() { return std::to_integer<std::uint8_t>(bytes_[pos_++]); }
  std::uint16_t u16() {
    const auto lo = u8();
    const auto hi = u8();
    return static_cast<std::uint16_t>(lo | (hi << 8));
  }
  std::int16_t i16() { return static_cast<std::int16_t>(u16()); }
  void skip(std::size_t n) { pos_ += n; }

 private:
  std::span<const std::byte> bytes_;
  std::size_t pos_ = 0;
};

/// Writes little-endian fields in sequence into a buffer of the right size.
class ByteWriter {
 public:
  explicit ByteWriter(std::span<std::byte> bytes) : bytes_(bytes) {}
  void u8(std::uint8_t v) { bytes_[pos_++] = std::byte{v}; }
  void u16(std::uint16_t v) {
    u8(static_cast<std::uint8_t>(v & 0xff));
    u8(static_cast<std::uint8_t>(v >> 8));
  }
  void i16(std::int16_t v) { u16(static_cast<std::uint16_t>(v)); }

 private:
  std::span<std::byte> bytes_;
  std::size_t pos_ = 0;
};

bool header_is(std::span<const std::byte> packet, const char (&magic)[5]) {
  return packet.size() >= 4 && std::memcmp(packet.data(), magic, 4) == 0;
}

GcTeam read_team(ByteReader& in) {
  GcTeam t;
  t.team_number = in.u8();
  t.field_player_colour = in.u8();
  t.goalkeeper_colour = in.u8();
  t.goalkeeper = in.u8();
  t.score = in.u8();
  t.penalty_shot = in.u8();
  t.single_shots = in.u16();
  t.message_budget = in.u16();
  for (auto& p : t.players) {
    p.penalty = in.u8();
    p.secs_till_unpenalised = in.u8();
  }
  return t;
}

void write_team(ByteWriter& out, const GcTeam& t) {
  out.u8(t.team_number);
  out.u8(t.field_player_colour);
  out.u8(t.goalkeeper_colour);
  out.u8(t.goalkeeper);
  out.u8(t.score);
  out.u8(t.penalty_shot);
  out.u16(t.single_shots);
  out.u16(t.message_budget);
  for (const auto& p : t.players) {
    out.u8(p.penalty);
    out.u8(p.secs_till_unpenalised);
  }
}

void put_float(std::byte* at, float v) { std::memcpy(at, &v, sizeof v); }
float get_float(const std::byte* at) {
  float v = 0;
  std::memcpy(&v, at, sizeof v);
  return v;
}

}  // namespace

GcParse parse_game_control(std::span<const std::byte> packet, int team, GameControllerState& s) {
  if (!header_is(packet, "RGme")) return GcParse::bad_header;
  if (packet.size() < 5 || std::to_integer<std::uint8_t>(packet[4]) != kGcVersion) return GcParse::bad_version;
  if (packet.size() != kGcDataSize) return GcParse::bad_size;
  ByteReader in(packet);
  in.skip(5);
  GameControllerState g = s;
  g.packet_number = in.u8();
  g.players_per_team = in.u8();
  g.competition_phase = in.u8();
  g.competition_type = in.u8();
  g.game_phase = in.u8();
  g.state = static_cast<GameState>(in.u8());
  g.set_play = in.u8();
  g.first_half = in.u8();
  g.kicking_team = in.u8();
  g.secs_remaining = in.i16();
  g.secondary_time = in.i16();
  g.teams[0] = read_team(in);
  g.teams[1] = read_team(in);
  if (g.teams[0].team_number == team) {
    g.own_team_index = 0;
  } else if (g.teams[1].team_number == team) {
    g.own_team_index = 1;
  } else {
    return GcParse::other_team;
  }
  g.valid = 1;
  s = g;
  return GcParse::ok;
}

std::array<std::byte, kGcDataSize> encode_game_control(const GameControllerState& g) {
  std::array<std::byte, kGcDataSize> packet{};
  ByteWriter out(packet);
  for (const char c : {'R', 'G', 'm', 'e'}) out.u8(static_cast<std::uint8_t>(c));
  out.u8(kGcVersion);
  out.u8(g.packet_number);
  out.u8(g.players_per_team);
  out.u8(g.competition_phase);
  out.u8(g.competition_type);
  out.u8(g.game_phase);
  out.u8(static_cast<std::uint8_t>(g.state));
  out.u8(g.set_play);
  out.u8(g.first_half);
  out.u8(g.kicking_team);
  out.i16(g.secs_remaining);
  out.i16(g.secondary_time);
  write_team(out, g.teams[0]);
  write_team(out, g.teams[1]);
  return packet;
}

void count_parse(GcParse result, GameControllerState& s) {
  switch (result) {
    case GcParse::ok: ++s.packets; break;
    case GcParse::bad_header: ++s.rejected_header; break;
    case GcParse::bad_version: ++s.rejected_version; break;
    case GcParse::bad_size: ++s.rejected_size; break;
    case GcParse::other_team: ++s.rejected_team; break;
  }
}

std::array<std::byte, kGcReturnSize> encode_return(const GcReturn& r) {
  std::array<std::byte, kGcReturnSize> out{};
  std::memcpy(out.data(), "RGrt", 4);
  out[4] = std::byte{kGcReturnVersion};
  out[5] = std::byte{r.player};
  out[6] = std::byte{r.team};
  out[7] = std::byte{r.fallen};
  for (std::size_t i = 0; i < 3; ++i) put_float(out.data() + 8 + 4 * i, r.pose[i]);
  put_float(out.data() + 20, r.ball_age_s);
  put_float(out.data() + 24, r.ball[0]);
  put_float(out.data() + 28, r.ball[1]);
  return out;
}

bool decode_return(std::span<const std::byte> packet, GcReturn& out) {
  if (packet.size() != kGcReturnSize || !header_is(packet, "RGrt") ||
      std::to_integer<std::uint8_t>(packet[4]) != kGcReturnVersion) {
    return false;
  }
  out.player = std::to_integer<std::uint8_t>(packet[5]);
  out.team = std::to_integer<std::uint8_t>(packet[6]);
  out.fallen = std::to_integer<std::uint8_t>(packet[7]);
  for (std::size_t i = 0; i < 3; ++i) out.pose[i] = get_float(packet.data() + 8 + 4 * i);
  out.ball_age_s = get_float(packet.data() + 20);
  out.ball = {get_float(packet.data() + 24), get_float(packet.data() + 28)};
  return true;
}

}  // namespace slat::net
