#include <thread>

#include "slat/motion/lola_board.hpp"

SLAT_SHM_SCHEMA_HERE(slat::motion::lola::Sensors);
SLAT_SHM_SCHEMA_HERE(slat::motion::lola::LolaBridgeStatus);

namespace slat::motion::lola {

BoardLink::BoardLink(shm::BoardName bridge_board) : board_(std::move(bridge_board)) {}

std::optional<Sensors> BoardLink::wait_for_sensors(core::Nanoseconds timeout) {
  if (!board_.open()) {
    std::this_thread::sleep_for(std::chrono::nanoseconds(std::min<core::Nanoseconds>(timeout, 10'000'000)));
    return std::nullopt;
  }
  const auto& sensors = board_.entry<"sensors">();
  if (!sensors.wait_newer(taken_, timeout)) return std::nullopt;
  const auto s = sensors.read();
  if (!s || s->info.version <= taken_) return std::nullopt;
  taken_ = s->info.version;
  return s->value;
}

BridgeStats BoardLink::stats() const {
  BridgeStats out;
  const auto s = board_.read<"status">();
  if (!s || !board_.board()->writer_status().alive) return out;  // a dead bridge is no connection
  out.connected = s->value.connected != 0;
  out.packets = s->value.packets;
  out.malformed = s->value.malformed;
  out.last_packet_ns = s->value.last_packet_ns;
  out.safe_sit = s->value.safe_sit != 0;
  out.safe_sits = s->value.safe_sits;
  return out;
}

}  // namespace slat::motion::lola
