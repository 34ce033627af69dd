// Real slat-net processes over real Fast DDS on this host. Each test has its
// own board namespace, team number and DDS domain, so parallel runs never
// cross-talk.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <iostream>
#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <thread>

#include "slat/core/time.hpp"
#include "slat/net/asan_options.hpp"
#include "slat/net/board.hpp"
#include "slat/net/compact.hpp"
#include "slat/net/convert.hpp"
#include "slat/net/dds_transport.hpp"
#include "slat/net/gamecontroller.hpp"
#include "slat/net/udp.hpp"
#include "slat/testing/child_process.hpp"
#include "slat/testing/unique_ns.hpp"
#include "slat/testing/wait.hpp"
#include "net_test_support.hpp"

using namespace slat;
using namespace slat::net_test;
using namespace std::chrono_literals;

namespace {

void exchange(int players, bool spl = false) {
  test::ScopedNamespace ns("net");
  const int team = 40 + static_cast<int>(getpid() % 50);
  const int domain = unique_domain();
  const auto extra = spl ? spl_options(team) : std::vector<std::string>{};
  std::vector<std::unique_ptr<Robot>> robots;
  for (int p = 1; p <= players; ++p) robots.push_back(std::make_unique<Robot>(ns, team, p, domain, extra));

  // Until discovery is done every robot sends every 50 ms.
  const auto deadline = std::chrono::steady_clock::now() + 30s;
  bool all = false;
  while (!all && std::chrono::steady_clock::now() < deadline) {
    for (auto& r : robots) r->send(0);
    std::this_thread::sleep_for(50ms);
    all = true;
    for (auto& r : robots) all = all && sees_all(*r, players);
  }
  for (auto& r : robots) {
    if (all) break;
    const auto s = r->status();
    if (s) std::cerr << "robot " << r->player_number << " published " << s->published << " received " << s->received << " rejected " << s->rejected.total() << "\n";
    std::cerr << r->net_process.read_out_line(10);
  }
  ASSERT_TRUE(all) << "not every robot heard every teammate within 30 s";

  std::vector<net::TeamStatus> before;
  for (auto& r : robots) before.push_back(*r->status());
  constexpr int kMessages = 20;
  for (int i = 1; i <= kMessages; ++i) {
    for (auto& r : robots) r->send(10.0 * i);
    std::this_thread::sleep_for(30ms);
  }
  std::this_thread::sleep_for(500ms);

  for (std::size_t i = 0; i < robots.size(); ++i) {
    auto& r = *robots[i];
    const auto s = r.status();
    ASSERT_TRUE(s);
    EXPECT_TRUE(r.net_process.running());
    EXPECT_EQ(s->published, before[i].published + kMessages) << "robot " << r.player_number;
    if (spl) {
      EXPECT_EQ(s->last_message_bytes, net::compact_size(1));  // the ball only
    } else {
      EXPECT_EQ(s->last_message_bytes, net::serialized_size(measurement(1, 0)));
    }
    EXPECT_EQ(s->rejected.total() - s->rejected.own_echo, 0u) << "robot " << r.player_number;
    for (int p = 1; p <= players; ++p) {
      if (p == r.player_number) continue;
      const auto& mate = s->of(p);
      const auto sender = *robots[static_cast<std::size_t>(p - 1)]->status();
      SCOPED_TRACE("robot " + std::to_string(r.player_number) + " about player " + std::to_string(p));
      EXPECT_EQ(mate.message.player, p);
      EXPECT_EQ(mate.message.team, team);
      EXPECT_EQ(mate.message.sequence, sender.published);  // the last message arrived
      EXPECT_DOUBLE_EQ(mate.message.pose_x_mm, 10.0 * kMessages);
      EXPECT_DOUBLE_EQ(mate.message.pose_y_mm, 100.0 * p);
      EXPECT_EQ(mate.received - before[i].of(p).received, kMessages);  // one host: nothing lost
      EXPECT_EQ(mate.lost, before[i].of(p).lost);
      EXPECT_GT(mate.latency_ns, 0);
      EXPECT_LT(mate.latency_ns, 200'000'000);
    }
  }
  for (auto& r : robots) {
    r->net_process.kill(SIGTERM);
    EXPECT_EQ(r->net_process.wait(), 0) << r->net_process.err();
  }
}

}  // namespace

