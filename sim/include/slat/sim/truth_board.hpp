#pragma once
// Ground truth on <ns>.0.0.truth, written by slat-sim. Tools and evaluation
// read it; the robots' own processes never do.
#include <array>
#include <cstdint>
#include <string_view>
#include <tuple>

#include "slat/core/pose2d.hpp"
#include "slat/runtime/process_stats.hpp"
#include "slat/shm/board.hpp"
#include "slat/shm/core_types.hpp"

namespace slat::sim {

inline constexpr std::string_view kTruthBoard = "truth";
inline constexpr std::size_t kMaxRobots = 14;

struct RobotTruth {
  static constexpr std::string_view kTypeName = "RobotTruth";
  static constexpr std::uint32_t kSchemaVersion = 1;
  std::uint8_t team = 0;
  std::uint8_t player = 0;
  std::uint8_t stack = 0;  // 1: run by the slat processes
  core::RobotPose pose;
  double vx_mm_s = 0, vy_mm_s = 0, omega_rad_s = 0;  // own frame
  double head_yaw = 0, head_pitch = 0;
  static constexpr auto fields() {
    using S = RobotTruth;
    return std::tuple{shm::field("team", &S::team),       shm::field("player", &S::player),
                      shm::field("stack", &S::stack),     shm::field("pose", &S::pose),
                      shm::field("vx_mm_s", &S::vx_mm_s), shm::field("vy_mm_s", &S::vy_mm_s),
                      shm::field("omega_rad_s", &S::omega_rad_s),
                      shm::field("head_yaw", &S::head_yaw), shm::field("head_pitch", &S::head_pitch)};
  }
};

struct WorldTruth {
  static constexpr std::string_view kTypeName = "WorldTruth";
  static constexpr std::uint32_t kSchemaVersion = 1;
  std::int64_t sim_time_ns = 0;
  std::uint64_t tick = 0;
  std::uint32_t robot_count = 0;
  std::array<RobotTruth, kMaxRobots> robots{};
  core::Point2<core::FieldFrame> ball;
  core::Point2<core::FieldFrame> ball_velocity_mm_s;
  static constexpr auto fields() {
    using S = WorldTruth;
    return std::tuple{shm::field("sim_time_ns", &S::sim_time_ns), shm::field("tick", &S::tick),
                      shm::field("robot_count", &S::robot_count), shm::field("robots", &S::robots),
                      shm::field("ball", &S::ball),
                      shm::field("ball_velocity_mm_s", &S::ball_velocity_mm_s)};
  }
};

/// The truth board's entries, for the sim and every reader.
shm::BoardLayout truth_board_layout();

}  // namespace slat::sim

SLAT_SHM_SCHEMA_ELSEWHERE(slat::sim::WorldTruth);
