// The parser against packets built byte by byte from the layout of
// RoboCupGameControlData.h (version 18) and RoboCupGameControlReturnData.
#include <gtest/gtest.h>

#include <cstring>
#include <vector>

#include "slat/net/gamecontroller.hpp"

using namespace slat::net;

namespace {

class PacketBuilder {
 public:
  PacketBuilder& u8(unsigned v) {
    bytes.push_back(static_cast<std::byte>(v));
    return *this;
  }
  PacketBuilder& u16(unsigned v) { return u8(v & 0xff).u8(v >> 8); }
  PacketBuilder& text(const char* s) {
    for (; *s; ++s) u8(static_cast<unsigned char>(*s));
    return *this;
  }
  std::vector<std::byte> bytes;
};

void team_info(PacketBuilder& b, unsigned number, unsigned budget, unsigned score) {
  b.u8(number).u8(1 /*field colour*/).u8(3 /*goalkeeper colour*/).u8(1 /*goalkeeper*/);
  b.u8(score).u8(0 /*penalty shot*/).u16(0x0005 /*single shots*/).u16(budget);
  for (unsigned p = 0; p < 20; ++p) b.u8(p == 2 ? 4 : 0).u8(p == 2 ? 25 : 0);  // player 3 penalised
}

std::vector<std::byte> game_packet(unsigned version = 18, unsigned team_a = 12, unsigned team_b = 34) {
  PacketBuilder b;
  b.text("RGme").u8(version).u8(77 /*packet number*/).u8(7 /*players per team*/);
  b.u8(1 /*playoff*/).u8(0 /*normal*/).u8(0 /*game phase normal*/).u8(3 /*playing*/).u8(4 /*kick in*/);
  b.u8(1 /*first half*/).u8(34 /*kicking team*/).u16(static_cast<unsigned>(-5) & 0xffff /*secs remaining*/);
  b.u16(17 /*secondary time*/);
  team_info(b, team_a, 1100, 2);
  team_info(b, team_b, 950, 1);
  return b.bytes;
}

}  // namespace

TEST(GameController, LayoutSizes) {
  EXPECT_EQ(game_packet().size(), kGcDataSize);
  EXPECT_EQ(kGcDataSize, 118u);
  EXPECT_EQ(kGcReturnSize, 32u);
}

TEST(GameController, ParsesEveryField) {
  GameControllerState s;
  ASSERT_EQ(parse_game_control(game_packet(), 34, s), GcParse::ok);
  EXPECT_EQ(s.valid, 1);
  EXPECT_EQ(s.packet_number, 77);
  EXPECT_EQ(s.players_per_team, 7);
  EXPECT_EQ(s.competition_phase, 1);
  EXPECT_EQ(s.state, GameState::playing);
  EXPECT_EQ(s.set_play, 4);
  EXPECT_EQ(s.first_half, 1);
  EXPECT_EQ(s.kicking_team, 34);
  EXPECT_EQ(s.secs_remaining, -5);
  EXPECT_EQ(s.secondary_time, 17);
  EXPECT_EQ(s.own_team_index, 1);
  EXPECT_EQ(s.own_team().team_number, 34);
  EXPECT_EQ(s.own_team().message_budget, 950);
  EXPECT_EQ(s.teams[0].message_budget, 1100);
  EXPECT_EQ(s.teams[0].score, 2);
  EXPECT_EQ(s.teams[0].single_shots, 5);
  EXPECT_EQ(s.teams[0].goalkeeper_colour, 3);
  EXPECT_EQ(s.own_team().players[2].penalty, 4);
  EXPECT_EQ(s.own_team().players[2].secs_till_unpenalised, 25);
  EXPECT_EQ(s.own_team().players[3].penalty, 0);
}

