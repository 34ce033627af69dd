#pragma once
// Ground truth on <ns>.0.0.truth, written by slat-sim. Tools and evaluation
// read it; the robots' own processes never do.
#include <array>
#include <cstdint>
#include <string_view>
#include <tuple>

#include "slat/core/pose2d.hpp"
#include "slat/shm/board_spec.hpp"
#include "slat/shm/core_types.hpp"

namespace slat::sim {

inline constexpr std::size_t kMaxRobots = 14;

struct RobotTruth {
  std::uint8_t team = 0;
  std::uint8_t player = 0;
  std::uint8_t stack = 0;  // 1: run by the slat processes
  core::RobotPose pose;
  double vx_mm_s = 0, vy_mm_s = 0, omega_rad_s = 0;  // own frame
  double head_yaw = 0, head_pitch = 0;
  SLAT_REPRESENTATION(RobotTruth, 1, team, player, stack, pose, vx_mm_s, vy_mm_s, omega_rad_s, head_yaw,
                      head_pitch)
};

struct WorldTruth {
  std::int64_t sim_time_ns = 0;
  std::uint64_t tick = 0;
  std::uint32_t robot_count = 0;
  std::array<RobotTruth, kMaxRobots> robots{};
  core::Point2<core::FieldFrame> ball;
  core::Point2<core::FieldFrame> ball_velocity_mm_s;
  SLAT_REPRESENTATION(WorldTruth, 1, sim_time_ns, tick, robot_count, robots, ball, ball_velocity_mm_s)
};

/// The truth board, for the sim and every reader.
using TruthBoard = shm::BoardSpec<"truth", shm::Latest<"world", WorldTruth>>;

}  // namespace slat::sim

SLAT_SHM_SCHEMA_ELSEWHERE(slat::sim::WorldTruth);
