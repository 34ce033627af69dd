#include "slat/runtime/clock.hpp"
#include "slat/runtime/process_stats.hpp"

SLAT_SHM_SCHEMA_HERE(slat::runtime::ProcessStats);
SLAT_SHM_SCHEMA_HERE(slat::runtime::SimClock);
SLAT_SHM_SCHEMA_HERE(slat::runtime::StepAck);

namespace slat::runtime {

shm::BoardLayout with_runtime_entries(shm::BoardLayout layout) {
  layout.latest<ProcessStats>(std::string(kProcessStatsEntry));
  layout.latest<StepAck>(std::string(kStepEntry));
  return layout;
}

shm::BoardLayout clock_layout() {
  shm::BoardLayout layout{std::string(kClockBoard)};
  layout.latest<SimClock>(std::string(kClockEntry));
  return with_runtime_entries(std::move(layout));
}

}  // namespace slat::runtime