TEST(NetProcesses, TwoRobotsExchange) { exchange(2); }

TEST(NetProcesses, FiveRobotsExchange) { exchange(5); }

TEST(NetProcesses, TwoRobotsExchangeCompactMessages) { exchange(2, true); }

TEST(NetProcesses, BadMessagesAreCountedAndRejected) {
  test::ScopedNamespace ns("netbad");
  const int team = 100 + static_cast<int>(getpid() % 50);
  const int domain = unique_domain();
  Robot robot(ns, team, 1, domain);

  net::DdsSettings settings;
  settings.profiles_file = std::string(SLAT_SOURCE_DIR) + "/config/dds/profiles.xml";
  settings.domain_id = domain;
  settings.team = team;
  settings.ns = ns.name();  // the partition slat-net of this namespace listens on
  settings.participant_name = "intruder";
  net::DdsTransport injector(settings);

  auto good = [&](std::uint32_t seq) {
    auto m = measurement(2, 5);
    m.team = team;
    m.player = 2;
    m.sequence = seq;
    return m;
  };
  // Wait until slat-net hears the injector.
  std::uint32_t seq = 0;
  const auto deadline = std::chrono::steady_clock::now() + 30s;
  while (std::chrono::steady_clock::now() < deadline) {
    injector.send(good(++seq));
    std::this_thread::sleep_for(50ms);
    const auto s = robot.status();
    if (s && s->of(2).active) break;
  }
  const auto before = robot.status();
  ASSERT_TRUE(before && before->of(2).active);

  const std::uint32_t last_accepted = seq;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  auto bad = [&](auto change) {
    auto m = good(++seq);
    change(m);
    injector.send(m);
    std::this_thread::sleep_for(5ms);
  };
  bad([&](net::TeamMeasurement& m) { m.team = team + 1; });
  bad([](net::TeamMeasurement& m) { m.player = 1; });  // pretends to be the robot itself
  bad([](net::TeamMeasurement& m) { m.player = 9; });
  bad([&](net::TeamMeasurement& m) { m.pose_x_mm = nan; });
  bad([&](net::TeamMeasurement& m) { m.ball[0].range_mm = nan; });
  bad([](net::TeamMeasurement& m) { m.pose_theta_rad = 100; });
  bad([](net::TeamMeasurement& m) { m.stamp_ns += 5'000'000'000; });
  bad([](net::TeamMeasurement& m) { m.stamp_ns -= 10'000'000'000; });
  injector.send(good(last_accepted));  // a duplicate of the last accepted number
  std::this_thread::sleep_for(5ms);
  injector.send(good(++seq));  // still fine afterwards
  std::this_thread::sleep_for(500ms);

  const auto s = robot.status();
  ASSERT_TRUE(s);
  EXPECT_TRUE(robot.net_process.running());
  EXPECT_EQ(s->rejected.foreign_team - before->rejected.foreign_team, 1u);
  EXPECT_EQ(s->rejected.own_echo - before->rejected.own_echo, 1u);
  EXPECT_EQ(s->rejected.unknown_player, 1u);
  EXPECT_EQ(s->rejected.invalid_value, 3u);
  EXPECT_EQ(s->rejected.from_future, 1u);
  EXPECT_EQ(s->rejected.too_old, 1u);
  EXPECT_EQ(s->rejected.duplicate, 1u);
  EXPECT_EQ(s->of(2).received - before->of(2).received, 1u);
  EXPECT_EQ(s->of(2).message.sequence, seq);
  EXPECT_DOUBLE_EQ(s->of(2).message.pose_x_mm, 5.0);  // nothing bad reached the board
  EXPECT_FALSE(s->of(9 > net::kMaxPlayers ? 7 : 9).active);
  robot.net_process.kill(SIGTERM);
  EXPECT_EQ(robot.net_process.wait(), 0) << robot.net_process.err();
}

namespace {

std::vector<std::byte> gc_packet(unsigned version, unsigned team) {
  std::vector<std::byte> p(net::kGcDataSize, std::byte{0});
  std::memcpy(p.data(), "RGme", 4);
  p[4] = std::byte(static_cast<unsigned char>(version));
  p[5] = std::byte{9};   // packet number
  p[6] = std::byte{7};   // players per team
  p[10] = std::byte{3};  // state: playing
  p[14] = std::byte{0x2c};  // secs remaining 300 = 0x012c
  p[15] = std::byte{0x01};
  p[18] = std::byte(static_cast<unsigned char>(team));  // teams[0].teamNumber
  p[26] = std::byte{0xb0};  // teams[0].messageBudget 1200 = 0x04b0
  p[27] = std::byte{0x04};
  return p;
}

}  // namespace

TEST(NetProcesses, GameControllerStateAndReturnPacket) {
  test::ScopedNamespace ns("netgc");
  const int team = 60;
  net::UdpSocket return_receiver("127.0.0.1", 0);
  int gc_port = 0;
  {
    net::UdpSocket probe("127.0.0.1", 0);
    gc_port = probe.port();
  }
  test::ChildProcess slat_net({test::program("slat-net"), "--ns", ns.name(), "--team", std::to_string(team),
                               "--player", "2", "--config-dir", std::string(SLAT_SOURCE_DIR) + "/config",
                               "--domain-id", std::to_string(unique_domain()), "--gc-address", "127.0.0.1",
                               "--gc-port", std::to_string(gc_port), "--gc-return-port",
                               std::to_string(return_receiver.port()), "--log-level", "warn"});
  net::UdpSocket gc("127.0.0.1", 0);
  shm::Reader<net::TeamBoard> board(ns.board("team", team, 2));
  ASSERT_TRUE(board.wait_open(10 * core::kNanosPerSecond));
  gc.send_to(gc_packet(17, team), "127.0.0.1", gc_port);
  gc.send_to(gc_packet(18, team + 1), "127.0.0.1", gc_port);
  auto short_packet = gc_packet(18, team);
  short_packet.resize(50);
  gc.send_to(short_packet, "127.0.0.1", gc_port);
  auto oversized = gc_packet(18, team);
  oversized.resize(2000, std::byte{0x55});
  gc.send_to(oversized, "127.0.0.1", gc_port);
  net::GcReturn foreign;  // another robot's return packet on the data port
  foreign.team = static_cast<std::uint8_t>(team);
  gc.send_to(net::encode_return(foreign), "127.0.0.1", gc_port);
  gc.send_to(gc_packet(18, team), "127.0.0.1", gc_port);

  std::optional<net::GcReturn> answer;
  const auto deadline = std::chrono::steady_clock::now() + 5s;
  while (!answer && std::chrono::steady_clock::now() < deadline) {
    std::array<std::byte, 64> buffer{};
    if (const auto n = return_receiver.receive(buffer)) {
      net::GcReturn r;
      if (net::decode_return(std::span(buffer.data(), *n), r)) answer = r;
    }
    std::this_thread::sleep_for(10ms);
  }
  ASSERT_TRUE(answer) << "no return packet";
  EXPECT_EQ(answer->team, team);
  EXPECT_EQ(answer->player, 2);

  const auto game = board.read<"game">();
  ASSERT_TRUE(game);
  EXPECT_EQ(game->value.valid, 1);
  EXPECT_EQ(game->value.state, net::GameState::playing);
  EXPECT_EQ(game->value.secs_remaining, 300);
  EXPECT_EQ(game->value.own_team().message_budget, 1200);
  EXPECT_EQ(game->value.packets, 1u);
  EXPECT_EQ(game->value.rejected_version, 1u);
  EXPECT_EQ(game->value.rejected_team, 1u);
  EXPECT_EQ(game->value.rejected_size, 2u);
  EXPECT_EQ(game->value.rejected_header, 1u);
  slat_net.kill(SIGTERM);
  EXPECT_EQ(slat_net.wait(), 0) << slat_net.err();
}

TEST(NetProcesses, CompactMessagesKeepTheGameControllersBudget) {
  test::ScopedNamespace ns("netbudget");
  const int team = 140 + static_cast<int>(getpid() % 50);
  const int gc_port = free_udp_port();
  auto options = spl_options(team);
  options.insert(options.end(), {"--gc-address", "127.0.0.1", "--gc-port", std::to_string(gc_port)});
  Robot robot(ns, team, 1, unique_domain(), options);
  shm::Reader<net::TeamBoard> board(ns.board("team", team, 1));
  ASSERT_TRUE(board.wait_open(10 * core::kNanosPerSecond));

  // 40 messages left for the team of 5, 10 in reserve: at most 6 for this robot.
  auto packet = gc_packet(18, static_cast<unsigned>(team));
  packet[26] = std::byte{40};
  packet[27] = std::byte{0};
  net::UdpSocket gc("127.0.0.1", 0);
  gc.send_to(packet, "127.0.0.1", gc_port);
  ASSERT_TRUE(test::wait_until(
      [&] {
        const auto game = board.read<"game">();
        return game && game->value.valid && game->value.own_team().message_budget == 40;
      },
      5.0));

  constexpr int kKeyframes = 30;
  for (int i = 0; i < kKeyframes; ++i) {
    robot.send(i);
    std::this_thread::sleep_for(20ms);
  }
  ASSERT_TRUE(test::wait_until(
      [&] {
        const auto s = robot.status();
        return s && s->published + s->withheld == kKeyframes;
      },
      5.0));
  const auto s = *robot.status();
  EXPECT_GE(s.published, 1u);
  EXPECT_LE(s.published, 6u);
  EXPECT_EQ(s.not_sent, s.withheld);
  EXPECT_TRUE(robot.net_process.running());
  robot.net_process.kill(SIGTERM);
  EXPECT_EQ(robot.net_process.wait(), 0) << robot.net_process.err();
}

TEST(NetProcesses, BadCompactPacketsAreCountedAndRejected) {
  test::ScopedNamespace ns("netsplbad");
  const int team = 190 + static_cast<int>(getpid() % 50);
  const auto options = spl_options(team);
  const int port = std::stoi(options.back()) + team;
  Robot robot(ns, team, 1, unique_domain(), options);
  ASSERT_TRUE(test::wait_until([&] { return robot.status().has_value(); }, 10.0));
  net::UdpSocket injector("127.0.0.1", 0);
  auto send = [&](std::span<const std::byte> bytes) {
    injector.send_to(bytes, "127.0.0.1", port);
    std::this_thread::sleep_for(5ms);
  };
  auto teammate = [&](std::uint32_t seq) {
    auto m = measurement(2, 5);
    m.team = team;
    m.player = 2;
    m.sequence = seq;
    return *net::encode_compact(m);
  };
  const auto good = teammate(1);
  send(good.data());
  ASSERT_TRUE(test::wait_until([&] { return robot.status()->of(2).active; }, 5.0));

  const auto truncated = std::vector<std::byte>(good.data().begin(), good.data().end() - 1);
  send(truncated);
  std::vector<std::byte> oversized(1400, std::byte{0});
  std::copy(good.data().begin(), good.data().end(), oversized.begin());
  send(oversized);
  auto game = gc_packet(18, static_cast<unsigned>(team));  // a GameController packet on the team port
  send(game);
  std::vector<std::byte> noise(64, std::byte{0x5a});
  send(noise);
  auto foreign = measurement(2, 5);
  foreign.team = team + 1;
  foreign.player = 2;
  send(net::encode_compact(foreign)->data());
  auto far = measurement(2, 5);
  far.team = team;
  far.player = 2;
  far.sequence = 2;
  far.ball[0].range_mm = 15000;
  auto bad_range = *net::encode_compact(far);
  // The range field of the ball (the last 47 bits before the padding) at
  // its maximum: 16380 mm, beyond what validation allows.
  const std::size_t range_at = net::kCompactFixedBits + 8;
  for (std::size_t bit = range_at; bit < range_at + 12; ++bit) {
    bad_range.bytes[bit / 8] |= std::byte{static_cast<unsigned char>(1u << (bit % 8))};
  }
  send(bad_range.data());
  send(teammate(3).data());
  ASSERT_TRUE(test::wait_until([&] { return robot.status()->of(2).message.sequence == 3; }, 5.0));

  const auto s = *robot.status();
  EXPECT_TRUE(robot.net_process.running());
  EXPECT_EQ(s.rejected.malformed, 4u);
  EXPECT_EQ(s.rejected.foreign_team, 1u);
  EXPECT_EQ(s.rejected.invalid_value, 1u);
  EXPECT_EQ(s.of(2).received, 2u);
  EXPECT_DOUBLE_EQ(s.of(2).message.ball[0].range_mm, 1500.0);  // nothing bad reached the board
  robot.net_process.kill(SIGTERM);
  EXPECT_EQ(robot.net_process.wait(), 0) << robot.net_process.err();
}
