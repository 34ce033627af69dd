#pragma once
// The keyframe gate's decision as the perception board shows it: every
// intermediate value of thesis eq. 3.1 and 4.2-4.9, so that the decision can
// be checked from outside (slat-inspect, slat-keyframe replay).
#include <cstdint>

#include "slat/perception/board.hpp"
#include "slat/perception/keyframe/gate.hpp"

namespace slat::perception {

/// `frame` is what the gate saw; `keyframe_number` the reference it scored against.
KeyframeStatus keyframe_status(const keyframe::GateScore& score, const keyframe::GateFrame& frame,
                               std::uint64_t frame_number, std::uint64_t keyframe_number);

}  // namespace slat::perception
