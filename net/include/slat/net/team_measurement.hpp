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
  static constexpr std::string_view kTypeName = "RangeBearing";
  static constexpr std::uint32_t kSchemaVersion = 1;

  std::uint8_t kind = 0;  // MeasurementKind
  std::uint8_t id = 0;    // player number of a teammate, track id; 0: unknown
  double range_mm = 0;
  double bearing_rad = 0;
  std::array<double, 3> covariance{};  // var_range (mm^2), cov (mm rad), var_bearing (rad^2)

  static constexpr auto fields() {
    using S = RangeBearing;
    return std::tuple{shm::field("kind", &S::kind), shm::field("id", &S::id),
                      shm::field("range_mm", &S::range_mm), shm::field("bearing_rad", &S::bearing_rad),
                      shm::field("covariance", &S::covariance)};
  }
};

struct TeamMeasurement {
  static constexpr std::string_view kTypeName = "TeamMeasurement";
  static constexpr std::uint32_t kSchemaVersion = 3;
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

  static constexpr auto fields() {
    using S = TeamMeasurement;
    return std::tuple{shm::field("team", &S::team),
                      shm::field("player", &S::player),
                      shm::field("sequence", &S::sequence),
                      shm::field("stamp_ns", &S::stamp_ns),
                      shm::field("odom_dx_mm", &S::odom_dx_mm),
                      shm::field("odom_dy_mm", &S::odom_dy_mm),
                      shm::field("odom_dtheta_rad", &S::odom_dtheta_rad),
                      shm::field("pose_x_mm", &S::pose_x_mm),
                      shm::field("pose_y_mm", &S::pose_y_mm),
                      shm::field("pose_theta_rad", &S::pose_theta_rad),
                      shm::field("pose_covariance", &S::pose_covariance),
                      shm::field("keyframe", &S::keyframe),
                      shm::field("entropy", &S::entropy),
                      shm::field("landmark_count", &S::landmark_count),
                      shm::field("landmarks", &S::landmarks),
                      shm::field("robot_count", &S::robot_count),
                      shm::field("robots", &S::robots),
                      shm::field("moving_object_count", &S::moving_object_count),
                      shm::field("moving_objects", &S::moving_objects),
                      shm::field("ball_count", &S::ball_count),
                      shm::field("ball", &S::ball),
                      shm::field("kick_stamp_ns", &S::kick_stamp_ns),
                      shm::field("kick_vx_mm_s", &S::kick_vx_mm_s),
                      shm::field("kick_vy_mm_s", &S::kick_vy_mm_s),
                      shm::field("kick_velocity_covariance", &S::kick_velocity_covariance),
                      shm::field("view_bearing_rad", &S::view_bearing_rad),
                      shm::field("view_half_angle_rad", &S::view_half_angle_rad),
                      shm::field("view_range_mm", &S::view_range_mm)};
  }
};

/// The entry of the perception board that holds the outgoing message.
inline constexpr std::string_view kOutgoingEntry = "outgoing";

}  // namespace slat::net

SLAT_SHM_SCHEMA_ELSEWHERE(slat::net::TeamMeasurement);
