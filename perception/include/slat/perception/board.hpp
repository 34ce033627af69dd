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
#include "slat/runtime/board.hpp"

namespace slat::perception {

struct FrameInfo {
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
  SLAT_REPRESENTATION(FrameInfo, 1, stamp_ns, frame_number, processed, camera, width, height, camera_valid,
                      keyframe, keyframes, dropped)
};

struct StageTiming {
  float camera_ms = 0;
  float preprocessing_ms = 0;
  float gate_ms = 0;
  float detection_ms = 0;
  float localization_ms = 0;  // prediction, teammates' messages and (keyframes) the update
  float total_ms = 0;
  SLAT_REPRESENTATION(StageTiming, 2, camera_ms, preprocessing_ms, gate_ms, detection_ms, localization_ms,
                      total_ms)
};

/// One pairing of the gate's moving-object matching.
struct KeyframeMatch {
  std::uint8_t current = 0;   // index into this frame's moving candidates (with a ground point)
  std::uint8_t keyframe = 0;  // and into the keyframe's
  float similarity = 0;
  SLAT_REPRESENTATION(KeyframeMatch, 1, current, keyframe, similarity)
};

/// The keyframe gate on one frame (thesis eq. 3.1, 4.2-4.9): every
/// intermediate value, so the decision can be checked from outside.
struct KeyframeStatus {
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
  SLAT_REPRESENTATION(KeyframeStatus, 2, frame_number, keyframe_number, method, keyframe, e, threshold, h_mo,
                      h_so, lambda, background, candidate_count, outcomes, probability, merged, match_count,
                      matches, icp_valid, icp_error_mm, icp_current_to_keyframe_mm,
                      icp_keyframe_to_current_mm, similarity_so, icp_iterations, line_points, self_vx_mm_s,
                      self_vy_mm_s, odometry, odometry_since_keyframe, frames_since_keyframe)
};

/// The perception board (entries above), written by slat-perception.
using Board = runtime::ProcessBoard<"perception",
                                    shm::Latest<"frame", FrameInfo>,
                                    shm::Latest<"camera_matrix", CameraMatrix>,
                                    shm::Latest<"boundary", FieldBoundary>,
                                    shm::Latest<"lines", LineCandidates>,
                                    shm::Latest<"moving", MovingObjectCandidates>,
                                    shm::Latest<"keyframe", KeyframeStatus>,
                                    shm::Latest<"detections", Detections>,
                                    shm::Latest<"world", WorldModel>,
                                    shm::Latest<"timing", StageTiming>,
                                    net::OutgoingEntry>;

}  // namespace slat::perception

SLAT_SHM_SCHEMA_ELSEWHERE(slat::perception::FrameInfo);
SLAT_SHM_SCHEMA_ELSEWHERE(slat::perception::KeyframeStatus);
SLAT_SHM_SCHEMA_ELSEWHERE(slat::perception::StageTiming);
