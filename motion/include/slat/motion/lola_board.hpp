#pragma once
// The LoLA bridge's board, <ns>.<team>.<player>.lola, written by
// slat-lola-bridge on a NAO:
//   sensors - lola::Sensors: the newest sensor packet, stamped on arrival
//   status  - LolaBridgeStatus: the connection, packets, refusals, safe sit
// The bridge answers LoLA with motion's joint targets from the motion
// board's "joints" entry; when they stop coming (motion hangs or died) it
// sits the robot down and goes limp.
#include <cstdint>
#include <memory>
#include <optional>
#include <string_view>
#include <tuple>

#include "slat/motion/lola.hpp"
#include "slat/motion/lola_bridge.hpp"
#include "slat/runtime/board.hpp"

namespace slat::motion::lola {

struct LolaBridgeStatus {
  std::uint8_t connected = 0;
  std::uint64_t packets = 0;
  std::uint64_t malformed = 0;
  std::int64_t last_packet_ns = 0;
  std::uint8_t safe_sit = 0;     // motion's targets stopped: the bridge sits the robot down
  std::uint64_t safe_sits = 0;
  std::uint64_t targets_taken = 0;  // new joint targets from the motion board
  SLAT_REPRESENTATION(LolaBridgeStatus, 1, connected, packets, malformed, last_packet_ns, safe_sit, safe_sits,
                      targets_taken)
};

/// The bridge's board (entries above), for slat-lola-bridge and slat-motion.
using BridgeBoard =
    runtime::ProcessBoard<"lola", shm::Latest<"sensors", Sensors>, shm::Latest<"status", LolaBridgeStatus>>;

/// Motion's side of slat-lola-bridge: sensors from its board; the targets go
/// out on the motion board's "joints" entry, which the bridge reads.
class BoardLink final : public Link {
 public:
  explicit BoardLink(shm::BoardName bridge_board);
  std::optional<Sensors> wait_for_sensors(core::Nanoseconds timeout) override;
  void set_targets(const JointArray&, const JointArray&) override {}
  BridgeStats stats() const override;

 private:
  mutable shm::Reader<BridgeBoard> board_;
  std::uint64_t taken_ = 0;  // version of the last sensors handed out
};

}  // namespace slat::motion::lola

SLAT_SHM_SCHEMA_ELSEWHERE(slat::motion::lola::LolaBridgeStatus);
