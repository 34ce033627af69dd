#pragma once
// The renderer's insides, shared by its source files (not installed):
//
//   renderer.cpp      the frame: checks, objects far to near, then the sensor
//   ground_tables.cpp line coverage, carpet grain and light over the room
//   background.cpp    per pixel: carpet and lines, floor, walls, ceiling
//   solids.cpp        convex solids (boxes, prisms), lit from above
//   projection.cpp    camera-frame polygons clipped and filled
//   robots.cpp        the NAOs as boxes in their jerseys
//   ball.cpp          the ball with its black patches
//   goals.cpp         posts, crossbars, the nets' frames and mesh
//   room.cpp          walls, ceiling, people and boxes around the carpet
//   sensor.cpp        motion blur, vignetting, demosaicing, noise, YUYV
//   truth.cpp         what is visible, from the id buffer
#include "slat/sim/render/renderer.hpp"

#include <opencv2/core.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <optional>
#include <random>
#include <utility>
#include <vector>

// The types Renderer::Impl holds are not in an anonymous namespace: a class
// of external linkage may not have members of internal-linkage types
// (-Wsubobject-linkage in the unity build).
namespace slat::sim::render::detail {

using core::FieldFrame;
using Vec3 = Eigen::Vector3d;
using P2 = core::Point2<FieldFrame>;

// --- ids in the id buffer ------------------------------------------------------
inline constexpr std::uint8_t kIdGround = 0;
inline constexpr int kMaxRobots = 190;  // robot i has id 1 + i
inline constexpr std::uint8_t kIdBall = 200;
inline constexpr std::uint8_t kIdPost0 = 201;  // .. 204, in FieldModel::goal_posts() order
inline constexpr std::uint8_t kIdGoal = 205;
inline constexpr std::uint8_t kIdClutter = 206;

// --- tables ---------------------------------------------------------------------
inline constexpr double kLineRes = 5.0;    // mm per texel of the line coverage table
inline constexpr double kTexRes = 2.5;     // carpet grain
inline constexpr int kTexSize = 1024;      // grain tile side (power of two)
inline constexpr int kLineLevels = 4;      // line coverage at 5, 10, 20, 40 mm
inline constexpr double kLightRes = 20.0;  // light table
inline constexpr double kWallRes = 100.0;  // wall and ceiling cells
inline constexpr double kNear = 5.0;       // near plane (mm in front of the optical centre)
inline constexpr int kShift = 4;           // fixed-point bits for OpenCV's polygon fill
inline constexpr double kScale = 1 << kShift;
inline constexpr std::size_t kNoiseSize = std::size_t{1} << 21;

inline std::uint8_t sat(int v) { return static_cast<std::uint8_t>(std::clamp(v, 0, 255)); }
inline std::uint8_t sat(double v) { return sat(static_cast<int>(std::lround(v))); }

inline bool is_greenish(const Yuv& c) { return c.u < 122 && c.v < 122; }

inline Yuv shade(const Yuv& c, double f) {
  return {sat(c.y * f), sat(128.0 + (c.u - 128.0) * std::min(1.0, f)),
          sat(128.0 + (c.v - 128.0) * std::min(1.0, f))};
}

// A convex polyhedron in field coordinates, drawn face by face with back faces
// culled (so its own faces never overlap).
struct Solid {
  struct Face {
    std::vector<int> idx;
    Vec3 normal;
    Yuv colour;
  };
  std::vector<Vec3> verts;
  std::vector<Face> faces;
  Vec3 centre = Vec3::Zero();
  std::uint8_t id = kIdGround;
};

struct Wall {
  // Cells along the wall (kWallRes) by height (kWallRes).
  cv::Mat cells;  // CV_8UC3
};

struct Polygon {
  std::array<Vec3, 16> p;  // camera frame
  int n = 0;
};

/// A box of half extents h, placed by pose (local -> field). face_colours may
/// override the colour of the +x face (the front).
Solid make_box(const Eigen::Isometry3d& pose, const Vec3& h, const Yuv& colour, std::uint8_t id,
               std::optional<Yuv> front = std::nullopt);

/// A prism approximating a cylinder of the given radius along the local z
/// axis from -half_length to +half_length.
Solid make_cylinder(const Eigen::Isometry3d& pose, double radius, double half_length, int sides,
                    const Yuv& colour, std::uint8_t id);

inline Eigen::Isometry3d placed(const Eigen::Isometry3d& base, double x, double y, double z) {
  return base * Eigen::Translation3d(x, y, z);
}

/// A NAO standing at pose: white shell, grey joints, the jersey on the torso.
void add_robot(std::vector<Solid>& out, const core::RobotPose& pose, const Yuv& body,
               const Yuv& joints, const Yuv& jersey, std::uint8_t id);

/// Clips a polygon (camera frame) to x >= kNear.
Polygon clip_near(const Polygon& in);

// Deterministic smooth noise in [-1, 1] on a coarse grid, upsampled.
cv::Mat smooth_noise(int rows, int cols, int coarse, std::mt19937& rng);

}  // namespace slat::sim::render::detail

namespace slat::sim::render {

struct Renderer::Impl {
  using Vec3 = detail::Vec3;
  using P2 = detail::P2;
  using Solid = detail::Solid;
  using Polygon = detail::Polygon;

  core::FieldModel field;
  RenderOptions opt;

  // The room: walls at x0, x1, y0, y1; the carpet inside.
  double rx0 = 0, rx1 = 0, ry0 = 0, ry1 = 0;
  core::FieldRect carpet{};

