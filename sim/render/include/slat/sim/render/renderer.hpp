#pragma once
// Synthetic NAO camera images: the field, goals, robots, the ball and the
// room around the carpet, drawn in YUV422 (YUYV: Y0 U Y1 V per pixel pair, as
// the NAO's cameras deliver them) into a buffer the caller owns.
//
// Geometry is exact with core's camera model (slat/core/camera.hpp): every
// ground pixel is the ray through the pixel's centre intersected with z = 0,
// and every object is projected with CameraIntrinsics::project, so a field
// point projected by perception's camera model lands on the pixel that shows
// it. Alongside the image the renderer can report the ground truth of what is
// visible (Visibility), computed from the same drawing (occlusion included).
//
// Colours are YUV triplets as the NAO delivers them (OpenCV's YUV: U ~ B - Y,
// V ~ R - Y, 128 neutral).
#include "slat/core/camera.hpp"
#include "slat/core/field.hpp"
#include "slat/core/frames.hpp"
#include "slat/core/point.hpp"
#include "slat/core/pose2d.hpp"
#include "slat/core/pose3d.hpp"
#include "slat/core/yuyv.hpp"

#include <Eigen/Core>

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <stdexcept>
#include <vector>

namespace slat::sim::render {

using core::Yuv;

/// A robot to draw. A robot is drawn standing (575 mm tall) at pose with its
/// jersey in its team's colour. visible = false leaves it out (e.g. the robot
/// whose camera this is, or a robot taken off the field).
struct RenderRobot {
  core::RobotPose pose;
  int team = 1;    ///< 1 or 2 (see RenderOptions::jerseys)
  int player = 1;  ///< 1-based player number
  bool visible = true;
};

struct RenderScene {
  std::span<const RenderRobot> robots;
  /// The ball's centre on the ground (it is drawn resting on the carpet);
  /// nullopt draws no ball.
  std::optional<core::Point2<core::FieldFrame>> ball = core::Point2<core::FieldFrame>{0.0, 0.0};
  /// Picks the sensor noise pattern (same number, same noise).
  std::uint64_t frame_number = 0;
  /// The head's yaw rate in the field (rad/s): horizontal motion blur of
  /// |turn_rate| * exposure * fx pixels.
  double turn_rate_rad_s = 0.0;
};

/// Where the camera is: its intrinsics and its pose in the field.
struct CameraView {
  core::CameraIntrinsics intrinsics;
  core::Pose3D<core::FieldFrame, core::CameraFrame> camera_in_field;

  /// A robot's camera: its pose on the field composed with the camera's
  /// extrinsics in the robot frame.
  static CameraView of_robot(const core::RobotPose& robot, const core::CameraModel& camera) {
    return {camera.intrinsics(), core::lift(robot) * camera.extrinsics()};
  }
};

struct RenderOptions {
  // Colours (YUV). The defaults are measured on real NAO v6 images of an SPL
  // carpet under mixed daylight (docs/renders/README.md).
  Yuv carpet{128, 101, 113};
  Yuv line{248, 127, 127};
  Yuv floor{118, 126, 134};       ///< beyond the carpet
  Yuv robot_body{206, 128, 128};  ///< the NAO's white shell
  Yuv robot_joints{96, 130, 126}; ///< its grey parts
  Yuv goal{236, 127, 128};
  Yuv net{190, 128, 128};
  Yuv ball_white{230, 127, 128};
  Yuv ball_black{30, 128, 128};
  /// Jersey of team t is jerseys[(t - 1) mod size]: team 1 blue, team 2 red.
  std::vector<Yuv> jerseys{Yuv{72, 188, 100}, Yuv{84, 104, 216}};

  bool texture = true;       ///< carpet grain (and wall/floor texture)
  bool uneven_light = true;  ///< slow brightness variation and sun patches on the ground
  bool vignetting = true;    ///< darker image corners
  bool noise = true;         ///< sensor noise
  double noise_sigma = 3.5;  ///< of Y; chroma gets half
  bool clutter = true;       ///< walls, people and boxes around the carpet
  double exposure_s = 0.015; ///< for the motion blur
  double room_margin_mm = 2500.0;  ///< walls this far beyond the carpet
  double wall_height_mm = 3000.0;
  std::uint32_t seed = 1;  ///< texture, light patches and clutter layout
  std::size_t max_line_points = 200;
};

// --- ground truth -----------------------------------------------------------

struct ImageBox {
  int u0 = 0, v0 = 0, u1 = 0, v1 = 0;  ///< inclusive pixel bounds
  bool contains(double u, double v) const { return u >= u0 && u <= u1 && v >= v0 && v <= v1; }
};

struct VisibleRobot {
  int team = 0;
  int player = 0;
  ImageBox box;                          ///< of its visible pixels
  core::Point2<core::FieldFrame> ground_point;  ///< the robot's ground centre
  std::optional<Eigen::Vector2d> ground_pixel;  ///< its projection (if in front)
  bool ground_point_in_image = false;
  /// Visible pixels / pixels it would cover with nothing in front of it and
  /// an unbounded image (so cut by the image border counts as hidden).
  double visible_fraction = 0.0;
  std::size_t pixel_count = 0;
};

struct VisibleBall {
  Eigen::Vector2d centre;  ///< projection of the ball's centre
  double radius_px = 0.0;
  core::Point2<core::FieldFrame> position;
  double visible_fraction = 0.0;  ///< visible pixels / pi r^2
};

struct LinePoint {
  core::Point2<core::FieldFrame> field;  ///< on a line's (or the circle's) centre
  Eigen::Vector2d pixel;
};

enum class LandmarkType { LCorner, TCorner, XCorner, CentreCircle, PenaltyMark, GoalPost };

struct VisibleLandmark {
  LandmarkType type;
  core::Point2<core::FieldFrame> position;  ///< corner / mark / circle centre / post base
  double direction = 0.0;                    ///< corners: as core::FieldCorner::direction
  std::optional<Eigen::Vector2d> pixel;      ///< projection of position (if in front)
  bool pixel_in_image = false;
};

/// What the camera sees, from the same drawing as the image. A ground feature
/// counts as visible when its pixel is in the image and shows the ground (no
/// object in front); the centre circle when any of its line is visible; a
/// goal post when any pixel of it is.
struct Visibility {
  std::vector<VisibleRobot> robots;
  std::optional<VisibleBall> ball;
  std::vector<LinePoint> line_points;  ///< at most RenderOptions::max_line_points, evenly spread
  std::vector<VisibleLandmark> landmarks;
};

using core::yuyv_size;

/// Thrown for a buffer of the wrong size or an unusable view; the message
/// names the expected and the given sizes.
class RenderError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

class Renderer {
 public:
  /// Precomputes the ground (lines, carpet grain, light), the room and the
  /// goals; takes some tens of milliseconds.
  explicit Renderer(const core::FieldModel& field, RenderOptions options = {});
  ~Renderer();
  Renderer(Renderer&&) noexcept;
  Renderer& operator=(Renderer&&) noexcept;
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  const RenderOptions& options() const;
  const core::FieldModel& field() const;

  /// Draws the scene as seen by the camera into yuyv, which must hold
  /// yuyv_size(width, height) bytes (width even); otherwise throws RenderError
  /// and leaves the buffer alone. If truth is given it is filled with what is
  /// visible. Not thread-safe (one Renderer per thread).
  void render(const RenderScene& scene, const CameraView& view, std::span<std::uint8_t> yuyv,
              Visibility* truth = nullptr);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace slat::sim::render
