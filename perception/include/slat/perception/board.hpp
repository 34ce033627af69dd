#pragma once
// The perception board, <ns>.<team>.<player>.perception, written by
// slat-perception once per processed frame:
//   frame          - FrameInfo: which frame, from which camera, and the gate's decision
//   camera_matrix  - CameraMatrix at the frame's time
//   boundary, lines, moving - image preprocessing (the keyframe gate's inputs)
//   keyframe       - KeyframeStatus: the gate's e_t, its terms and its decision
//   detections     - object detection (keyframes only)
//   world          - WorldModel: localization's own pose, teammates, tracks, ball (every frame)
//   timing         - StageTiming: the cost of each stage on this frame
//   outgoing       - net::TeamMeasurement: a new version per keyframe, for slat-net
#include <cstdint>
#include <string_view>
#include <tuple>

#include "slat/net/team_measurement.hpp"
#include "slat/perception/representations.hpp"
#include "slat/perception/world_model.hpp"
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
  std::uint8_t keyframe = 0;       // the keyframe gate passed it (on to detection and the team)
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
  static constexpr std::uint32_t kSchemaVersion = 2;
  float camera_ms = 0;
  float preprocessing_ms = 0;
  float gate_ms = 0;
  float detection_ms = 0;
  float localization_ms = 0;  // prediction, teammates' messages and (keyframes) the update
  float total_ms = 0;
  static constexpr auto fields() {
    using S = StageTiming;
    return std::tuple{shm::field("camera_ms", &S::camera_ms),
                      shm::field("preprocessing_ms", &S::preprocessing_ms),
                      shm::field("gate_ms", &S::gate_ms),
                      shm::field("detection_ms", &S::detection_ms),
                      shm::field("localization_ms", &S::localization_ms),
                      shm::field("total_ms", &S::total_ms)};
  }
};

/// One pairing of the gate's moving-object matching.
struct KeyframeMatch {
  static constexpr std::string_view kTypeName = "KeyframeMatch";
  static constexpr std::uint32_t kSchemaVersion = 1;
  std::uint8_t current = 0;   // index into this frame's moving candidates (with a ground point)
  std::uint8_t keyframe = 0;  // and into the keyframe's
  float similarity = 0;
  static constexpr auto fields() {
    using S = KeyframeMatch;
    return std::tuple{shm::field("current", &S::current), shm::field("keyframe", &S::keyframe),
                      shm::field("similarity", &S::similarity)};
  }
};

/// The keyframe gate on one frame (thesis eq. 3.1, 4.2-4.9): every
/// intermediate value, so the decision can be checked from outside.
struct KeyframeStatus {
  static constexpr std::string_view kTypeName = "KeyframeStatus";
  static constexpr std::uint32_t kSchemaVersion = 2;
  static constexpr std::size_t kMaxCandidates = MovingObjectCandidates::kMax;
  std::uint64_t frame_number = 0;       // the frame scored
  std::uint64_t keyframe_number = 0;    // the reference it was scored against
  std::uint8_t method = 0;              // keyframe::GateMethod: 0 entropy, 1 histogram, 2 orb, 3 fixed_rate
  std::uint8_t keyframe = 0;            // the decision
  float e = 0;                          // e_t (a baseline's own measure for the baselines)
  float threshold = 0;
  float h_mo = 0, h_so = 0, lambda = 0;
  // H_MO: the distribution over X' = {background} + kept candidates.
  float background = 1;
  std::uint8_t candidate_count = 0;     // current candidates with a ground point
  std::uint8_t outcomes = 1;            // |X'|
  std::array<float, kMaxCandidates> probability{};  // per candidate; 0 where merged
  std::array<std::uint8_t, kMaxCandidates> merged{};
  std::uint8_t match_count = 0;
  std::array<KeyframeMatch, kMaxCandidates> matches{};
  // H_SO.
  std::uint8_t icp_valid = 0;           // 0: a side had no line points (icp_error_mm meaningless)
  float icp_error_mm = 0;
  // E's two halves when it is symmetric (else 0): the current frame's
  // points against the keyframe's, and the keyframe's against the current's.
  float icp_current_to_keyframe_mm = 0;
  float icp_keyframe_to_current_mm = 0;
  float similarity_so = 1;
  std::uint16_t icp_iterations = 0;
  std::uint16_t line_points = 0;        // this frame's
  // The robot's motion the gate used.
  float self_vx_mm_s = 0, self_vy_mm_s = 0;
  core::Pose2D<core::OdometryFrame, core::RobotFrame> odometry;  // at the frame's time
  core::OdometryDelta odometry_since_keyframe;
  std::uint32_t frames_since_keyframe = 0;
  static constexpr auto fields() {
    using S = KeyframeStatus;
    return std::tuple{shm::field("frame_number", &S::frame_number),
                      shm::field("keyframe_number", &S::keyframe_number),
                      shm::field("method", &S::method),
                      shm::field("keyframe", &S::keyframe),
                      shm::field("e", &S::e),
                      shm::field("threshold", &S::threshold),
                      shm::field("h_mo", &S::h_mo),
                      shm::field("h_so", &S::h_so),
                      shm::field("lambda", &S::lambda),
                      shm::field("background", &S::background),
                      shm::field("candidate_count", &S::candidate_count),
                      shm::field("outcomes", &S::outcomes),
                      shm::field("probability", &S::probability),
                      shm::field("merged", &S::merged),
                      shm::field("match_count", &S::match_count),
                      shm::field("matches", &S::matches),
                      shm::field("icp_valid", &S::icp_valid),
                      shm::field("icp_error_mm", &S::icp_error_mm),
                      shm::field("icp_current_to_keyframe_mm", &S::icp_current_to_keyframe_mm),
                      shm::field("icp_keyframe_to_current_mm", &S::icp_keyframe_to_current_mm),
                      shm::field("similarity_so", &S::similarity_so),
                      shm::field("icp_iterations", &S::icp_iterations),
                      shm::field("line_points", &S::line_points),
                      shm::field("self_vx_mm_s", &S::self_vx_mm_s),
                      shm::field("self_vy_mm_s", &S::self_vy_mm_s),
                      shm::field("odometry", &S::odometry),
                      shm::field("odometry_since_keyframe", &S::odometry_since_keyframe),
                      shm::field("frames_since_keyframe", &S::frames_since_keyframe)};
  }
};

/// The board's entries (the list above), for its writer and every reader.
shm::BoardLayout board_layout();

}  // namespace slat::perception

SLAT_SHM_SCHEMA_ELSEWHERE(slat::perception::FrameInfo);
SLAT_SHM_SCHEMA_ELSEWHERE(slat::perception::KeyframeStatus);
SLAT_SHM_SCHEMA_ELSEWHERE(slat::perception::StageTiming);
