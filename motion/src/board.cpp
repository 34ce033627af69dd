// The schemas of this module's board entries, compiled once (schema.hpp).
#include "slat/motion/board.hpp"
#include "slat/motion/request.hpp"

SLAT_SHM_SCHEMA_HERE(slat::motion::MotionState);
SLAT_SHM_SCHEMA_HERE(slat::motion::MotionHistory);
SLAT_SHM_SCHEMA_HERE(slat::motion::MotionJoints);
SLAT_SHM_SCHEMA_HERE(slat::motion::MotionStatus);
SLAT_SHM_SCHEMA_HERE(slat::motion::MotionRequest);

namespace slat::motion {

shm::BoardLayout board_layout() {
  shm::BoardLayout layout{std::string(kBoard)};
  layout.latest<MotionState>("state")
      .latest<MotionHistory>("history")
      .latest<MotionJoints>("joints")
      .latest<MotionStatus>("status");
  return runtime::with_runtime_entries(std::move(layout));
}

}  // namespace slat::motion
