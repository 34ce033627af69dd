#include "slat/net/spl_transport.hpp"

#include <poll.h>

#include "slat/core/time.hpp"

namespace slat::net {

SplTransport::SplTransport(SplSettings settings)
    : settings_(std::move(settings)),
      socket_(settings_.bind_address, settings_.port_base + settings_.team),
      destination_(make_address(settings_.address, settings_.port_base + settings_.team)) {
  if (!settings_.clock) settings_.clock = [] { return core::monotonic_ns(); };
}

bool SplTransport::send(const TeamMeasurement& m) {
  const auto packet = encode_compact(m);
  if (!packet) return false;
  last_bytes_ = packet->size;
  last_dropped_ = packet->dropped();
  return socket_.send_to(packet->data(), destination_);
}

void SplTransport::receive(std::vector<Incoming>& out) {
  // One byte more than a legal message: a longer datagram is seen as too long.
  std::array<std::byte, kCompactMaxBytes + 1> buffer{};
  while (const auto n = socket_.receive(buffer)) {
    Incoming item;
    item.received.receive_ns = core::monotonic_ns();
    const std::size_t size = std::min(*n, buffer.size());
    auto& m = item.received.message;
    item.malformed = decode_compact(std::span(buffer.data(), size), settings_.clock(), m) != CompactDecode::ok;
    if (!item.malformed && m.team == settings_.team) {
      auto& last = last_sequence_[static_cast<std::size_t>(m.player)];
      m.sequence = unwrap_sequence(static_cast<std::uint16_t>(m.sequence), last);
      last = m.sequence;
    }
    out.push_back(item);
  }
}

bool SplTransport::wait(std::int64_t timeout_ns) {
  pollfd p{socket_.fd(), POLLIN, 0};
  const auto ms = static_cast<int>((timeout_ns + core::kNanosPerMilli - 1) / core::kNanosPerMilli);
  return ::poll(&p, 1, ms) > 0;
}

}  // namespace slat::net
