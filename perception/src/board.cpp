// The schemas of this module's board entries, compiled once (schema.hpp).
#include "slat/perception/board.hpp"
#include "slat/perception/representations.hpp"
#include "slat/perception/world_model.hpp"

SLAT_SHM_SCHEMA_HERE(slat::perception::FrameInfo);
SLAT_SHM_SCHEMA_HERE(slat::perception::KeyframeStatus);
SLAT_SHM_SCHEMA_HERE(slat::perception::StageTiming);
SLAT_SHM_SCHEMA_HERE(slat::perception::CameraMatrix);
SLAT_SHM_SCHEMA_HERE(slat::perception::FieldBoundary);
SLAT_SHM_SCHEMA_HERE(slat::perception::LineCandidates);
SLAT_SHM_SCHEMA_HERE(slat::perception::MovingObjectCandidates);
SLAT_SHM_SCHEMA_HERE(slat::perception::Detections);
SLAT_SHM_SCHEMA_HERE(slat::perception::WorldModel);

namespace slat::perception {

shm::BoardLayout board_layout() {
  shm::BoardLayout layout{std::string(kBoard)};
  layout.latest<FrameInfo>("frame")
      .latest<CameraMatrix>("camera_matrix")
      .latest<FieldBoundary>("boundary")
      .latest<LineCandidates>("lines")
      .latest<MovingObjectCandidates>("moving")
      .latest<KeyframeStatus>("keyframe")
      .latest<Detections>("detections")
      .latest<WorldModel>("world")
      .latest<StageTiming>("timing")
      .latest<net::TeamMeasurement>(std::string(net::kOutgoingEntry));
  return runtime::with_runtime_entries(std::move(layout));
}

}  // namespace slat::perception
