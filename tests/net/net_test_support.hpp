#pragma once
// What the process-level tests of slat-net share: a robot is its perception
// board (written by the test) and a real slat-net process.
#include <arpa/inet.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <optional>
#include <string>
#include <vector>

#include "slat/core/time.hpp"
#include "slat/net/board.hpp"
#include "slat/testing/child_process.hpp"
#include "slat/testing/unique_ns.hpp"

namespace slat::net_test {

using namespace slat;

inline int unique_domain() {
  static int counter = 0;
  return 20 + static_cast<int>((getpid() * 7 + counter++) % 200);
}

/// A perception board with only what slat-net reads of it: the test stands in for slat-perception.
using PerceptionStandIn = runtime::ProcessBoard<"perception", net::OutgoingEntry>;

inline net::TeamMeasurement measurement(int player, double x) {
  net::TeamMeasurement m;
  m.stamp_ns = core::monotonic_ns();
  m.pose_x_mm = x;
  m.pose_y_mm = 100.0 * player;
  m.pose_covariance = {100, 0, 0, 0, 100, 0, 0, 0, 0.01};
  m.keyframe = 1;
  m.entropy = 0.7;
  m.ball_count = 1;
  m.ball[0] = {static_cast<std::uint8_t>(net::MeasurementKind::ball), 0, 1500, 0.2, {900, 0, 0.001}};
  return m;
}

inline std::vector<std::string> net_command(const test::ScopedNamespace& ns, int team, int player, int domain,
                                            std::vector<std::string> extra) {
  std::vector<std::string> argv{test::program("slat-net"), "--ns", ns.name(), "--team", std::to_string(team),
                                "--player", std::to_string(player), "--config-dir",
                                std::string(SLAT_SOURCE_DIR) + "/config", "--domain-id", std::to_string(domain),
                                "--log-level", "warn"};
  if (std::find(extra.begin(), extra.end(), "--gc-port") == extra.end()) extra.insert(extra.end(), {"--gc-port", "0"});
  argv.insert(argv.end(), extra.begin(), extra.end());
  return argv;
}

inline std::vector<std::string> with_prefix(std::vector<std::string> prefix, std::vector<std::string> argv) {
  prefix.insert(prefix.end(), argv.begin(), argv.end());
  return prefix;
}

/// A UDP port no one is bound to now (bound once without SO_REUSEADDR).
inline int free_udp_port() {
  const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_ANY);
  ::bind(fd, reinterpret_cast<const sockaddr*>(&a), sizeof a);
  socklen_t len = sizeof a;
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len);
  ::close(fd);
  return ntohs(a.sin_port);
}

/// slat-net options for the compact transport on this host: broadcast on
/// loopback, on a port of this test's own.
inline std::vector<std::string> spl_options(int team) {
  return {"--transport", "spl", "--spl-address", "127.255.255.255", "--spl-port-base",
          std::to_string(free_udp_port() - team)};
}

/// One robot: its perception board (written by the test) and its slat-net.
/// `prefix` goes before the command (e.g. ip netns exec NAME).
struct Robot {
  Robot(const test::ScopedNamespace& ns, int team, int player, int domain, std::vector<std::string> extra = {},
        std::vector<std::string> prefix = {})
      : perception(ns.board("perception", team, player)),
        net_process(with_prefix(std::move(prefix), net_command(ns, team, player, domain, std::move(extra)))),
        team_board(ns.board("team", team, player)),
        player_number(player) {}

  void send(double x) {
    perception.write<"outgoing">(measurement(player_number, x), core::monotonic_ns());
    perception.board().heartbeat();
  }
  std::optional<net::TeamStatus> status() {
    try {
      const auto s = team_board.read<"teammates">();
      if (!s) return std::nullopt;
      return s->value;
    } catch (const shm::BoardError&) {
      return std::nullopt;
    }
  }

  shm::Writer<PerceptionStandIn> perception;
  test::ChildProcess net_process;
  shm::Reader<net::TeamBoard> team_board;
  int player_number;
};

/// True when robot r has heard every other of players 1..players.
inline bool sees_all(Robot& r, int players) {
  const auto s = r.status();
  if (!s) return false;
  for (int p = 1; p <= players; ++p) {
    if (p != r.player_number && !s->of(p).active) return false;
  }
  return true;
}

}  // namespace slat::net_test
