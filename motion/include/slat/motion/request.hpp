#pragma once
// What motion can be asked to do. Behavior writes it (its board's "request"
// entry); motion executes it within the robot's limits.
#include <cstdint>
#include <string_view>
#include <tuple>

#include "slat/shm/schema.hpp"

namespace slat::motion {

/// stand and walk go through the walk; the others are keyframe motions
/// (config/motions/*.yaml) that start once the walk has stopped.
enum class MotionMode : std::uint8_t { stand = 0, walk = 1, sit = 2, kick_left = 3, kick_right = 4 };
/// look_at: the head points at look_at_{x,y,z}_mm (robot frame).
enum class HeadMode : std::uint8_t { fixed = 0, scan = 1, look_at = 2 };

struct MotionRequest {
  static constexpr std::string_view kTypeName = "MotionRequest";
  static constexpr std::uint32_t kSchemaVersion = 2;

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

  static constexpr auto fields() {
    using S = MotionRequest;
    return std::tuple{shm::field("mode", &S::mode),
                      shm::field("vx_mm_s", &S::vx_mm_s),
                      shm::field("vy_mm_s", &S::vy_mm_s),
                      shm::field("omega_rad_s", &S::omega_rad_s),
                      shm::field("head_mode", &S::head_mode),
                      shm::field("head_yaw", &S::head_yaw),
                      shm::field("head_pitch", &S::head_pitch),
                      shm::field("scan_amplitude", &S::scan_amplitude),
                      shm::field("scan_period_s", &S::scan_period_s),
                      shm::field("look_at_x_mm", &S::look_at_x_mm),
                      shm::field("look_at_y_mm", &S::look_at_y_mm),
                      shm::field("look_at_z_mm", &S::look_at_z_mm)};
  }
};

}  // namespace slat::motion

SLAT_SHM_SCHEMA_ELSEWHERE(slat::motion::MotionRequest);
