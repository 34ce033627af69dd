#pragma once
// Team messages in the SPL-legal compact form (compact.hpp): one UDP
// datagram of at most 128 bytes per message, broadcast to port
// port_base + team. Every robot of the team binds that port (SO_REUSEADDR,
// so several robots on one host all receive a broadcast) and hears its own
// messages too (counted as echoes, as with DDS).
#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include "slat/net/compact.hpp"
#include "slat/net/transport.hpp"
#include "slat/net/udp.hpp"

namespace slat::net {

struct SplSettings {
  int team = 1;
  int port_base = 10000;
  /// Where messages go: the broadcast address of the team's network
  /// (255.255.255.255 at an event; 127.255.255.255 reaches every robot on one host).
  std::string address = "255.255.255.255";
  std::string bind_address = "0.0.0.0";
  /// The clock stamps are rebuilt against (the team's clock base: monotonic
  /// on one host, the simulation's clock in lockstep).
  std::function<std::int64_t()> clock;
};

class SplTransport final : public TeamTransport {
 public:
  explicit SplTransport(SplSettings settings);

  bool send(const TeamMeasurement& m) override;
  void receive(std::vector<Incoming>& out) override;
  bool wait(std::int64_t timeout_ns) override;
  std::size_t last_message_bytes() const override { return last_bytes_; }
  std::uint32_t last_measurements_dropped() const override { return last_dropped_; }
  int port() const { return socket_.port(); }

 private:
  SplSettings settings_;
  UdpSocket socket_;
  sockaddr_in destination_{};
  /// The last full sequence number heard from each player of the own team.
  std::array<std::optional<std::uint32_t>, 8> last_sequence_{};
  std::size_t last_bytes_ = 0;
  std::uint32_t last_dropped_ = 0;
};

}  // namespace slat::net
