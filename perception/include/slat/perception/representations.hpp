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
  static constexpr std::string_view kTypeName = "Pixel";
  static constexpr std::uint32_t kSchemaVersion = 1;
  float u = 0;
  float v = 0;
  static constexpr auto fields() {
    return std::tuple{shm::field("u", &Pixel::u), shm::field("v", &Pixel::v)};
  }
};

/// The camera at the frame's time: intrinsics and the pose in the robot's
/// ground frame (from the kinematic chain with the motion board's head
/// angles and torso, interpolated to the frame's stamp).
struct CameraMatrix {
  static constexpr std::string_view kTypeName = "CameraMatrix";
  static constexpr std::uint32_t kSchemaVersion = 1;
  std::uint16_t width = 0;
  std::uint16_t height = 0;
  double fx = 0, fy = 0, cx = 0, cy = 0;
  core::Pose3D<core::RobotFrame, core::CameraFrame> extrinsics;
  float horizon_v_left = 0;   // image row of the horizon at u = 0
  float horizon_v_right = 0;  // and at u = width - 1
  static constexpr auto fields() {
    using S = CameraMatrix;
    return std::tuple{shm::field("width", &S::width),   shm::field("height", &S::height),
                      shm::field("fx", &S::fx),         shm::field("fy", &S::fy),
                      shm::field("cx", &S::cx),         shm::field("cy", &S::cy),
                      shm::field("extrinsics", &S::extrinsics),
                      shm::field("horizon_v_left", &S::horizon_v_left),
                      shm::field("horizon_v_right", &S::horizon_v_right)};
  }
};

/// The lower edge of the field as seen: per scan column the first row that
/// is field (everything above it is ignored).
struct FieldBoundary {
  static constexpr std::string_view kTypeName = "FieldBoundary";
  static constexpr std::uint32_t kSchemaVersion = 1;
  static constexpr std::size_t kMaxPoints = 80;
  std::uint8_t valid = 0;  // 0: no field in view
  std::uint32_t count = 0;
  std::array<Pixel, kMaxPoints> points{};  // (u, v), u increasing
  static constexpr auto fields() {
    using S = FieldBoundary;
    return std::tuple{shm::field("valid", &S::valid), shm::field("count", &S::count),
                      shm::field("points", &S::points)};
  }
};

/// A white pixel run below the field boundary whose width projected on the
/// ground is that of a field line (c_SO of the thesis).
struct LinePoint {
  // pixel: the run's centre in the frame (px). ground: that pixel projected
  // on the ground plane with the camera model at the frame's time, in the
  // robot's ground frame (mm), as the keyframe gate and detection use it.
  static constexpr std::string_view kTypeName = "LinePoint";
  static constexpr std::uint32_t kSchemaVersion = 1;
  Pixel pixel;        // centre of the run
  RobotPoint ground;  // its projection on the ground
  static constexpr auto fields() {
    return std::tuple{shm::field("pixel", &LinePoint::pixel), shm::field("ground", &LinePoint::ground)};
  }
};

/// The line points of one frame: at most kMax, subsampled evenly over the
/// scans when more were found (so they spread over the whole image).
struct LineCandidates {
  static constexpr std::string_view kTypeName = "LineCandidates";
  static constexpr std::uint32_t kSchemaVersion = 1;
  static constexpr std::size_t kMax = 400;
  std::uint32_t count = 0;
  std::array<LinePoint, kMax> points{};
  static constexpr auto fields() {
    return std::tuple{shm::field("count", &LineCandidates::count),
                      shm::field("points", &LineCandidates::points)};
  }
};

/// A non-green, not line-shaped region below or cutting the field boundary
/// (c_MO of the thesis): a robot, the ball, a goal post, or clutter.
struct MovingObjectCandidate {
  static constexpr std::string_view kTypeName = "MovingObjectCandidate";
  static constexpr std::uint32_t kSchemaVersion = 1;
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
  static constexpr auto fields() {
    using S = MovingObjectCandidate;
    return std::tuple{shm::field("u0", &S::u0),         shm::field("v0", &S::v0),
                      shm::field("u1", &S::u1),         shm::field("v1", &S::v1),
                      shm::field("foot", &S::foot),     shm::field("ground", &S::ground),
                      shm::field("ground_valid", &S::ground_valid),
                      shm::field("cuts_boundary", &S::cuts_boundary),
                      shm::field("pixel_count", &S::pixel_count),
                      shm::field("white_share", &S::white_share),
                      shm::field("black_share", &S::black_share)};
  }
};

struct MovingObjectCandidates {
  static constexpr std::string_view kTypeName = "MovingObjectCandidates";
  static constexpr std::uint32_t kSchemaVersion = 1;
  static constexpr std::size_t kMax = 16;
  std::uint32_t count = 0;
  std::array<MovingObjectCandidate, kMax> candidates{};
  static constexpr auto fields() {
    return std::tuple{shm::field("count", &MovingObjectCandidates::count),
                      shm::field("candidates", &MovingObjectCandidates::candidates)};
  }
};

