#include "outputs.hpp"

namespace slat::perception {

void write_frame(shm::Writer<Board>& board, const FrameResult& r) {
  const auto stamp = r.info.stamp_ns;
  const auto& pre = *r.preprocessed;
  board.write<"camera_matrix">(pre.camera_matrix, stamp);
  board.write<"boundary">(pre.boundary, stamp);
  board.write<"lines">(pre.lines, stamp);
  board.write<"moving">(pre.objects, stamp);
  board.write<"keyframe">(r.gate, stamp);
  board.write<"world">(*r.world, stamp);
  if (r.detections) board.write<"detections">(*r.detections, stamp);
  if (r.message) board.write<"outgoing">(*r.message, stamp);
  board.write<"timing">(r.timing, stamp);
  board.write<"frame">(r.info, stamp);  // last: readers take it as "this frame is complete"
}

}  // namespace slat::perception
