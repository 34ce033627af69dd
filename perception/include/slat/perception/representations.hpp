#pragma once
// What perception's stages hand on, as plain typed data of fixed size (so
// each can go on the perception board as it is). The data flows one way:
//
//   frame (shm::CameraImage) + motion  ->  CameraMatrix
//   image + ColorTable                 ->  FieldBoundary, LineCandidates, MovingObjectCandidates
//                                          (image preprocessing: the keyframe gate's inputs)
//   candidates (keyframes only)        ->  Detections (lines, circle, corners, marks, posts,
//                                          robots, ball), each with a measurement covariance
//
// Ground points are in the robot's own ground frame at the frame's time
// (RobotFrame, mm); pixels are (u right, v down) of the frame's camera.
#include <array>
#include <cstdint>
#include <string_view>
#include <tuple>

#include "slat/core/point.hpp"
#include "slat/core/pose3d.hpp"
#include "slat/shm/core_types.hpp"
#include "slat/shm/schema.hpp"

namespace slat::perception {

using RobotPoint = core::Point2<core::RobotFrame>;

/// The colour classes of the colour table.
enum class ColorClass : std::uint8_t { other = 0, field = 1, white = 2, black = 3 };

struct Pixel {
  float u = 0;
  float v = 0;
  SLAT_REPRESENTATION(Pixel, 1, u, v)
};

/// The camera at the frame's time: intrinsics and the pose in the robot's
/// ground frame (from the kinematic chain with the motion board's head
/// angles and torso, interpolated to the frame's stamp).
struct CameraMatrix {
  std::uint16_t width = 0;
  std::uint16_t height = 0;
  double fx = 0, fy = 0, cx = 0, cy = 0;
  core::Pose3D<core::RobotFrame, core::CameraFrame> extrinsics;
  float horizon_v_left = 0;   // image row of the horizon at u = 0
  float horizon_v_right = 0;  // and at u = width - 1
  SLAT_REPRESENTATION(CameraMatrix, 1, width, height, fx, fy, cx, cy, extrinsics, horizon_v_left,
                      horizon_v_right)
};

/// The lower edge of the field as seen: per scan column the first row that
/// is field (everything above it is ignored).
struct FieldBoundary {
  static constexpr std::size_t kMaxPoints = 80;
  std::uint8_t valid = 0;  // 0: no field in view
  std::uint32_t count = 0;
  std::array<Pixel, kMaxPoints> points{};  // (u, v), u increasing
  SLAT_REPRESENTATION(FieldBoundary, 1, valid, count, points)
};

/// A white pixel run below the field boundary whose width projected on the
/// ground is that of a field line (c_SO of the thesis).
struct LinePoint {
  // pixel: the run's centre in the frame (px). ground: that pixel projected
  // on the ground plane with the camera model at the frame's time, in the
  // robot's ground frame (mm), as the keyframe gate and detection use it.
  Pixel pixel;        // centre of the run
  RobotPoint ground;  // its projection on the ground
  SLAT_REPRESENTATION(LinePoint, 1, pixel, ground)
};

/// The line points of one frame: at most kMax, subsampled evenly over the
/// scans when more were found (so they spread over the whole image).
struct LineCandidates {
  static constexpr std::size_t kMax = 400;
  std::uint32_t count = 0;
  std::array<LinePoint, kMax> points{};
  SLAT_REPRESENTATION(LineCandidates, 1, count, points)
};

/// A non-green, not line-shaped region below or cutting the field boundary
/// (c_MO of the thesis): a robot, the ball, a goal post, or clutter.
struct MovingObjectCandidate {
  std::uint16_t u0 = 0, v0 = 0, u1 = 0, v1 = 0;  // bounding box, inclusive
  // foot: where the region meets the carpet: the middle of its lowest part
  // (in a region of two robots, the nearer one's feet), at the last
  // non-field row under it (px). ground: the foot pixel projected on the
  // ground plane with the camera model at the frame's time, robot-relative
  // (RobotFrame, mm), with no offset: the nearest visible point of the
  // object, not its centre (a robot's centre is about 50 mm behind it, a
  // ball's 50 mm; detection measures both from the image and adds that).
  Pixel foot;
  RobotPoint ground;
  std::uint8_t ground_valid = 0;  // 0: the foot lies above the horizon
  std::uint8_t cuts_boundary = 0;  // the region reaches above the field boundary
  std::uint32_t pixel_count = 0;
  float white_share = 0;  // share of the region's samples the colour table calls white
  float black_share = 0;
  SLAT_REPRESENTATION(MovingObjectCandidate, 1, u0, v0, u1, v1, foot, ground, ground_valid, cuts_boundary,
                      pixel_count, white_share, black_share)
};

struct MovingObjectCandidates {
  static constexpr std::size_t kMax = 16;
  std::uint32_t count = 0;
  std::array<MovingObjectCandidate, kMax> candidates{};
  SLAT_REPRESENTATION(MovingObjectCandidates, 1, count, candidates)
};

/// A measurement as the filter takes it: range and bearing in the robot's
/// own frame, with their covariance (growing with distance).
struct RangeBearing {
  float range_mm = 0;
  float bearing_rad = 0;
  float var_range = 0;     // mm^2
  float var_bearing = 0;   // rad^2
  float cov_range_bearing = 0;
  SLAT_REPRESENTATION(RangeBearing, 1, range_mm, bearing_rad, var_range, var_bearing, cov_range_bearing)
};

struct DetectedLine {
  RobotPoint a;
  RobotPoint b;
  std::uint32_t support = 0;  // candidate points on it
  RangeBearing closest;       // of the line's point nearest to the robot
  SLAT_REPRESENTATION(DetectedLine, 1, a, b, support, closest)
};

/// A landmark: a line junction (type L/T/X), the centre circle's centre, a
/// penalty mark or a goal post's foot.
enum class LandmarkKind : std::uint8_t { l_corner = 0, t_corner = 1, x_corner = 2, centre_circle = 3, penalty_mark = 4, goal_post = 5 };

struct DetectedLandmark {
  LandmarkKind kind = LandmarkKind::l_corner;
  RobotPoint position;
  float direction = 0;  // corners: as core::FieldCorner's direction, in the robot frame
  float score = 0;      // 0..1
  RangeBearing measurement;
  SLAT_REPRESENTATION(DetectedLandmark, 1, kind, position, direction, score, measurement)
};

struct DetectedRobot {
  RobotPoint position;  // its centre on the ground: the feet's front edge, foot_offset_mm farther along the ray
  std::uint16_t u0 = 0, v0 = 0, u1 = 0, v1 = 0;  // box in the image, down to the feet
  std::uint8_t team = 0;  // 0 unknown, else the jersey's team
  float score = 0;        // 0..1
  RangeBearing measurement;
  SLAT_REPRESENTATION(DetectedRobot, 1, position, u0, v0, u1, v1, team, score, measurement)
};

struct DetectedBall {
  std::uint8_t valid = 0;
  RobotPoint position;  // centre, on the ground
  Pixel pixel;
  float radius_px = 0;
  float score = 0;
  RangeBearing measurement;
  SLAT_REPRESENTATION(DetectedBall, 1, valid, position, pixel, radius_px, score, measurement)
};

struct Detections {
  static constexpr std::size_t kMaxLines = 16;
  static constexpr std::size_t kMaxLandmarks = 24;
  static constexpr std::size_t kMaxRobots = 10;
  std::uint32_t line_count = 0;
  std::array<DetectedLine, kMaxLines> lines{};
  std::uint32_t landmark_count = 0;
  std::array<DetectedLandmark, kMaxLandmarks> landmarks{};
  std::uint32_t robot_count = 0;
  std::array<DetectedRobot, kMaxRobots> robots{};
  DetectedBall ball;
  SLAT_REPRESENTATION(Detections, 1, line_count, lines, landmark_count, landmarks, robot_count, robots, ball)
};

}  // namespace slat::perception

SLAT_SHM_SCHEMA_ELSEWHERE(slat::perception::CameraMatrix);
SLAT_SHM_SCHEMA_ELSEWHERE(slat::perception::FieldBoundary);
SLAT_SHM_SCHEMA_ELSEWHERE(slat::perception::LineCandidates);
SLAT_SHM_SCHEMA_ELSEWHERE(slat::perception::MovingObjectCandidates);
SLAT_SHM_SCHEMA_ELSEWHERE(slat::perception::Detections);
