// The schemas of this module's board entries, compiled once (schema.hpp).
#include "slat/sim/truth_board.hpp"

SLAT_SHM_SCHEMA_HERE(slat::sim::WorldTruth);

namespace slat::sim {

shm::BoardLayout truth_board_layout() {
  shm::BoardLayout layout{std::string(kTruthBoard)};
  layout.latest<WorldTruth>("world");
  return layout;
}

}  // namespace slat::sim
