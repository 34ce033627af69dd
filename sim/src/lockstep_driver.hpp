#pragma once
// Lockstep (runtime/clock.hpp): the sim publishes each phase of a tick on its
// clock board and waits until every process of that phase has acknowledged
// its step on its own board, so a run is deterministic for a seed however
// fast or slow the machine is.
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "slat/runtime/board.hpp"
#include "slat/shm/board_spec.hpp"

namespace slat::sim {

/// The lockstep phases a robot process steps in (slat-net sends, then delivers).
std::vector<runtime::Phase> phases_of(const std::string& kind);
/// The board each robot process writes (net's is the team board).
std::string board_of(const std::string& process);

class LockstepDriver {
 public:
  /// keep_alive runs while the driver waits (the sim's own heartbeat);
  /// stop_requested ends a wait early.
  LockstepDriver(double ack_timeout_s, std::function<void()> keep_alive, std::function<bool()> stop_requested);

  /// Expects `process` (motion, perception, behavior, net) of a robot to ack
  /// every one of its phases on its board `board`.
  void expect(const std::string& process, const shm::BoardName& board);
  /// Waits for every expected board to appear.
  void open_boards();
  /// True when some process steps in this phase.
  bool anyone_in(runtime::Phase phase) const;
  /// Waits until every process of this phase acknowledged (tick, phase).
  void wait_for_acks(std::uint64_t tick, runtime::Phase phase);

 private:
  struct Wait {
    runtime::Phase phase;
    shm::BoardName name;
    std::unique_ptr<shm::Reader<runtime::ProcessPart>> board;
  };
  void wait_for(Wait& w, std::uint64_t tick);

  double ack_timeout_s_;
  std::function<void()> keep_alive_;
  std::function<bool()> stop_requested_;
  std::vector<Wait> waits_;
};

}  // namespace slat::sim
