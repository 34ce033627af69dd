#pragma once
// The team measurement: what one robot's perception shares with its
// teammates after a keyframe. Perception writes it to the entry "outgoing" of
// its board <ns>.<team>.<player>.perception (a new version per message);
// slat-net publishes it and writes what teammates sent to the team board.
//
// Measurements are robot-relative range and bearing in the observer's frame
// at stamp_ns, each with its 2x2 covariance {var_range, cov, var_bearing}.
#include <array>
#include <cstdint>
#include <string_view>
#include <tuple>

#include "slat/shm/board_spec.hpp"
#include "slat/shm/schema.hpp"

namespace slat::net {

/// What a range/bearing measurement is of (the landmark types of the field model).
enum class MeasurementKind : std::uint8_t {
  unknown = 0,
  line = 1,
  center_circle = 2,
  corner_l = 3,
  corner_t = 4,
  corner_x = 5,
  penalty_mark = 6,
  goal_post = 7,
  teammate = 8,
  opponent = 9,
  robot = 10,  // a robot of unknown team
  ball = 11,
};
inline constexpr std::uint8_t kMaxMeasurementKind = 11;

struct RangeBearing {
  std::uint8_t kind = 0;  // MeasurementKind
  std::uint8_t id = 0;    // player number of a teammate, track id; 0: unknown
  double range_mm = 0;
  double bearing_rad = 0;
  std::array<double, 3> covariance{};  // var_range (mm^2), cov (mm rad), var_bearing (rad^2)

  SLAT_REPRESENTATION(RangeBearing, 1, kind, id, range_mm, bearing_rad, covariance)
};

struct TeamMeasurement {
  static constexpr std::uint32_t kMaxLandmarks = 16;
  static constexpr std::uint32_t kMaxRobots = 8;
  static constexpr std::uint32_t kMaxMovingObjects = 8;
  static constexpr std::uint32_t kMaxBalls = 1;

  std::int32_t team = 0;
  std::int32_t player = 0;
  std::uint32_t sequence = 0;  // set by the sender's slat-net, one per message
  std::int64_t stamp_ns = 0;   // time of the keyframe (monotonic clock)
  // Odometry since the last message, robot frame.
  double odom_dx_mm = 0;
  double odom_dy_mm = 0;
  double odom_dtheta_rad = 0;
  // Own pose estimate, field frame, with its 3x3 covariance (row major, x y theta).
  double pose_x_mm = 0;
  double pose_y_mm = 0;
  double pose_theta_rad = 0;
  std::array<double, 9> pose_covariance{};
  std::uint8_t keyframe = 0;
  double entropy = 0;  // e_t of the keyframe gate
  std::uint32_t landmark_count = 0;
  std::array<RangeBearing, kMaxLandmarks> landmarks{};
  std::uint32_t robot_count = 0;
  std::array<RangeBearing, kMaxRobots> robots{};
  std::uint32_t moving_object_count = 0;
  std::array<RangeBearing, kMaxMovingObjects> moving_objects{};
  std::uint32_t ball_count = 0;
  std::array<RangeBearing, kMaxBalls> ball{};
  // The sender's own kick since its last message, a control input of the
  // ball as the odometry is of the sender (kick_stamp_ns 0: none): when its
  // foot reached the ball, and the velocity the ball left with (field frame,
  // mm/s) with its covariance {xx, xy, yy} (mm^2/s^2).
  std::int64_t kick_stamp_ns = 0;
  double kick_vx_mm_s = 0;
  double kick_vy_mm_s = 0;
  std::array<double, 3> kick_velocity_covariance{};
  // What the keyframe's camera covered, in the sender's frame: a cone of
  // half angle view_half_angle_rad around view_bearing_rad, out to
  // view_range_mm (0: not sent). A teammate's track there that none of the
  // robot measurements hit should have been seen and was not.
  double view_bearing_rad = 0;
  double view_half_angle_rad = 0;
  double view_range_mm = 0;

  SLAT_REPRESENTATION(TeamMeasurement, 3, team, player, sequence, stamp_ns, odom_dx_mm, odom_dy_mm,
                      odom_dtheta_rad, pose_x_mm, pose_y_mm, pose_theta_rad, pose_covariance, keyframe,
                      entropy, landmark_count, landmarks, robot_count, robots, moving_object_count,
                      moving_objects, ball_count, ball, kick_stamp_ns, kick_vx_mm_s, kick_vy_mm_s,
                      kick_velocity_covariance, view_bearing_rad, view_half_angle_rad, view_range_mm)
};

/// The entry of the perception board that holds the outgoing message
/// (perception's board declares it; net reads only this part of it).
using OutgoingEntry = shm::Latest<"outgoing", TeamMeasurement>;
using PerceptionOutgoing = shm::BoardPart<"perception", OutgoingEntry>;

}  // namespace slat::net

SLAT_SHM_SCHEMA_ELSEWHERE(slat::net::TeamMeasurement);
