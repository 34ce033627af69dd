#pragma once
// A camera frame as the NAO delivers it (YUV422, YUYV byte order), on a
// robot's `camera` board: written by the simulator, or by the V4L2 source on
// a robot. Each camera is a ring entry ("upper", "lower") that readers use in
// place.
#include <array>
#include <cstdint>
#include <span>
#include <string_view>
#include <tuple>

#include "slat/core/pose3d.hpp"
#include "slat/shm/board_spec.hpp"
#include "slat/shm/core_types.hpp"

namespace slat::shm {

struct CameraImage {
  static constexpr std::uint32_t kMaxWidth = 1280;
  static constexpr std::uint32_t kMaxHeight = 960;
  static constexpr std::uint32_t kRingSlots = 4;

  std::int64_t stamp_ns = 0;  // exposure time
  std::uint64_t frame_number = 0;
  std::uint8_t camera = 0;  // core::CameraId: 0 upper, 1 lower
  std::uint16_t width = 0;
  std::uint16_t height = 0;
  double fx = 0, fy = 0, cx = 0, cy = 0;  // intrinsics used
  /// The camera pose used for this frame (a source that knows it: the sim's
  /// rendering pose; perception computes its own from the motion board).
  core::Pose3D<core::RobotFrame, core::CameraFrame> extrinsics;
  std::array<std::uint8_t, kMaxWidth * kMaxHeight * 2> yuyv;

  std::size_t byte_count() const { return std::size_t{width} * height * 2; }
  std::span<std::uint8_t> pixels() { return {yuyv.data(), byte_count()}; }
  std::span<const std::uint8_t> pixels() const { return {yuyv.data(), byte_count()}; }

  SLAT_REPRESENTATION(CameraImage, 1, stamp_ns, frame_number, camera, width, height, fx, fy, cx, cy,
                      extrinsics, yuyv)
};

/// The camera board: the upper and the lower camera's rings.
using CameraBoard = BoardSpec<"camera", Ring<"upper", CameraImage, CameraImage::kRingSlots>,
                              Ring<"lower", CameraImage, CameraImage::kRingSlots>>;

}  // namespace slat::shm

SLAT_SHM_SCHEMA_ELSEWHERE(slat::shm::CameraImage);
