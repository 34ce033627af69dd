#include "slat/shm/camera_image.hpp"

SLAT_SHM_SCHEMA_HERE(slat::shm::CameraImage);
