// The schemas of this module's board entries, compiled once (schema.hpp).
#include "slat/behavior/board.hpp"

SLAT_SHM_SCHEMA_HERE(slat::behavior::BehaviorStatus);
