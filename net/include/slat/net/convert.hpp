#pragma once
// TeamMeasurement (the board's fixed-size form) to and from the IDL type.
// The wire form uses floats and the upper triangle of the pose covariance.
#include "TeamMessage.h"
#include "slat/net/team_measurement.hpp"

namespace slat::net {

idl::TeamMessage to_idl(const TeamMeasurement& m);
/// False (and `out` unspecified) when a list is longer than the board's bound
/// or team/player do not fit.
bool from_idl(const idl::TeamMessage& msg, TeamMeasurement& out);

/// CDR size of the largest possible message, encapsulation included.
std::size_t max_serialized_size();
/// CDR size of this message as it goes on the wire.
std::size_t serialized_size(const TeamMeasurement& m);

}  // namespace slat::net
