// The schemas of this module's board entries, compiled once (schema.hpp).
#include "slat/sim/truth_board.hpp"

SLAT_SHM_SCHEMA_HERE(slat::sim::WorldTruth);
