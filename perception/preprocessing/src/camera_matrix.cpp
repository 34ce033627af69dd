// The camera model as the board's CameraMatrix.
#include "slat/perception/preprocessing/preprocessing.hpp"

namespace slat::perception::preprocessing {

CameraMatrix camera_matrix(const core::CameraModel& camera) {
  CameraMatrix m;
  const auto& in = camera.intrinsics();
  m.width = static_cast<std::uint16_t>(in.width);
  m.height = static_cast<std::uint16_t>(in.height);
  m.fx = in.fx;
  m.fy = in.fy;
  m.cx = in.cx;
  m.cy = in.cy;
  m.extrinsics = camera.extrinsics();
  if (const auto ends = camera.horizon_endpoints()) {
    m.horizon_v_left = static_cast<float>(ends->first.y());
    m.horizon_v_right = static_cast<float>(ends->second.y());
  } else {
    const float v = camera.is_row_below_horizon(0.0) ? -1e6f : 1e6f;
    m.horizon_v_left = v;
    m.horizon_v_right = v;
  }
  return m;
}

}  // namespace slat::perception::preprocessing
