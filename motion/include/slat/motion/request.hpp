#pragma once
// What motion can be asked to do. Behavior writes it (its board's "request"
// entry); motion executes it within the robot's limits.
#include <array>
#include <cstdint>
#include <string_view>
#include <tuple>

#include "slat/shm/schema.hpp"

namespace slat::motion {

/// stand and walk go through the walk; the others are keyframe motions
/// (config/motions/*.yaml) that start once the walk has stopped.
enum class MotionMode : std::uint8_t { stand = 0, walk = 1, sit = 2, kick_left = 3, kick_right = 4 };
constexpr std::array<std::string_view, 5> enum_names(MotionMode) {
  return {"stand", "walk", "sit", "kick_left", "kick_right"};
}
/// look_at: the head points at look_at_{x,y,z}_mm (robot frame).
enum class HeadMode : std::uint8_t { fixed = 0, scan = 1, look_at = 2 };
constexpr std::array<std::string_view, 3> enum_names(HeadMode) { return {"fixed", "scan", "look_at"}; }

struct MotionRequest {
  MotionMode mode = MotionMode::stand;
  double vx_mm_s = 0;      // robot frame: forward
  double vy_mm_s = 0;      // left
  double omega_rad_s = 0;  // counter-clockwise
  HeadMode head_mode = HeadMode::fixed;
  double head_yaw = 0;     // rad, fixed mode; the scan's centre
  double head_pitch = 0;   // rad, positive looks down
  double scan_amplitude = 0;  // rad, scan mode: yaw swings +- this about head_yaw
  double scan_period_s = 4;
  double look_at_x_mm = 1000;  // look_at mode: the point, robot frame
  double look_at_y_mm = 0;
  double look_at_z_mm = 0;

  SLAT_REPRESENTATION(MotionRequest, 2, mode, vx_mm_s, vy_mm_s, omega_rad_s, head_mode, head_yaw, head_pitch,
                      scan_amplitude, scan_period_s, look_at_x_mm, look_at_y_mm, look_at_z_mm)
};

}  // namespace slat::motion

SLAT_SHM_SCHEMA_ELSEWHERE(slat::motion::MotionRequest);
