// The schemas of this module's board entries, compiled once (schema.hpp).
#include "slat/motion/board.hpp"

SLAT_SHM_SCHEMA_HERE(slat::motion::MotionState);
SLAT_SHM_SCHEMA_HERE(slat::motion::MotionHistory);
SLAT_SHM_SCHEMA_HERE(slat::motion::MotionJoints);
SLAT_SHM_SCHEMA_HERE(slat::motion::MotionStatus);
SLAT_SHM_SCHEMA_HERE(slat::motion::MotionRequest);

