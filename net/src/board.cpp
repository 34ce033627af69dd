// The schemas of this module's board entries, compiled once (schema.hpp).
#include "slat/net/board.hpp"
#include "slat/net/team_measurement.hpp"

SLAT_SHM_SCHEMA_HERE(slat::net::TeamStatus);
SLAT_SHM_SCHEMA_HERE(slat::net::GameControllerState);
SLAT_SHM_SCHEMA_HERE(slat::net::TeamMeasurement);
