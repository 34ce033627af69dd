#pragma once
// What slat-perception writes: one frame's results to the perception board,
// in an order readers can rely on (the frame entry last: "this frame is
// complete"; the team message only on keyframes).
#include "pipeline.hpp"
#include "slat/perception/board.hpp"
#include "slat/shm/board_spec.hpp"

namespace slat::perception {

void write_frame(shm::Writer<Board>& board, const FrameResult& frame);

}  // namespace slat::perception
