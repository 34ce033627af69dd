#pragma once
// What every process publishes about itself on its own board, in the entry
// named kProcessStatsEntry: who it is, that it is alive, how its loop keeps time.
#include <cstdint>
#include <string_view>
#include <tuple>

#include "slat/runtime/clock.hpp"
#include "slat/shm/board.hpp"
#include "slat/shm/schema.hpp"

namespace slat::runtime {

inline constexpr std::string_view kProcessStatsEntry = "process";

struct ProcessStats {
  static constexpr std::string_view kTypeName = "ProcessStats";
  static constexpr std::uint32_t kSchemaVersion = 1;

  char process[32]{};          // e.g. "slat-motion"
  std::int32_t pid = 0;
  std::int64_t started_ns = 0;  // monotonic
  double target_rate_hz = 0;    // 0: driven by its input, not a fixed rate
  std::uint64_t cycles = 0;
  double cycle_mean_ms = 0;     // time spent in the cycle's work, mean since start
  double cycle_max_ms = 0;      // and its maximum over the last second
  double period_mean_ms = 0;    // time from one cycle's start to the next
  std::uint64_t overruns = 0;   // cycles whose work outlasted the period
  std::uint64_t errors = 0;     // cycles that threw (logged and counted, loop goes on)

  static constexpr auto fields() {
    using S = ProcessStats;
    return std::tuple{shm::field("process", &S::process),
                      shm::field("pid", &S::pid),
                      shm::field("started_ns", &S::started_ns),
                      shm::field("target_rate_hz", &S::target_rate_hz),
                      shm::field("cycles", &S::cycles),
                      shm::field("cycle_mean_ms", &S::cycle_mean_ms),
                      shm::field("cycle_max_ms", &S::cycle_max_ms),
                      shm::field("period_mean_ms", &S::period_mean_ms),
                      shm::field("overruns", &S::overruns),
                      shm::field("errors", &S::errors)};
  }
};

/// Adds the entries every process keeps on its own board (process stats,
/// lockstep acknowledgement). Each board's layout function calls it, so that
/// writer and readers agree on the whole layout.
shm::BoardLayout with_runtime_entries(shm::BoardLayout layout);

/// The sim's own board: its clock, and its process entries.
shm::BoardLayout clock_layout();

}  // namespace slat::runtime

SLAT_SHM_SCHEMA_ELSEWHERE(slat::runtime::ProcessStats);
