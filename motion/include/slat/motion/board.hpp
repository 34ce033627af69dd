#pragma once
// The motion board, <ns>.<team>.<player>.motion, written by slat-motion:
//   state   - MotionState: the latest odometry, executed walk, head and torso
//   history - MotionHistory: the last samples, so that perception can take
//             the head angles and torso pose at a camera frame's own time
//   joints  - MotionJoints: the joint targets and stiffness sent to the robot
//             (LoLA order), and the measured positions when there is a robot
//   status  - MotionStatus: the action, fall state, the walk's legs and the
//             LoLA connection (packets, refusals, silence, safe sit)
#include <array>
#include <cstdint>
#include <string_view>
#include <tuple>

#include "slat/core/pose2d.hpp"
#include "slat/motion/action.hpp"
#include "slat/motion/joints.hpp"
#include "slat/motion/request.hpp"
#include "slat/runtime/board.hpp"
#include "slat/shm/core_types.hpp"

namespace slat::motion {

/// Where the robot's body is, at one instant.
struct MotionSample {
  std::int64_t stamp_ns = 0;
  /// Integrated from the executed walk since motion started.
  core::Pose2D<core::OdometryFrame, core::RobotFrame> odometry;
  double head_yaw = 0;    // rad
  double head_pitch = 0;  // rad, positive looks down
  double torso_height_mm = 335;
  double torso_roll = 0;   // rad, sway while walking
  double torso_pitch = 0;  // rad

  SLAT_REPRESENTATION(MotionSample, 1, stamp_ns, odometry, head_yaw, head_pitch, torso_height_mm, torso_roll,
                      torso_pitch)
};

struct MotionState {
  MotionSample sample;
  double vx_mm_s = 0;  // the walk as executed (after limits), robot frame
  double vy_mm_s = 0;
  double omega_rad_s = 0;
  std::uint8_t walking = 0;
  std::uint8_t behavior_stale = 0;  // 1: behavior's board is stale, motion stands
  std::uint64_t request_version = 0;  // the behavior request it executes
  Action action = Action::stand;      // as in status
  double action_elapsed_s = 0;        // seconds into a keyframe motion (a kick's swing: the sim's ball)
  double action_contact_s = 0;        // when that motion's foot meets the ball (a kick's; 0: never)

  SLAT_REPRESENTATION(MotionState, 3, sample, vx_mm_s, vy_mm_s, omega_rad_s, walking, behavior_stale,
                      request_version, action, action_elapsed_s, action_contact_s)
};

struct MotionHistory {
  static constexpr std::uint32_t kCapacity = 64;  // 0.64 s at 100 Hz

  std::uint32_t count = 0;   // valid samples
  std::uint32_t newest = 0;  // index of the newest sample
  std::array<MotionSample, kCapacity> samples{};

  void push(const MotionSample& s) {
    newest = count == 0 ? 0 : (newest + 1) % kCapacity;
    samples[newest] = s;
    if (count < kCapacity) ++count;
  }
  /// The i-th newest sample (0: the newest), i < count.
  const MotionSample& back(std::uint32_t i) const {
    return samples[(newest + kCapacity - i) % kCapacity];
  }

  SLAT_REPRESENTATION(MotionHistory, 1, count, newest, samples)
};

struct MotionJoints {
  std::int64_t stamp_ns = 0;
  JointArray target{};     // rad, LoLA order (hands 0..1)
  JointArray stiffness{};  // 0..1
  JointArray measured{};   // LoLA's Position; the targets without a robot
  std::uint8_t measured_from_robot = 0;

  SLAT_REPRESENTATION(MotionJoints, 1, stamp_ns, target, stiffness, measured, measured_from_robot)
};

struct MotionStatus {
  Action action = Action::stand;
  FallState fall_state = FallState::upright;
  std::uint8_t legs_exact = 1;  // the leg IK reached both soles
  std::uint64_t steps = 0;      // steps the walk has taken
  // LoLA (all zero in the sim):
  std::uint8_t lola = 0;            // 1: motion runs on LoLA
  std::uint8_t lola_connected = 0;
  std::uint8_t lola_silent = 0;     // 1: no LoLA packet for lola_silent_after
  std::uint64_t lola_packets = 0;   // sensor packets accepted
  std::uint64_t lola_malformed = 0; // refused (not msgpack, no map, a key missing or wrong)
  std::int64_t lola_last_packet_ns = 0;
  std::uint8_t safe_sit = 0;        // the bridge sat the robot down: motion's cycle missed
  std::uint64_t safe_sits = 0;      // how often that happened

  SLAT_REPRESENTATION(MotionStatus, 1, action, fall_state, legs_exact, steps, lola, lola_connected,
                      lola_silent, lola_packets, lola_malformed, lola_last_packet_ns, safe_sit, safe_sits)
};

/// The motion board, <ns>.<team>.<player>.motion (entries above), written by slat-motion.
using Board = runtime::ProcessBoard<"motion",
                                    shm::Latest<"state", MotionState>,
                                    shm::Latest<"history", MotionHistory>,
                                    shm::Latest<"joints", MotionJoints>,
                                    shm::Latest<"status", MotionStatus>>;

/// The entry of behavior's board that motion follows (behavior's board
/// declares it; motion sits below behavior and reads only this part of it).
using RequestEntry = shm::Latest<"request", MotionRequest>;
using BehaviorRequest = shm::BoardPart<"behavior", RequestEntry>;

}  // namespace slat::motion

SLAT_SHM_SCHEMA_ELSEWHERE(slat::motion::MotionState);
SLAT_SHM_SCHEMA_ELSEWHERE(slat::motion::MotionHistory);
SLAT_SHM_SCHEMA_ELSEWHERE(slat::motion::MotionJoints);
SLAT_SHM_SCHEMA_ELSEWHERE(slat::motion::MotionStatus);
