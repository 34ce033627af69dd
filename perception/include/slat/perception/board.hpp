#pragma once
// The perception board, <ns>.<team>.<player>.perception, written by
// slat-perception once per processed frame:
//   frame          - FrameInfo: which frame, from which camera, and the gate's decision
//   camera_matrix  - CameraMatrix at the frame's time
//   boundary, lines, moving - image preprocessing (the keyframe gate's inputs)
//   detections     - object detection (keyframes only)
//   timing         - StageTiming: the cost of each stage on this frame
//   outgoing       - net::TeamMeasurement: a new version per keyframe, for slat-net
#include <cstdint>
#include <string_view>
#include <tuple>

#include "slat/net/team_measurement.hpp"
#include "slat/perception/representations.hpp"
#include "slat/runtime/process_stats.hpp"
#include "slat/shm/board.hpp"

namespace slat::perception {

inline constexpr std::string_view kBoard = "perception";

struct FrameInfo {
  static constexpr std::string_view kTypeName = "FrameInfo";
  static constexpr std::uint32_t kSchemaVersion = 1;
  std::int64_t stamp_ns = 0;       // the frame's exposure time
  std::uint64_t frame_number = 0;  // as the source numbered it
  std::uint64_t processed = 0;     // frames processed by this process
  std::uint8_t camera = 0;         // core::CameraId
  std::uint16_t width = 0;
  std::uint16_t height = 0;
  std::uint8_t camera_valid = 0;   // 0: no motion data for the frame's time
  std::uint8_t keyframe = 0;       // the gate passed it (every frame until the gate lands)
  std::uint64_t keyframes = 0;     // so far
  std::uint64_t dropped = 0;       // frames the source had that were overtaken or bad
  static constexpr auto fields() {
    using S = FrameInfo;
    return std::tuple{shm::field("stamp_ns", &S::stamp_ns),
                      shm::field("frame_number", &S::frame_number),
                      shm::field("processed", &S::processed),
                      shm::field("camera", &S::camera),
                      shm::field("width", &S::width),
                      shm::field("height", &S::height),
                      shm::field("camera_valid", &S::camera_valid),
                      shm::field("keyframe", &S::keyframe),
                      shm::field("keyframes", &S::keyframes),
                      shm::field("dropped", &S::dropped)};
  }
};

struct StageTiming {
  static constexpr std::string_view kTypeName = "StageTiming";
  static constexpr std::uint32_t kSchemaVersion = 1;
  float camera_ms = 0;
  float preprocessing_ms = 0;
  float gate_ms = 0;
  float detection_ms = 0;
  float total_ms = 0;
  static constexpr auto fields() {
    using S = StageTiming;
    return std::tuple{shm::field("camera_ms", &S::camera_ms),
                      shm::field("preprocessing_ms", &S::preprocessing_ms),
                      shm::field("gate_ms", &S::gate_ms),
                      shm::field("detection_ms", &S::detection_ms),
                      shm::field("total_ms", &S::total_ms)};
  }
};

inline shm::BoardLayout board_layout() {
  shm::BoardLayout layout{std::string(kBoard)};
  layout.latest<FrameInfo>("frame")
      .latest<CameraMatrix>("camera_matrix")
      .latest<FieldBoundary>("boundary")
      .latest<LineCandidates>("lines")
      .latest<MovingObjectCandidates>("moving")
      .latest<Detections>("detections")
      .latest<StageTiming>("timing")
      .latest<net::TeamMeasurement>(std::string(net::kOutgoingEntry));
  return runtime::with_runtime_entries(std::move(layout));
}

}  // namespace slat::perception