  // Line coverage over the carpet (0..255); level l averages 2^l x 2^l
  // texels of level 0 (for far pixels, whose footprint covers that much).
  int line_w = 0, line_h = 0;
  std::vector<std::uint8_t> line_cov;
  std::array<cv::Mat, detail::kLineLevels> line_levels;
  // Whether any texel of a 2^kAnyShift square has a line: most ground pixels
  // need no look-up in the (large) coverage table.
  static constexpr int kAnyShift = detail::kLineLevels - 1;
  std::vector<std::uint8_t> line_any;
  // Carpet grain tiles (Y offsets), level l blurred for a pixel footprint of
  // about 2^l texels (so that far carpet does not alias into speckle).
  static constexpr int kGrainLevels = 5;
  std::array<std::vector<std::int8_t>, kGrainLevels> grain;
  // Light gain over the room, 128 = 1.
  int light_w = 0, light_h = 0;
  std::vector<std::uint8_t> light;
  // Walls: x = rx0 (along y), x = rx1, y = ry0 (along x), y = ry1; ceiling.
  std::array<detail::Wall, 4> walls;
  cv::Mat ceiling;  // CV_8UC3 cells over the room

  std::vector<Solid> statics;  // goals and clutter
  struct NetLine {
    Vec3 a, b;
  };
  struct NetPanel {
    std::vector<NetLine> lines;
    Vec3 centre;
  };
  std::vector<NetPanel> nets;

  struct LineSample {
    P2 p;
    bool circle;
  };
  std::vector<LineSample> line_samples;

  std::vector<std::int8_t> noise;

  // Per-frame scratch.
  cv::Mat img;    // CV_8UC3 Y, U, V
  cv::Mat ids;    // CV_8UC1
  cv::Mat mask;   // scratch for full robot areas, all zero between uses
  int mask_dirty_x0 = 0, mask_dirty_y0 = 0, mask_dirty_x1 = 0, mask_dirty_y1 = 0;
  cv::Mat vignette;  // CV_16U gain * 256, per size
  std::vector<Solid> dynamic;

  // Camera of the current frame.
  Eigen::Matrix3d r_cf;  // field -> camera
  Vec3 t_field;          // camera position in field
  core::CameraIntrinsics k;
  bool want_ids = false;

  Impl(const core::FieldModel& f, RenderOptions o);

  // --- precomputation (ground_tables.cpp, room.cpp, goals.cpp, sensor.cpp, truth.cpp)

  void cover(int ix, int iy, double d, double half_width);
  template <class Distance>
  void paint(double x0, double x1, double y0, double y1, double half_width, Distance dist);
  void build_lines();
  void build_grain(std::mt19937& rng);
  void build_light(std::mt19937& rng);
  Yuv palette_colour(std::mt19937& rng);
  void build_room(std::mt19937& rng);
  void build_goals();
  void build_clutter(std::mt19937& rng);
  void build_line_samples();
  void build_noise(std::mt19937& rng);

  // --- per frame ------------------------------------------------------------------

  Vec3 to_camera(const Vec3& p) const { return r_cf * (p - t_field); }

  std::optional<Eigen::Vector2d> project(const Vec3& field_point) const {
    return k.project(core::Point3<core::CameraFrame>(to_camera(field_point)));
  }

  cv::Point fixed(const Vec3& pc) const {
    const double u = k.cx - k.fx * pc.y() / pc.x();
    const double v = k.cy - k.fy * pc.z() / pc.x();
    // Keep far off-screen vertices within int range (the fill clips anyway).
    constexpr double lim = 1.0e8;
    return {static_cast<int>(std::lround(std::clamp(u * detail::kScale, -lim, lim))),
            static_cast<int>(std::lround(std::clamp(v * detail::kScale, -lim, lim)))};
  }

  /// Projects a camera-frame polygon (clipped to the near plane) into pts.
  int project_polygon(const Polygon& poly, std::array<cv::Point, 16>& pts) const;
  void draw_solid(const Solid& s, cv::Mat* only_mask = nullptr, cv::Point offset = {});
  void draw_net(const NetPanel& p);

  struct BallDraw {
    Vec3 centre;
    double radius_px = 0.0;
    Eigen::Vector2d pixel;
    bool drawn = false;
  };
  BallDraw draw_ball(const P2& ball);

  struct Backdrop;  // background.cpp
  void draw_background();

  /// The scene's robots as solids in dynamic; per robot its [first, last) there.
  using RobotSolids = std::vector<std::pair<std::size_t, std::size_t>>;
  RobotSolids add_robots(const RenderScene& scene);
  /// Everything but the background, far to near.
  BallDraw draw_objects(const RenderScene& scene);

  void motion_blur(double turn_rate_rad_s);
  const cv::Mat& vignette_for(int w, int h);
  void pack(std::span<std::uint8_t> yuyv, std::uint64_t frame);

  /// Pixel count and bounding box of each id in the id buffer.
  struct IdCounts {
    std::array<std::size_t, 256> count{};
    std::array<ImageBox, 256> box{};
  };
  IdCounts count_ids() const;
  /// The pixels robot i's solids would cover drawn alone (on a canvas three
  /// images wide and high, so the image border hides none of them).
  std::size_t full_area(const RobotSolids& robot_solids, std::size_t i);
  /// Whether the ground point's pixel is in the image and shows the ground.
  bool ground_visible(const P2& p, Eigen::Vector2d* pixel) const;
  void fill_truth(const RenderScene& scene, const RobotSolids& robot_solids, const BallDraw& ball,
                  Visibility& truth);
  void visible_robots(const RenderScene& scene, const RobotSolids& robot_solids, const IdCounts& ids_seen,
                      Visibility& truth);
  void visible_ground(const IdCounts& ids_seen, Visibility& truth) const;

  void render(const RenderScene& scene, const CameraView& view, std::span<std::uint8_t> yuyv,
              Visibility* truth);
};

}  // namespace slat::sim::render
