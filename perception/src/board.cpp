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
