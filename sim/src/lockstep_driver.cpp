#include "lockstep_driver.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <stdexcept>

#include "slat/net/board.hpp"

namespace slat::sim {

std::vector<runtime::Phase> phases_of(const std::string& kind) {
  if (kind == "motion") return {runtime::Phase::motion};
  if (kind == "perception") return {runtime::Phase::perception};
  if (kind == "behavior") return {runtime::Phase::behavior};
  if (kind == "net") return {runtime::Phase::net, runtime::Phase::team_delivery};
  throw std::invalid_argument("--expect: unknown process kind '" + kind + "'");
}

std::string board_of(const std::string& process) {
  return process == "net" ? std::string(net::TeamBoard::kind) : process;
}

LockstepDriver::LockstepDriver(double ack_timeout_s, std::function<void()> keep_alive,
                               std::function<bool()> stop_requested)
    : ack_timeout_s_(ack_timeout_s), keep_alive_(std::move(keep_alive)), stop_requested_(std::move(stop_requested)) {}

void LockstepDriver::expect(const std::string& process, const shm::BoardName& board) {
  for (const auto phase : phases_of(process)) waits_.push_back(Wait{phase, board, nullptr});
}

void LockstepDriver::open_boards() {
  for (auto& w : waits_) {
    w.board = std::make_unique<shm::Reader<runtime::ProcessPart>>(w.name);
    if (!w.board->wait_open(core::from_seconds(ack_timeout_s_))) {
      throw std::runtime_error("lockstep: " + w.name.segment() + " did not appear");
    }
  }
}

bool LockstepDriver::anyone_in(runtime::Phase phase) const {
  return std::any_of(waits_.begin(), waits_.end(), [&](const Wait& w) { return w.phase == phase; });
}

void LockstepDriver::wait_for_acks(std::uint64_t tick, runtime::Phase phase) {
  for (auto& w : waits_) {
    if (w.phase == phase) wait_for(w, tick);
  }
}

void LockstepDriver::wait_for(Wait& w, std::uint64_t tick) {
  const auto start = core::monotonic_ns();
  bool warned = false;
  while (!stop_requested_()) {
    const auto ack = w.board->read<"step">();
    if (ack && ack->value.tick == tick && ack->value.phase == static_cast<std::uint32_t>(w.phase)) break;
    w.board->entry<"step">().wait_newer(ack ? ack->info.version : 0, 100 * core::kNanosPerMilli);
    const double waited = core::to_seconds(core::monotonic_ns() - start);
    if (!warned && waited > 5) {
      spdlog::warn("lockstep: waiting for {} at tick {}", w.name.segment(), tick);
      warned = true;
    }
    if (waited > ack_timeout_s_) {
      throw std::runtime_error("lockstep: " + w.name.segment() + " did not step within " +
                               std::to_string(ack_timeout_s_) + " s");
    }
    keep_alive_();
  }
}

}  // namespace slat::sim
