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
#include "slat/motion/joints.hpp"
#include "slat/runtime/process_stats.hpp"
#include "slat/shm/board.hpp"
#include "slat/shm/core_types.hpp"

namespace slat::motion {

inline constexpr std::string_view kBoard = "motion";

/// Where the robot's body is, at one instant.
struct MotionSample {
  static constexpr std::string_view kTypeName = "MotionSample";
  static constexpr std::uint32_t kSchemaVersion = 1;

  std::int64_t stamp_ns = 0;
  /// Integrated from the executed walk since motion started.
  core::Pose2D<core::OdometryFrame, core::RobotFrame> odometry;
  double head_yaw = 0;    // rad
  double head_pitch = 0;  // rad, positive looks down
  double torso_height_mm = 335;
  double torso_roll = 0;   // rad, sway while walking
  double torso_pitch = 0;  // rad

  static constexpr auto fields() {
    using S = MotionSample;
    return std::tuple{shm::field("stamp_ns", &S::stamp_ns),
                      shm::field("odometry", &S::odometry),
                      shm::field("head_yaw", &S::head_yaw),
                      shm::field("head_pitch", &S::head_pitch),
                      shm::field("torso_height_mm", &S::torso_height_mm),
                      shm::field("torso_roll", &S::torso_roll),
                      shm::field("torso_pitch", &S::torso_pitch)};
  }
};

struct MotionState {
  static constexpr std::string_view kTypeName = "MotionState";
  static constexpr std::uint32_t kSchemaVersion = 3;

  MotionSample sample;
  double vx_mm_s = 0;  // the walk as executed (after limits), robot frame
  double vy_mm_s = 0;
  double omega_rad_s = 0;
  std::uint8_t walking = 0;
  std::uint8_t behavior_stale = 0;  // 1: behavior's board is stale, motion stands
  std::uint64_t request_version = 0;  // the behavior request it executes
  std::uint8_t action = 0;            // motion::Action (engine.hpp), as in status
  double action_elapsed_s = 0;        // seconds into a keyframe motion (a kick's swing: the sim's ball)
  double action_contact_s = 0;        // when that motion's foot meets the ball (a kick's; 0: never)

  static constexpr auto fields() {
    using S = MotionState;
    return std::tuple{shm::field("sample", &S::sample),
                      shm::field("vx_mm_s", &S::vx_mm_s),
                      shm::field("vy_mm_s", &S::vy_mm_s),
                      shm::field("omega_rad_s", &S::omega_rad_s),
                      shm::field("walking", &S::walking),
                      shm::field("behavior_stale", &S::behavior_stale),
                      shm::field("request_version", &S::request_version),
                      shm::field("action", &S::action),
                      shm::field("action_elapsed_s", &S::action_elapsed_s),
                      shm::field("action_contact_s", &S::action_contact_s)};
  }
};

struct MotionHistory {
  static constexpr std::string_view kTypeName = "MotionHistory";
  static constexpr std::uint32_t kSchemaVersion = 1;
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

  static constexpr auto fields() {
    using S = MotionHistory;
    return std::tuple{shm::field("count", &S::count), shm::field("newest", &S::newest),
                      shm::field("samples", &S::samples)};
  }
};

struct MotionJoints {
  static constexpr std::string_view kTypeName = "MotionJoints";
  static constexpr std::uint32_t kSchemaVersion = 1;

  std::int64_t stamp_ns = 0;
  JointArray target{};     // rad, LoLA order (hands 0..1)
  JointArray stiffness{};  // 0..1
  JointArray measured{};   // LoLA's Position; the targets without a robot
  std::uint8_t measured_from_robot = 0;

  static constexpr auto fields() {
    using S = MotionJoints;
    return std::tuple{shm::field("stamp_ns", &S::stamp_ns), shm::field("target", &S::target),
                      shm::field("stiffness", &S::stiffness), shm::field("measured", &S::measured),
                      shm::field("measured_from_robot", &S::measured_from_robot)};
  }
};

struct MotionStatus {
  static constexpr std::string_view kTypeName = "MotionStatus";
  static constexpr std::uint32_t kSchemaVersion = 1;

  std::uint8_t action = 0;      // motion::Action (engine.hpp)
  std::uint8_t fall_state = 0;  // motion::FallState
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

  static constexpr auto fields() {
    using S = MotionStatus;
    return std::tuple{shm::field("action", &S::action), shm::field("fall_state", &S::fall_state),
                      shm::field("legs_exact", &S::legs_exact), shm::field("steps", &S::steps),
                      shm::field("lola", &S::lola), shm::field("lola_connected", &S::lola_connected),
                      shm::field("lola_silent", &S::lola_silent),
                      shm::field("lola_packets", &S::lola_packets),
                      shm::field("lola_malformed", &S::lola_malformed),
                      shm::field("lola_last_packet_ns", &S::lola_last_packet_ns),
                      shm::field("safe_sit", &S::safe_sit), shm::field("safe_sits", &S::safe_sits)};
  }
};

/// The board's entries (the list above), for its writer and every reader.
shm::BoardLayout board_layout();

}  // namespace slat::motion

SLAT_SHM_SCHEMA_ELSEWHERE(slat::motion::MotionState);
SLAT_SHM_SCHEMA_ELSEWHERE(slat::motion::MotionHistory);
SLAT_SHM_SCHEMA_ELSEWHERE(slat::motion::MotionJoints);
SLAT_SHM_SCHEMA_ELSEWHERE(slat::motion::MotionStatus);
