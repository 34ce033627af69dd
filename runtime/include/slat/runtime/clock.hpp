#pragma once
// The simulator's clock, on its board <ns>.0.0.clock, and the acknowledgement
// each process writes on its own board.
//
// Lockstep: every tick of the world runs in phases, in the order data flows
// through a robot. The sim publishes (tick, phase); every process of that
// phase steps once and acknowledges; only then the sim publishes the next
// phase. So each process reads exactly what earlier phases of this tick and
// earlier ticks wrote, never a value racing with it, and a run is
// deterministic for a seed however fast or slow the machine is. (slat-net
// reads its teammates' team boards in team_delivery while they write them;
// it reads only what they wrote in the net phase before, see
// net/lockstep_delivery.hpp.)
#include <cstdint>
#include <string_view>
#include <tuple>

#include "slat/shm/board.hpp"

namespace slat::runtime {


/// The order in which a tick runs. The sim's own phase (world) comes first.
/// slat-net steps twice: it sends in `net`, and in `team_delivery` it takes
/// every message its teammates sent in `net` (it waits for them), so what a
/// robot hears does not depend on how fast DDS delivered.
enum class Phase : std::uint32_t { world = 0, motion = 1, perception = 2, behavior = 3, net = 4, team_delivery = 5 };
inline constexpr std::uint32_t kPhaseCount = 6;

struct SimClock {
  std::int64_t sim_time_ns = 0;  // time of this tick (lockstep: from 0; real time: monotonic)
  std::uint64_t tick = 0;
  std::uint32_t phase = 0;       // Phase
  std::uint8_t lockstep = 0;     // 1: processes step on this clock; 0: they keep their own time
  std::uint8_t running = 1;      // 0: the run ended, processes stop
  double tick_period_s = 0.01;

  SLAT_REPRESENTATION(SimClock, 1, sim_time_ns, tick, phase, lockstep, running, tick_period_s)
};

/// "I have done my step of (tick, phase)", on the process's own board.
struct StepAck {
  std::uint64_t tick = 0;
  std::uint32_t phase = 0;
  std::int64_t sim_time_ns = 0;

  SLAT_REPRESENTATION(StepAck, 1, tick, phase, sim_time_ns)
};

}  // namespace slat::runtime

SLAT_SHM_SCHEMA_ELSEWHERE(slat::runtime::SimClock);
SLAT_SHM_SCHEMA_ELSEWHERE(slat::runtime::StepAck);