/// A measurement as the filter takes it: range and bearing in the robot's
/// own frame, with their covariance (growing with distance).
struct RangeBearing {
  static constexpr std::string_view kTypeName = "RangeBearing";
  static constexpr std::uint32_t kSchemaVersion = 1;
  float range_mm = 0;
  float bearing_rad = 0;
  float var_range = 0;     // mm^2
  float var_bearing = 0;   // rad^2
  float cov_range_bearing = 0;
  static constexpr auto fields() {
    using S = RangeBearing;
    return std::tuple{shm::field("range_mm", &S::range_mm), shm::field("bearing_rad", &S::bearing_rad),
                      shm::field("var_range", &S::var_range), shm::field("var_bearing", &S::var_bearing),
                      shm::field("cov_range_bearing", &S::cov_range_bearing)};
  }
};

struct DetectedLine {
  static constexpr std::string_view kTypeName = "DetectedLine";
  static constexpr std::uint32_t kSchemaVersion = 1;
  RobotPoint a;
  RobotPoint b;
  std::uint32_t support = 0;  // candidate points on it
  RangeBearing closest;       // of the line's point nearest to the robot
  static constexpr auto fields() {
    using S = DetectedLine;
    return std::tuple{shm::field("a", &S::a), shm::field("b", &S::b),
                      shm::field("support", &S::support), shm::field("closest", &S::closest)};
  }
};

/// A landmark: a line junction (type L/T/X), the centre circle's centre, a
/// penalty mark or a goal post's foot.
enum class LandmarkKind : std::uint8_t { l_corner = 0, t_corner = 1, x_corner = 2, centre_circle = 3, penalty_mark = 4, goal_post = 5 };

struct DetectedLandmark {
  static constexpr std::string_view kTypeName = "DetectedLandmark";
  static constexpr std::uint32_t kSchemaVersion = 1;
  LandmarkKind kind = LandmarkKind::l_corner;
  RobotPoint position;
  float direction = 0;  // corners: as core::FieldCorner's direction, in the robot frame
  float score = 0;      // 0..1
  RangeBearing measurement;
  static constexpr auto fields() {
    using S = DetectedLandmark;
    return std::tuple{shm::field("kind", &S::kind), shm::field("position", &S::position),
                      shm::field("direction", &S::direction), shm::field("score", &S::score),
                      shm::field("measurement", &S::measurement)};
  }
};

struct DetectedRobot {
  static constexpr std::string_view kTypeName = "DetectedRobot";
  static constexpr std::uint32_t kSchemaVersion = 1;
  RobotPoint position;  // its centre on the ground: the feet's front edge, foot_offset_mm farther along the ray
  std::uint16_t u0 = 0, v0 = 0, u1 = 0, v1 = 0;  // box in the image, down to the feet
  std::uint8_t team = 0;  // 0 unknown, else the jersey's team
  float score = 0;        // 0..1
  RangeBearing measurement;
  static constexpr auto fields() {
    using S = DetectedRobot;
    return std::tuple{shm::field("position", &S::position), shm::field("u0", &S::u0),
                      shm::field("v0", &S::v0),             shm::field("u1", &S::u1),
                      shm::field("v1", &S::v1),             shm::field("team", &S::team),
                      shm::field("score", &S::score),       shm::field("measurement", &S::measurement)};
  }
};

struct DetectedBall {
  static constexpr std::string_view kTypeName = "DetectedBall";
  static constexpr std::uint32_t kSchemaVersion = 1;
  std::uint8_t valid = 0;
  RobotPoint position;  // centre, on the ground
  Pixel pixel;
  float radius_px = 0;
  float score = 0;
  RangeBearing measurement;
  static constexpr auto fields() {
    using S = DetectedBall;
    return std::tuple{shm::field("valid", &S::valid),   shm::field("position", &S::position),
                      shm::field("pixel", &S::pixel),   shm::field("radius_px", &S::radius_px),
                      shm::field("score", &S::score),   shm::field("measurement", &S::measurement)};
  }
};

struct Detections {
  static constexpr std::string_view kTypeName = "Detections";
  static constexpr std::uint32_t kSchemaVersion = 1;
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
  static constexpr auto fields() {
    using S = Detections;
    return std::tuple{shm::field("line_count", &S::line_count), shm::field("lines", &S::lines),
                      shm::field("landmark_count", &S::landmark_count),
                      shm::field("landmarks", &S::landmarks),
                      shm::field("robot_count", &S::robot_count), shm::field("robots", &S::robots),
                      shm::field("ball", &S::ball)};
  }
};

}  // namespace slat::perception

SLAT_SHM_SCHEMA_ELSEWHERE(slat::perception::CameraMatrix);
SLAT_SHM_SCHEMA_ELSEWHERE(slat::perception::FieldBoundary);
SLAT_SHM_SCHEMA_ELSEWHERE(slat::perception::LineCandidates);
SLAT_SHM_SCHEMA_ELSEWHERE(slat::perception::MovingObjectCandidates);
SLAT_SHM_SCHEMA_ELSEWHERE(slat::perception::Detections);
