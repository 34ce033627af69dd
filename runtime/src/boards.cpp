#include "slat/runtime/clock.hpp"
#include "slat/runtime/process_stats.hpp"

SLAT_SHM_SCHEMA_HERE(slat::runtime::ProcessStats);
SLAT_SHM_SCHEMA_HERE(slat::runtime::SimClock);
SLAT_SHM_SCHEMA_HERE(slat::runtime::StepAck);
