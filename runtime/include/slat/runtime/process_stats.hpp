#pragma once
// What every process publishes about itself on its own board, in the entry
// "process" (runtime/board.hpp): who it is, that it is alive, how its loop keeps time.
#include <cstdint>
#include <string_view>
#include <tuple>

#include "slat/runtime/clock.hpp"
#include "slat/shm/board.hpp"
#include "slat/shm/schema.hpp"

namespace slat::runtime {

struct ProcessStats {
  shm::Text<32> process;       // e.g. "slat-motion"
  std::int32_t pid = 0;
  std::int64_t started_ns = 0;  // monotonic
  double target_rate_hz = 0;    // 0: driven by its input, not a fixed rate
  std::uint64_t cycles = 0;
  double cycle_mean_ms = 0;     // time spent in the cycle's work, mean since start
  double cycle_max_ms = 0;      // and its maximum over the last second
  double period_mean_ms = 0;    // time from one cycle's start to the next
  std::uint64_t overruns = 0;   // cycles whose work outlasted the period
  std::uint64_t errors = 0;     // cycles that threw (logged and counted, loop goes on)

  SLAT_REPRESENTATION(ProcessStats, 1, process, pid, started_ns, target_rate_hz, cycles, cycle_mean_ms,
                      cycle_max_ms, period_mean_ms, overruns, errors)
};

}  // namespace slat::runtime

SLAT_SHM_SCHEMA_ELSEWHERE(slat::runtime::ProcessStats);
