#pragma once
// The behavior board, <ns>.<team>.<player>.behavior, written by slat-behavior:
//   request - motion::MotionRequest: what motion is asked to do now
//   status  - BehaviorStatus: game state, role, state, target, and where
//             behavior believes the robot is
#include <cstdint>
#include <string_view>
#include <tuple>

#include "slat/core/pose2d.hpp"
#include "slat/motion/board.hpp"
#include "slat/runtime/board.hpp"
#include "slat/shm/core_types.hpp"

namespace slat::behavior {

struct BehaviorStatus {
  shm::Text<12> game;  // the GameController's state as behavior reads it ("playing" without one)
  shm::Text<16> role;
  shm::Text<24> state;
  core::RobotPose target;       // the waypoint it heads for
  core::RobotPose believed_pose;  // its own pose as behavior knows it
  std::uint32_t waypoint = 0;    // index into its script
  std::uint8_t finished = 0;     // the script is done

  SLAT_REPRESENTATION(BehaviorStatus, 2, game, role, state, target, believed_pose, waypoint, finished)
};

/// The behavior board (entries above), written by slat-behavior.
using Board = runtime::ProcessBoard<"behavior", motion::RequestEntry, shm::Latest<"status", BehaviorStatus>>;

}  // namespace slat::behavior

SLAT_SHM_SCHEMA_ELSEWHERE(slat::behavior::BehaviorStatus);
