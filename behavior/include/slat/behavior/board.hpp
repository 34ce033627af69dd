#pragma once
// The behavior board, <ns>.<team>.<player>.behavior, written by slat-behavior:
//   request - motion::MotionRequest: what motion is asked to do now
//   status  - BehaviorStatus: game state, role, state, target, and where
//             behavior believes the robot is
#include <cstdint>
#include <string_view>
#include <tuple>

#include "slat/core/pose2d.hpp"
#include "slat/motion/request.hpp"
#include "slat/runtime/process_stats.hpp"
#include "slat/shm/board.hpp"
#include "slat/shm/core_types.hpp"

namespace slat::behavior {

inline constexpr std::string_view kBoard = "behavior";

struct BehaviorStatus {
  static constexpr std::string_view kTypeName = "BehaviorStatus";
  static constexpr std::uint32_t kSchemaVersion = 2;

  char game[12]{};  // the GameController's state as behavior reads it ("playing" without one)
  char role[16]{};
  char state[24]{};
  core::RobotPose target;       // the waypoint it heads for
  core::RobotPose believed_pose;  // its own pose as behavior knows it
  std::uint32_t waypoint = 0;    // index into its script
  std::uint8_t finished = 0;     // the script is done

  static constexpr auto fields() {
    using S = BehaviorStatus;
    return std::tuple{shm::field("game", &S::game),
                      shm::field("role", &S::role),
                      shm::field("state", &S::state),
                      shm::field("target", &S::target),
                      shm::field("believed_pose", &S::believed_pose),
                      shm::field("waypoint", &S::waypoint),
                      shm::field("finished", &S::finished)};
  }
};

/// The board's entries (the list above), for its writer and every reader.
shm::BoardLayout board_layout();

}  // namespace slat::behavior

SLAT_SHM_SCHEMA_ELSEWHERE(slat::behavior::BehaviorStatus);
