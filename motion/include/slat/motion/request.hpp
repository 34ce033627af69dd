#pragma once
// What motion can be asked to do. Behavior writes it (its board's "request"
// entry); motion executes it within the robot's limits.
#include <cstdint>
#include <string_view>
#include <tuple>

#include "slat/shm/schema.hpp"

namespace slat::motion {

enum class MotionMode : std::uint8_t { stand = 0, walk = 1 };
enum class HeadMode : std::uint8_t { fixed = 0, scan = 1 };

struct MotionRequest {
  static constexpr std::string_view kTypeName = "MotionRequest";
  static constexpr std::uint32_t kSchemaVersion = 1;

  MotionMode mode = MotionMode::stand;
  double vx_mm_s = 0;      // robot frame: forward
  double vy_mm_s = 0;      // left
  double omega_rad_s = 0;  // counter-clockwise
  HeadMode head_mode = HeadMode::fixed;
  double head_yaw = 0;     // rad, fixed mode; the scan's centre
  double head_pitch = 0;   // rad, positive looks down
  double scan_amplitude = 0;  // rad, scan mode: yaw swings +- this about head_yaw
  double scan_period_s = 4;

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
                      shm::field("scan_period_s", &S::scan_period_s)};
  }
};

}  // namespace slat::motion
