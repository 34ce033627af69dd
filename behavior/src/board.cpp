// The schemas of this module's board entries, compiled once (schema.hpp).
#include "slat/behavior/board.hpp"

SLAT_SHM_SCHEMA_HERE(slat::behavior::BehaviorStatus);

namespace slat::behavior {

shm::BoardLayout board_layout() {
  shm::BoardLayout layout{std::string(kBoard)};
  layout.latest<motion::MotionRequest>("request").latest<BehaviorStatus>("status");
  return runtime::with_runtime_entries(std::move(layout));
}

}  // namespace slat::behavior
