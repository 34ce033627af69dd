#pragma once
// The boards processes write: each holds its own entries and the ones every
// process keeps (its statistics, its lockstep acknowledgement), declared once:
//
//   using Board = runtime::ProcessBoard<"behavior",
//       shm::Latest<"request", motion::MotionRequest>,
//       shm::Latest<"status", BehaviorStatus>>;
#include "slat/runtime/clock.hpp"
#include "slat/runtime/process_stats.hpp"
#include "slat/shm/board_spec.hpp"

namespace slat::runtime {


/// The process's statistics and its lockstep acknowledgement.
using ProcessEntry = shm::Latest<"process", ProcessStats>;
using StepEntry = shm::Latest<"step", StepAck>;

template <shm::Name Kind, class... Entries>
using ProcessBoard = shm::BoardSpec<Kind, Entries..., ProcessEntry, StepEntry>;

/// What every process board holds, for readers of any process's board
/// whatever its kind (the sim's lockstep waits for each step so).
using ProcessPart = shm::BoardPart<"process", ProcessEntry, StepEntry>;

/// The sim's own board: its clock, and its process entries.
using ClockBoard = ProcessBoard<"clock", shm::Latest<"clock", SimClock>>;

}  // namespace slat::runtime