TEST(GameController, EncodingGivesTheHandBuiltBytesBack) {
  GameControllerState s;
  const auto packet = game_packet();
  ASSERT_EQ(parse_game_control(packet, 12, s), GcParse::ok);
  const auto encoded = encode_game_control(s);
  ASSERT_EQ(encoded.size(), packet.size());
  for (std::size_t i = 0; i < packet.size(); ++i) {
    EXPECT_EQ(encoded[i], packet[i]) << "byte " << i;
  }
}

TEST(GameController, RejectsOtherVersionSizeHeaderTeam) {
  GameControllerState s;
  EXPECT_EQ(parse_game_control(game_packet(17), 34, s), GcParse::bad_version);
  auto longer = game_packet();
  longer.push_back(std::byte{0});
  EXPECT_EQ(parse_game_control(longer, 34, s), GcParse::bad_size);
  auto shorter = game_packet();
  shorter.resize(60);
  EXPECT_EQ(parse_game_control(shorter, 34, s), GcParse::bad_size);
  auto header = game_packet();
  header[0] = std::byte{'X'};
  EXPECT_EQ(parse_game_control(header, 34, s), GcParse::bad_header);
  EXPECT_EQ(parse_game_control(std::vector<std::byte>(2), 34, s), GcParse::bad_header);
  EXPECT_EQ(parse_game_control(game_packet(), 99, s), GcParse::other_team);
  EXPECT_EQ(s.valid, 0);  // nothing of a refused packet reached the state
}

TEST(GameController, RejectsForeignAndOversizedPackets) {
  GameControllerState s;
  auto oversized = game_packet();
  oversized.resize(1400, std::byte{0x55});
  EXPECT_EQ(parse_game_control(oversized, 34, s), GcParse::bad_size);
  GcReturn r;
  r.team = 34;
  const auto ret = encode_return(r);  // a robot's return packet on the data port
  EXPECT_EQ(parse_game_control(ret, 34, s), GcParse::bad_header);
  const std::vector<std::byte> team_message{std::byte{0xA7}, std::byte{0x51}, std::byte{0}, std::byte{0}};
  EXPECT_EQ(parse_game_control(team_message, 34, s), GcParse::bad_header);
  EXPECT_EQ(parse_game_control({}, 34, s), GcParse::bad_header);
  auto version_only = game_packet();
  version_only.resize(5);
  EXPECT_EQ(parse_game_control(version_only, 34, s), GcParse::bad_size);
  EXPECT_FALSE(decode_return(game_packet(), r));
  auto short_return = std::vector<std::byte>(ret.begin(), ret.end() - 1);
  EXPECT_FALSE(decode_return(short_return, r));
  EXPECT_EQ(s.valid, 0);
}

TEST(GameController, ReturnPacketBytes) {
  GcReturn r;
  r.player = 3;
  r.team = 34;
  r.fallen = 1;
  r.pose = {1000.f, -500.f, 0.5f};
  r.ball_age_s = 1.5f;
  r.ball = {200.f, 10.f};
  const auto p = encode_return(r);
  EXPECT_EQ(std::memcmp(p.data(), "RGrt", 4), 0);
  EXPECT_EQ(std::to_integer<int>(p[4]), 4);
  EXPECT_EQ(std::to_integer<int>(p[5]), 3);
  EXPECT_EQ(std::to_integer<int>(p[6]), 34);
  EXPECT_EQ(std::to_integer<int>(p[7]), 1);
  float x = 0;
  std::memcpy(&x, p.data() + 8, 4);
  EXPECT_EQ(x, 1000.f);
  float ball_age = 0;
  std::memcpy(&ball_age, p.data() + 20, 4);
  EXPECT_EQ(ball_age, 1.5f);
  float ball_y = 0;
  std::memcpy(&ball_y, p.data() + 28, 4);
  EXPECT_EQ(ball_y, 10.f);
  GcReturn back;
  ASSERT_TRUE(decode_return(p, back));
  EXPECT_EQ(back.pose[1], -500.f);
}
