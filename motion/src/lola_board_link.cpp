#include <thread>

#include "slat/motion/lola_board.hpp"

SLAT_SHM_SCHEMA_HERE(slat::motion::lola::Sensors);
SLAT_SHM_SCHEMA_HERE(slat::motion::lola::LolaBridgeStatus);

namespace slat::motion::lola {

shm::BoardLayout bridge_board_layout() {
  shm::BoardLayout layout{std::string(kBridgeBoard)};
  layout.latest<Sensors>("sensors").latest<LolaBridgeStatus>("status");
  return runtime::with_runtime_entries(std::move(layout));
}

BoardLink::BoardLink(shm::BoardName bridge_board) : name_(std::move(bridge_board)) {}

bool BoardLink::open() {
  if (board_) return true;
  board_ = shm::BoardReader::try_open(name_, bridge_board_layout());
  if (!board_) return false;  // the bridge is not (yet) running
  sensors_ = board_->latest<Sensors>("sensors");
  status_ = board_->latest<LolaBridgeStatus>("status");
  return true;
}

std::optional<Sensors> BoardLink::wait_for_sensors(core::Nanoseconds timeout) {
  if (!open()) {
    std::this_thread::sleep_for(std::chrono::nanoseconds(std::min<core::Nanoseconds>(timeout, 10'000'000)));
    return std::nullopt;
  }
  if (!sensors_.wait_newer(taken_, timeout)) return std::nullopt;
  const auto s = sensors_.read();
  if (!s || s->info.version <= taken_) return std::nullopt;
  taken_ = s->info.version;
  return s->value;
}

BridgeStats BoardLink::stats() const {
  BridgeStats out;
  if (!board_) return out;
  const auto s = status_.read();
  if (!s || !board_->writer_status().alive) return out;  // a dead bridge is no connection
  out.connected = s->value.connected != 0;
  out.packets = s->value.packets;
  out.malformed = s->value.malformed;
  out.last_packet_ns = s->value.last_packet_ns;
  out.safe_sit = s->value.safe_sit != 0;
  out.safe_sits = s->value.safe_sits;
  return out;
}

}  // namespace slat::motion::lola
