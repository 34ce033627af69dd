#include "slat/shm/camera_image.hpp"

SLAT_SHM_SCHEMA_HERE(slat::shm::CameraImage);

namespace slat::shm {

BoardLayout camera_board_layout() {
  BoardLayout layout{std::string(kCameraBoard)};
  layout.ring<CameraImage>("upper", CameraImage::kRingSlots)
      .ring<CameraImage>("lower", CameraImage::kRingSlots);
  return layout;
}

}  // namespace slat::shm
