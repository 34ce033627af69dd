#include "slat/sim/render/renderer.hpp"

#include "slat/core/angle.hpp"

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <utility>

namespace slat::sim::render {

namespace {

using core::FieldFrame;
using Vec3 = Eigen::Vector3d;
using P2 = core::Point2<FieldFrame>;

// --- ids in the id buffer ------------------------------------------------------
constexpr std::uint8_t kIdGround = 0;
constexpr int kMaxRobots = 190;  // robot i has id 1 + i
constexpr std::uint8_t kIdBall = 200;
constexpr std::uint8_t kIdPost0 = 201;  // .. 204, in FieldModel::goal_posts() order
constexpr std::uint8_t kIdGoal = 205;
constexpr std::uint8_t kIdClutter = 206;

// --- tables ---------------------------------------------------------------------
constexpr double kLineRes = 5.0;    // mm per texel of the line coverage table
constexpr double kTexRes = 2.5;     // carpet grain
constexpr int kTexSize = 1024;      // grain tile side (power of two)
constexpr int kLineLevels = 4;      // line coverage at 5, 10, 20, 40 mm
constexpr double kLightRes = 20.0;  // light table
constexpr double kWallRes = 100.0;  // wall and ceiling cells
constexpr double kNear = 5.0;       // near plane (mm in front of the optical centre)
constexpr int kShift = 4;           // fixed-point bits for OpenCV's polygon fill
constexpr double kScale = 1 << kShift;
constexpr std::size_t kNoiseSize = std::size_t{1} << 21;

std::uint8_t sat(int v) { return static_cast<std::uint8_t>(std::clamp(v, 0, 255)); }
std::uint8_t sat(double v) { return sat(static_cast<int>(std::lround(v))); }

bool is_greenish(const Yuv& c) { return c.u < 122 && c.v < 122; }

Yuv shade(const Yuv& c, double f) {
  return {sat(c.y * f), sat(128.0 + (c.u - 128.0) * std::min(1.0, f)),
          sat(128.0 + (c.v - 128.0) * std::min(1.0, f))};
}

}  // namespace

// The types Renderer::Impl holds are not in the anonymous namespace: a class
// of external linkage may not have members of internal-linkage types
// (-Wsubobject-linkage in the unity build).
namespace detail {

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

}  // namespace detail

using detail::Solid;
using detail::Wall;

namespace {

const Vec3 kLight = Vec3(-0.35, 0.25, 1.0).normalized();

Yuv lit(const Yuv& c, const Vec3& n) { return shade(c, 0.74 + 0.3 * std::max(0.0, n.dot(kLight))); }

/// A box of half extents h, placed by pose (local -> field). face_colours may
/// override the colour of the +x face (the front).
Solid make_box(const Eigen::Isometry3d& pose, const Vec3& h, const Yuv& colour, std::uint8_t id,
               std::optional<Yuv> front = std::nullopt) {
  Solid s;
  s.id = id;
  for (int i = 0; i < 8; ++i) {
    const Vec3 local((i & 1) ? h.x() : -h.x(), (i & 2) ? h.y() : -h.y(), (i & 4) ? h.z() : -h.z());
    s.verts.push_back(pose * local);
  }
  s.centre = pose.translation();
  const Eigen::Matrix3d r = pose.linear();
  // Faces with outward normals; vertex order around each face.
  const std::array<std::pair<std::array<int, 4>, Vec3>, 6> faces = {{
      {{1, 3, 7, 5}, Vec3::UnitX()},
      {{0, 4, 6, 2}, -Vec3::UnitX()},
      {{2, 6, 7, 3}, Vec3::UnitY()},
      {{0, 1, 5, 4}, -Vec3::UnitY()},
      {{4, 5, 7, 6}, Vec3::UnitZ()},
      {{0, 2, 3, 1}, -Vec3::UnitZ()},
  }};
  for (std::size_t f = 0; f < faces.size(); ++f) {
    const Vec3 n = r * faces[f].second;
    const Yuv c = (f == 0 && front) ? *front : colour;
    s.faces.push_back({{faces[f].first.begin(), faces[f].first.end()}, n, lit(c, n)});
  }
  return s;
}

/// A prism approximating a cylinder of the given radius along the local z
/// axis from -half_length to +half_length.
Solid make_cylinder(const Eigen::Isometry3d& pose, double radius, double half_length, int sides,
                    const Yuv& colour, std::uint8_t id) {
  Solid s;
  s.id = id;
  s.centre = pose.translation();
  const Eigen::Matrix3d r = pose.linear();
  // Circumscribe so that the prism is never thinner than the cylinder.
  const double rr = radius / std::cos(core::kPi / sides);
  for (int i = 0; i < sides; ++i) {
    const double a = 2.0 * core::kPi * (i + 0.5) / sides;
    s.verts.push_back(pose * Vec3(rr * std::cos(a), rr * std::sin(a), -half_length));
    s.verts.push_back(pose * Vec3(rr * std::cos(a), rr * std::sin(a), half_length));
  }
  for (int i = 0; i < sides; ++i) {
    const int j = (i + 1) % sides;
    const double a = 2.0 * core::kPi * (i + 1.0) / sides;
    const Vec3 n = r * Vec3(std::cos(a), std::sin(a), 0.0);
    s.faces.push_back({{2 * i, 2 * j, 2 * j + 1, 2 * i + 1}, n, lit(colour, n)});
  }
  Solid::Face top{{}, r * Vec3::UnitZ(), lit(colour, r * Vec3::UnitZ())};
  Solid::Face bottom{{}, -(r * Vec3::UnitZ()), lit(colour, -(r * Vec3::UnitZ()))};
  for (int i = 0; i < sides; ++i) {
    top.idx.push_back(2 * i + 1);
    bottom.idx.push_back(2 * (sides - 1 - i));
  }
  s.faces.push_back(std::move(top));
  s.faces.push_back(std::move(bottom));
  return s;
}

Eigen::Isometry3d placed(const Eigen::Isometry3d& base, double x, double y, double z) {
  return base * Eigen::Translation3d(x, y, z);
}

/// A NAO standing at pose: white shell, grey joints, the jersey on the torso.
void add_robot(std::vector<Solid>& out, const core::RobotPose& pose, const Yuv& body,
               const Yuv& joints, const Yuv& jersey, std::uint8_t id) {
  const Eigen::Isometry3d base = core::lift(pose).to_isometry();
  for (const double side : {-1.0, 1.0}) {
    const double y = 50.0 * side;
    out.push_back(make_box(placed(base, 20, y, 20), {80, 44, 20}, body, id));        // foot
    out.push_back(make_box(placed(base, 0, y, 125), {40, 38, 85}, body, id));        // shin
    out.push_back(make_box(placed(base, 8, y, 225), {44, 40, 15}, joints, id));      // knee
    out.push_back(make_box(placed(base, 0, y, 290), {42, 42, 50}, body, id));        // thigh
    out.push_back(make_box(placed(base, 0, 113 * side, 450), {36, 30, 28}, body, id));  // shoulder
    out.push_back(make_box(placed(base, 0, 115 * side, 385), {30, 28, 45}, body, id));  // upper arm
    out.push_back(make_box(placed(base, 14, 115 * side, 290), {32, 26, 50}, joints, id));  // forearm
  }
  out.push_back(make_box(placed(base, 0, 0, 350), {45, 78, 22}, joints, id));   // pelvis
  out.push_back(make_box(placed(base, 0, 0, 420), {58, 85, 58}, jersey, id));   // torso + jersey
  out.push_back(make_box(placed(base, 0, 0, 484), {22, 22, 10}, joints, id));   // neck
  out.push_back(make_box(placed(base, 0, 0, 528), {60, 66, 47}, body, id,
                         Yuv{120, 130, 126}));                                  // head, grey face
}

/// A person of height ~1.7 m (legs, body, arms, head) at (x, y), facing theta.
void add_person(std::vector<Solid>& out, double x, double y, double theta, const Yuv& shirt,
                const Yuv& trousers, const Yuv& skin, double height) {
  const Eigen::Isometry3d base = core::lift(core::RobotPose(x, y, theta)).to_isometry();
  const double k = height / 1700.0;
  for (const double side : {-1.0, 1.0}) {
    out.push_back(make_box(placed(base, 0, 90 * side * k, 420 * k), Vec3(70, 70, 420) * k, trousers,
                           kIdClutter));
    out.push_back(make_box(placed(base, 0, 230 * side * k, 1130 * k), Vec3(55, 45, 300) * k, shirt,
                           kIdClutter));
  }
  out.push_back(make_box(placed(base, 0, 0, 1140 * k), Vec3(110, 180, 300) * k, shirt, kIdClutter));
  out.push_back(make_box(placed(base, 0, 0, 1560 * k), Vec3(90, 80, 115) * k, skin, kIdClutter));
}

struct Polygon {
  std::array<Vec3, 16> p;  // camera frame
  int n = 0;
};

/// Clips a polygon (camera frame) to x >= kNear.
Polygon clip_near(const Polygon& in) {
  Polygon out;
  for (int i = 0; i < in.n; ++i) {
    const Vec3& a = in.p[static_cast<std::size_t>(i)];
    const Vec3& b = in.p[static_cast<std::size_t>((i + 1) % in.n)];
    const bool ina = a.x() >= kNear;
    const bool inb = b.x() >= kNear;
    if (ina && out.n < 16) out.p[static_cast<std::size_t>(out.n++)] = a;
    if (ina != inb && out.n < 16) {
      const double s = (kNear - a.x()) / (b.x() - a.x());
      out.p[static_cast<std::size_t>(out.n++)] = a + s * (b - a);
    }
  }
  return out;
}

// Deterministic smooth noise in [-1, 1] on a coarse grid, upsampled.
cv::Mat smooth_noise(int rows, int cols, int coarse, std::mt19937& rng) {
  std::uniform_real_distribution<float> d(-1.0f, 1.0f);
  cv::Mat small(std::max(2, rows / coarse + 2), std::max(2, cols / coarse + 2), CV_32F);
  for (int r = 0; r < small.rows; ++r) {
    for (int c = 0; c < small.cols; ++c) small.at<float>(r, c) = d(rng);
  }
  cv::Mat big;
  cv::resize(small, big, cv::Size(cols, rows), 0, 0, cv::INTER_CUBIC);
  return big;
}

}  // namespace

// ---------------------------------------------------------------------------------

struct Renderer::Impl {
  core::FieldModel field;
  RenderOptions opt;

  // The room: walls at x0, x1, y0, y1; the carpet inside.
  double rx0 = 0, rx1 = 0, ry0 = 0, ry1 = 0;
  core::FieldRect carpet{};

  // Line coverage over the carpet (0..255); level l averages 2^l x 2^l
  // texels of level 0 (for far pixels, whose footprint covers that much).
  int line_w = 0, line_h = 0;
  std::vector<std::uint8_t> line_cov;
  std::array<cv::Mat, kLineLevels> line_levels;
  // Whether any texel of a 2^kAnyShift square has a line: most ground pixels
  // need no look-up in the (large) coverage table.
  static constexpr int kAnyShift = kLineLevels - 1;
  std::vector<std::uint8_t> line_any;
  // Carpet grain tiles (Y offsets), level l blurred for a pixel footprint of
  // about 2^l texels (so that far carpet does not alias into speckle).
  static constexpr int kGrainLevels = 5;
  std::array<std::vector<std::int8_t>, kGrainLevels> grain;
  // Light gain over the room, 128 = 1.
  int light_w = 0, light_h = 0;
  std::vector<std::uint8_t> light;
  // Walls: x = rx0 (along y), x = rx1, y = ry0 (along x), y = ry1; ceiling.
  std::array<Wall, 4> walls;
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

  Impl(const core::FieldModel& f, RenderOptions o) : field(f), opt(std::move(o)) {
    if (opt.jerseys.empty()) opt.jerseys = RenderOptions{}.jerseys;
    carpet = field.carpet_area();
    rx0 = carpet.x_min - opt.room_margin_mm;
    rx1 = carpet.x_max + opt.room_margin_mm;
    ry0 = carpet.y_min - opt.room_margin_mm;
    ry1 = carpet.y_max + opt.room_margin_mm;
    std::mt19937 rng(opt.seed);
    build_lines();
    build_grain(rng);
    build_light(rng);
    build_room(rng);
    build_goals();
    if (opt.clutter) build_clutter(rng);
    build_line_samples();
    std::normal_distribution<float> nd(0.0f, 1.0f);
    noise.resize(kNoiseSize);
    for (auto& n : noise) {
      n = static_cast<std::int8_t>(std::clamp(std::lround(static_cast<double>(nd(rng)) * opt.noise_sigma), -127L, 127L));
    }
  }

  // --- precomputation -------------------------------------------------------------

  void cover(int ix, int iy, double d, double half_width) {
    const double c = std::clamp((half_width - d) / kLineRes + 0.5, 0.0, 1.0);
    auto& cell = line_cov[static_cast<std::size_t>(iy) * static_cast<std::size_t>(line_w) +
                          static_cast<std::size_t>(ix)];
    cell = std::max(cell, sat(c * 255.0));
  }

  template <class Distance>
  void paint(double x0, double x1, double y0, double y1, double half_width, Distance dist) {
    const int ix0 = std::max(0, static_cast<int>(std::floor((x0 - carpet.x_min) / kLineRes)) - 1);
    const int ix1 = std::min(line_w - 1, static_cast<int>(std::ceil((x1 - carpet.x_min) / kLineRes)) + 1);
    const int iy0 = std::max(0, static_cast<int>(std::floor((y0 - carpet.y_min) / kLineRes)) - 1);
    const int iy1 = std::min(line_h - 1, static_cast<int>(std::ceil((y1 - carpet.y_min) / kLineRes)) + 1);
    for (int iy = iy0; iy <= iy1; ++iy) {
      for (int ix = ix0; ix <= ix1; ++ix) {
        const P2 p(carpet.x_min + (ix + 0.5) * kLineRes, carpet.y_min + (iy + 0.5) * kLineRes);
        cover(ix, iy, dist(p), half_width);
      }
    }
  }

  void build_lines() {
    // Multiples of 2^(levels - 1), so that every level halves exactly.
    constexpr int align = 1 << (kLineLevels - 1);
    line_w = (static_cast<int>(std::ceil((carpet.x_max - carpet.x_min) / kLineRes)) + align - 1) /
             align * align;
    line_h = (static_cast<int>(std::ceil((carpet.y_max - carpet.y_min) / kLineRes)) + align - 1) /
             align * align;
    line_cov.assign(static_cast<std::size_t>(line_w) * static_cast<std::size_t>(line_h), 0);
    const double hw = field.dimensions().line_width / 2.0;
    for (const auto& l : field.lines()) {
      const auto& s = l.segment;
      paint(std::min(s.a.x, s.b.x) - hw, std::max(s.a.x, s.b.x) + hw, std::min(s.a.y, s.b.y) - hw,
            std::max(s.a.y, s.b.y) + hw, hw, [&](const P2& p) { return s.distance_to(p); });
    }
    const auto& c = field.centre_circle();
    paint(c.centre.x - c.radius - hw, c.centre.x + c.radius + hw, c.centre.y - c.radius - hw,
          c.centre.y + c.radius + hw, hw, [&](const P2& p) { return c.distance_to(p); });
    // Penalty marks and the centre mark: crosses of two size x line_width bars.
    const double half = field.dimensions().penalty_mark_size / 2.0;
    const std::array<P2, 3> marks = {field.penalty_marks()[0], field.penalty_marks()[1],
                                     field.centre_mark()};
    for (const auto& m : marks) {
      paint(m.x - half, m.x + half, m.y - half, m.y + half, hw, [&, m = m](const P2& p) {
        // Bars with square ends: Chebyshev-style distance to each bar.
        const double dh = std::max(std::abs(p.y - m.y), std::abs(p.x - m.x) - (half - hw));
        const double dv = std::max(std::abs(p.x - m.x), std::abs(p.y - m.y) - (half - hw));
        return std::min(dh, dv);
      });
    }
    line_levels[0] = cv::Mat(line_h, line_w, CV_8U, line_cov.data());
    const int aw = line_w >> kAnyShift;
    line_any.assign(static_cast<std::size_t>(aw * (line_h >> kAnyShift)), 0);
    for (int iy = 0; iy < line_h; ++iy) {
      for (int ix = 0; ix < line_w; ++ix) {
        if (line_cov[static_cast<std::size_t>(iy * line_w + ix)] != 0) {
          line_any[static_cast<std::size_t>((iy >> kAnyShift) * aw + (ix >> kAnyShift))] = 1;
        }
      }
    }
    for (int l = 1; l < kLineLevels; ++l) {
      const cv::Mat& prev = line_levels[static_cast<std::size_t>(l - 1)];
      cv::resize(prev, line_levels[static_cast<std::size_t>(l)],
                 cv::Size(prev.cols / 2, prev.rows / 2), 0, 0, cv::INTER_AREA);
    }
  }

  void build_grain(std::mt19937& rng) {
    std::normal_distribution<float> nd(0.0f, 1.0f);
    cv::Mat g(kTexSize, kTexSize, CV_32F);
    for (int r = 0; r < kTexSize; ++r) {
      for (int c = 0; c < kTexSize; ++c) g.at<float>(r, c) = nd(rng);
    }
    cv::Scalar mean, sd;
    cv::meanStdDev(g, mean, sd);
    const double amp = opt.texture ? 16.0 : 0.0;
    // Mipmaps: level l averages 2^l x 2^l texels (its contrast falls as a
    // camera's would; partly given back, as real far carpet keeps some).
    cv::Mat m = g;
    for (int level = 0; level < kGrainLevels; ++level) {
      if (level > 0) cv::resize(m, m, cv::Size(m.cols / 2, m.rows / 2), 0, 0, cv::INTER_AREA);
      const double gain = amp * std::pow(1.4, level);
      auto& tile = grain[static_cast<std::size_t>(level)];
      tile.resize(static_cast<std::size_t>(m.rows * m.cols));
      for (int r = 0; r < m.rows; ++r) {
        for (int c = 0; c < m.cols; ++c) {
          const double v = (static_cast<double>(m.at<float>(r, c)) - mean[0]) / sd[0] * gain;
          tile[static_cast<std::size_t>(r * m.cols + c)] =
              static_cast<std::int8_t>(std::clamp(std::lround(v), -100L, 100L));
        }
      }
    }
  }

  void build_light(std::mt19937& rng) {
    light_w = static_cast<int>(std::ceil((rx1 - rx0) / kLightRes)) + 1;
    light_h = static_cast<int>(std::ceil((ry1 - ry0) / kLightRes)) + 1;
    light.assign(static_cast<std::size_t>(light_w) * static_cast<std::size_t>(light_h), 128);
    if (!opt.uneven_light) return;
    // Slow variation (lamps) of about +-10 %, and sun patches through windows:
    // long bright bands with soft edges, and a few dim shadow bands.
    const cv::Mat slow = smooth_noise(light_h, light_w, 100, rng);
    std::uniform_real_distribution<double> ud(0.0, 1.0);
    struct Band {
      double nx, ny, offset, half_width, gain;
    };
    std::vector<Band> bands;
    const double angle = core::kPi * (0.15 + 0.2 * ud(rng));
    for (int i = 0; i < 4; ++i) {
      const double off = (ud(rng) - 0.5) * 9000.0;
      bands.push_back({std::cos(angle), std::sin(angle), off, 250.0 + 350.0 * ud(rng), 1.4});
    }
    for (int i = 0; i < 3; ++i) {
      const double off = (ud(rng) - 0.5) * 9000.0;
      bands.push_back({std::cos(angle), std::sin(angle), off, 150.0 + 250.0 * ud(rng), 0.66});
    }
    for (int iy = 0; iy < light_h; ++iy) {
      for (int ix = 0; ix < light_w; ++ix) {
        const double x = rx0 + ix * kLightRes;
        const double y = ry0 + iy * kLightRes;
        double g = 0.97 + 0.09 * static_cast<double>(slow.at<float>(iy, ix));
        for (const auto& b : bands) {
          const double d = std::abs(b.nx * x + b.ny * y - b.offset);
          const double w = std::clamp((b.half_width - d) / 120.0 + 0.5, 0.0, 1.0);
          g *= 1.0 + (b.gain - 1.0) * w;
        }
        light[static_cast<std::size_t>(iy * light_w + ix)] = sat(g * 128.0);
      }
    }
  }

  Yuv palette_colour(std::mt19937& rng) {
    static const std::array<Yuv, 14> palette = {{
        {205, 122, 138}, {190, 128, 128}, {180, 142, 120}, {215, 128, 128}, {60, 150, 120},
        {30, 128, 128},  {80, 100, 200},  {190, 60, 160},  {150, 75, 185},  {120, 128, 128},
        {90, 112, 150},  {80, 170, 160},  {160, 150, 112}, {235, 128, 128},
    }};
    std::uniform_int_distribution<std::size_t> pick(0, palette.size() - 1);
    Yuv c = palette[pick(rng)];
    if (is_greenish(c)) c = {150, 128, 128};
    return c;
  }

  void build_room(std::mt19937& rng) {
    std::uniform_real_distribution<double> ud(0.0, 1.0);
    const int hcells = static_cast<int>(std::ceil(opt.wall_height_mm / kWallRes)) + 1;
    const std::array<double, 4> lengths = {ry1 - ry0, ry1 - ry0, rx1 - rx0, rx1 - rx0};
    const std::array<Yuv, 4> bases = {{{172, 124, 134}, {160, 128, 128}, {150, 138, 122}, {180, 128, 131}}};
    for (std::size_t w = 0; w < 4; ++w) {
      const int n = static_cast<int>(std::ceil(lengths[w] / kWallRes)) + 1;
      cv::Mat cells(hcells, n, CV_8UC3);
      const Yuv base = bases[(w + opt.seed) % 4];
      const cv::Mat var = smooth_noise(hcells, n, 8, rng);
      for (int r = 0; r < hcells; ++r) {
        for (int c = 0; c < n; ++c) {
          const double f = opt.texture ? 1.0 + 0.06 * static_cast<double>(var.at<float>(r, c)) : 1.0;
          const Yuv p = r < 1 ? Yuv{70, 128, 130} : shade(base, f);
          cells.at<cv::Vec3b>(r, c) = cv::Vec3b(p.y, p.u, p.v);
        }
      }
      if (opt.clutter) {
        // Posters, doors, windows and shelves.
        const int count = 14 + static_cast<int>(ud(rng) * 10);
        for (int i = 0; i < count; ++i) {
          const int cw = 4 + static_cast<int>(ud(rng) * 16);
          const int ch = 4 + static_cast<int>(ud(rng) * 14);
          const int c0 = static_cast<int>(ud(rng) * std::max(1, n - cw));
          const int r0 = 1 + static_cast<int>(ud(rng) * std::max(1, hcells - ch - 2));
          const Yuv p = palette_colour(rng);
          cv::rectangle(cells, cv::Rect(c0, r0, cw, ch), cv::Scalar(p.y, p.u, p.v), cv::FILLED);
        }
      }
      walls[w].cells = cells;
    }
    const int cw = static_cast<int>(std::ceil((rx1 - rx0) / kWallRes)) + 1;
    const int ch = static_cast<int>(std::ceil((ry1 - ry0) / kWallRes)) + 1;
    ceiling = cv::Mat(ch, cw, CV_8UC3, cv::Scalar(200, 128, 130));
    for (int c = 5; c < cw; c += 20) {
      cv::rectangle(ceiling, cv::Rect(c, 3, 2, std::max(1, ch - 6)), cv::Scalar(252, 128, 128),
                    cv::FILLED);
    }
  }

  void build_goals() {
    const auto& d = field.dimensions();
    const double r = d.goal_post_diameter / 2.0;
    const double h = d.goal_height;
    const auto& posts = field.goal_posts();
    for (std::size_t i = 0; i < posts.size(); ++i) {
      Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
      pose.translation() = Vec3(posts[i].position.x, posts[i].position.y, h / 2.0);
      statics.push_back(make_cylinder(pose, r, h / 2.0, 12, opt.goal,
                                      static_cast<std::uint8_t>(kIdPost0 + i)));
    }
    const double depth = 500.0;
    for (const double side : {-1.0, 1.0}) {
      const double px = side * posts[3].position.x;
      const double py = posts[3].position.y;
      // Crossbar: its top at the goal's height.
      Eigen::Isometry3d bar = Eigen::Isometry3d::Identity();
      bar.translation() = Vec3(px, 0.0, h - r);
      bar.linear() = core::rotation_x(core::kPi / 2);
      statics.push_back(make_cylinder(bar, r, py, 12, opt.goal, kIdGoal));
      // The net's frame: thin grey bars at the back.
      const double bx = px + side * depth;
      const Yuv frame = shade(opt.net, 0.8);
      for (const double s : {-1.0, 1.0}) {
        Eigen::Isometry3d upright = Eigen::Isometry3d::Identity();
        upright.translation() = Vec3(bx, s * py, h / 2.0);
        statics.push_back(make_cylinder(upright, 15.0, h / 2.0, 6, frame, kIdGoal));
        Eigen::Isometry3d top = Eigen::Isometry3d::Identity();
        top.translation() = Vec3((px + bx) / 2.0, s * py, h - 15.0);
        top.linear() = core::rotation_y(core::kPi / 2);
        statics.push_back(make_cylinder(top, 15.0, depth / 2.0, 6, frame, kIdGoal));
      }
      Eigen::Isometry3d back_bar = Eigen::Isometry3d::Identity();
      back_bar.translation() = Vec3(bx, 0.0, h - 15.0);
      back_bar.linear() = core::rotation_x(core::kPi / 2);
      statics.push_back(make_cylinder(back_bar, 15.0, py, 6, frame, kIdGoal));
      // Net panels as a 100 mm mesh: back, two sides, top.
      const double mesh = 100.0;
      auto panel = [&](const Vec3& o, const Vec3& e1, const Vec3& e2) {
        NetPanel p;
        const int n1 = static_cast<int>(std::round(e1.norm() / mesh));
        const int n2 = static_cast<int>(std::round(e2.norm() / mesh));
        for (int i = 0; i <= n1; ++i) {
          const Vec3 a = o + e1 * (static_cast<double>(i) / n1);
          p.lines.push_back({a, a + e2});
        }
        for (int j = 0; j <= n2; ++j) {
          const Vec3 a = o + e2 * (static_cast<double>(j) / n2);
          p.lines.push_back({a, a + e1});
        }
        p.centre = o + 0.5 * (e1 + e2);
        nets.push_back(std::move(p));
      };
      panel(Vec3(bx, -py, 0.0), Vec3(0.0, 2.0 * py, 0.0), Vec3(0.0, 0.0, h));
      panel(Vec3(px, -py, 0.0), Vec3(bx - px, 0.0, 0.0), Vec3(0.0, 0.0, h));
      panel(Vec3(px, py, 0.0), Vec3(bx - px, 0.0, 0.0), Vec3(0.0, 0.0, h));
      panel(Vec3(px, -py, h), Vec3(bx - px, 0.0, 0.0), Vec3(0.0, 2.0 * py, 0.0));
    }
  }

  void build_clutter(std::mt19937& rng) {
    std::uniform_real_distribution<double> ud(0.0, 1.0);
    static const std::array<Yuv, 5> skins = {{{170, 112, 150}, {140, 115, 150}, {100, 118, 145},
                                              {190, 115, 142}, {120, 116, 148}}};
    // Somewhere between the carpet's edge and a wall.
    auto spot = [&](double keep_off) {
      const int side = static_cast<int>(ud(rng) * 4.0);
      const double t = ud(rng);
      const double depth = keep_off + ud(rng) * (opt.room_margin_mm - 2.0 * keep_off);
      switch (side) {
        case 0: return std::pair{carpet.x_min - depth, ry0 + keep_off + t * (ry1 - ry0 - 2 * keep_off)};
        case 1: return std::pair{carpet.x_max + depth, ry0 + keep_off + t * (ry1 - ry0 - 2 * keep_off)};
        case 2: return std::pair{rx0 + keep_off + t * (rx1 - rx0 - 2 * keep_off), carpet.y_min - depth};
        default: return std::pair{rx0 + keep_off + t * (rx1 - rx0 - 2 * keep_off), carpet.y_max + depth};
      }
    };
    for (int i = 0; i < 8; ++i) {
      const auto [x, y] = spot(300.0);
      add_person(statics, x, y, ud(rng) * 2.0 * core::kPi, palette_colour(rng), palette_colour(rng),
                 skins[static_cast<std::size_t>(ud(rng) * 4.99)], 1550.0 + 350.0 * ud(rng));
    }
    for (int i = 0; i < 9; ++i) {
      const Vec3 half(150.0 + 350.0 * ud(rng), 150.0 + 350.0 * ud(rng), 150.0 + 450.0 * ud(rng));
      const auto [x, y] = spot(std::max(half.x(), half.y()) + 100.0);
      Eigen::Isometry3d pose = core::lift(core::RobotPose(x, y, ud(rng) * core::kPi)).to_isometry();
      pose.translate(Vec3(0.0, 0.0, half.z()));
      statics.push_back(make_box(pose, half, palette_colour(rng), kIdClutter));
    }
  }

  void build_line_samples() {
    constexpr double step = 50.0;
    for (const auto& l : field.lines()) {
      const double len = l.segment.length();
      const int n = std::max(1, static_cast<int>(std::round(len / step)));
      for (int i = 0; i <= n; ++i) {
        line_samples.push_back({l.segment.a + (static_cast<double>(i) / n) * (l.segment.b - l.segment.a), false});
      }
    }
    const auto& c = field.centre_circle();
    const int n = static_cast<int>(std::round(2.0 * core::kPi * c.radius / step));
    for (int i = 0; i < n; ++i) {
      const double a = 2.0 * core::kPi * i / n;
      line_samples.push_back({c.centre + c.radius * Eigen::Vector2d(std::cos(a), std::sin(a)), true});
    }
  }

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
    return {static_cast<int>(std::lround(std::clamp(u * kScale, -lim, lim))),
            static_cast<int>(std::lround(std::clamp(v * kScale, -lim, lim)))};
  }

  /// Projects a camera-frame polygon (clipped to the near plane) into pts.
  int project_polygon(const Polygon& poly, std::array<cv::Point, 16>& pts) const {
    const Polygon c = clip_near(poly);
    for (int i = 0; i < c.n; ++i) pts[static_cast<std::size_t>(i)] = fixed(c.p[static_cast<std::size_t>(i)]);
    return c.n;
  }

  void draw_solid(const Solid& s, cv::Mat* only_mask = nullptr, cv::Point offset = {}) {
    Polygon poly;
    std::array<cv::Point, 16> pts;
    for (const auto& f : s.faces) {
      // Back faces look away from the camera.
      if (f.normal.dot(t_field - s.verts[static_cast<std::size_t>(f.idx[0])]) <= 0.0) continue;
      poly.n = static_cast<int>(std::min<std::size_t>(f.idx.size(), 16));
      for (int i = 0; i < poly.n; ++i) {
        poly.p[static_cast<std::size_t>(i)] =
            to_camera(s.verts[static_cast<std::size_t>(f.idx[static_cast<std::size_t>(i)])]);
      }
      const int n = project_polygon(poly, pts);
      if (n < 3) continue;
      if (only_mask != nullptr) {
        for (int i = 0; i < n; ++i) {
          auto& q = pts[static_cast<std::size_t>(i)];
          q += offset * static_cast<int>(kScale);
          mask_dirty_x0 = std::min(mask_dirty_x0, (q.x >> kShift) - 2);
          mask_dirty_y0 = std::min(mask_dirty_y0, (q.y >> kShift) - 2);
          mask_dirty_x1 = std::max(mask_dirty_x1, (q.x >> kShift) + 2);
          mask_dirty_y1 = std::max(mask_dirty_y1, (q.y >> kShift) + 2);
        }
        cv::fillConvexPoly(*only_mask, pts.data(), n, cv::Scalar(255), cv::LINE_8, kShift);
        continue;
      }
      cv::fillConvexPoly(img, pts.data(), n, cv::Scalar(f.colour.y, f.colour.u, f.colour.v),
                         cv::LINE_8, kShift);
      if (want_ids) cv::fillConvexPoly(ids, pts.data(), n, cv::Scalar(s.id), cv::LINE_8, kShift);
    }
  }

  void draw_net(const NetPanel& p) {
    const cv::Scalar c(opt.net.y, opt.net.u, opt.net.v);
    for (const auto& l : p.lines) {
      Vec3 a = to_camera(l.a);
      Vec3 b = to_camera(l.b);
      if (a.x() < kNear && b.x() < kNear) continue;
      if (a.x() < kNear) a = a + (kNear - a.x()) / (b.x() - a.x()) * (b - a);
      if (b.x() < kNear) b = b + (kNear - b.x()) / (a.x() - b.x()) * (a - b);
      cv::line(img, fixed(a), fixed(b), c, 1, cv::LINE_8, kShift);
      if (want_ids) cv::line(ids, fixed(a), fixed(b), cv::Scalar(kIdGoal), 1, cv::LINE_8, kShift);
    }
  }

  struct BallDraw {
    Vec3 centre;
    double radius_px = 0.0;
    Eigen::Vector2d pixel;
    bool drawn = false;
  };

  BallDraw draw_ball(const P2& ball) {
    BallDraw out;
    const double r = field.dimensions().ball_diameter / 2.0;
    out.centre = Vec3(ball.x, ball.y, r);
    const Vec3 c = to_camera(out.centre);
    if (c.x() < r + kNear) return out;
    const auto px = k.project(core::Point3<core::CameraFrame>(c));
    if (!px) return out;
    const double dist = c.norm();
    // The sphere's silhouette: angular radius asin(r / d), along the mean focal length.
    const double ang = std::asin(std::min(1.0, r / dist));
    const double rad = 0.5 * (k.fx + k.fy) * std::tan(ang) * (dist / c.x());
    out.radius_px = rad;
    out.pixel = *px;
    out.drawn = true;
    if (px->x() + rad < -1 || px->y() + rad < -1 || px->x() - rad > k.width ||
        px->y() - rad > k.height) {
      return out;
    }
    const cv::Point centre(static_cast<int>(std::lround(px->x() * kScale)),
                           static_cast<int>(std::lround(px->y() * kScale)));
    const int irad = static_cast<int>(std::lround(rad * kScale));
    const Yuv w = opt.ball_white;
    cv::circle(img, centre, irad, cv::Scalar(w.y, w.u, w.v), cv::FILLED, cv::LINE_8, kShift);
    if (want_ids) cv::circle(ids, centre, irad, cv::Scalar(kIdBall), cv::FILLED, cv::LINE_8, kShift);
    // Lower half a little darker (light from above).
    const Yuv sh = shade(w, 0.82);
    cv::ellipse(img, centre + cv::Point(0, irad / 3), cv::Size(irad * 8 / 10, irad * 6 / 10), 0, 0,
                180, cv::Scalar(sh.y, sh.u, sh.v), cv::FILLED, cv::LINE_8, kShift);
    // Twelve black patches at the icosahedron's vertices, rolled with the ball.
    static const std::array<Vec3, 12> dirs = [] {
      const double g = (1.0 + std::sqrt(5.0)) / 2.0;
      std::array<Vec3, 12> d{};
      std::size_t i = 0;
      for (const double a : {-1.0, 1.0}) {
        for (const double b : {-g, g}) {
          d[i++] = Vec3(0, a, b).normalized();
          d[i++] = Vec3(a, b, 0).normalized();
          d[i++] = Vec3(b, 0, a).normalized();
        }
      }
      return d;
    }();
    const Eigen::Matrix3d roll = core::rotation_y(ball.x / r) * core::rotation_x(-ball.y / r);
    const Vec3 to_cam = (t_field - out.centre).normalized();
    const double patch = 0.36;  // angular radius of a patch
    const Yuv b = opt.ball_black;
    for (const auto& d0 : dirs) {
      const Vec3 n = roll * d0;
      const double facing = n.dot(to_cam);
      if (facing < 0.15) continue;
      const auto pp = project(out.centre + r * n);
      if (!pp) continue;
      const Eigen::Vector2d off = *pp - *px;
      const double angle = std::atan2(off.y(), off.x()) * 180.0 / core::kPi;
      const double major = rad * std::sin(patch);
      const double minor = major * facing;
      cv::ellipse(img,
                  cv::Point(static_cast<int>(std::lround(pp->x() * kScale)),
                            static_cast<int>(std::lround(pp->y() * kScale))),
                  cv::Size(std::max(1, static_cast<int>(std::lround(minor * kScale))),
                           std::max(1, static_cast<int>(std::lround(major * kScale)))),
                  angle, 0, 360, cv::Scalar(b.y, b.u, b.v), cv::FILLED, cv::LINE_8, kShift);
    }
    return out;
  }

  void draw_background() {
    const auto rcf = r_cf.transpose();  // camera -> field
    const double ifx = 1.0 / k.fx;
    const double ify = 1.0 / k.fy;
    // Ray through (u, v) in the field frame: base + u * du + v * dv.
    const Vec3 du = -rcf.col(1) * ifx;
    const Vec3 dv = -rcf.col(2) * ify;
    const Vec3 base = rcf.col(0) + rcf.col(1) * (k.cx * ifx) + rcf.col(2) * (k.cy * ify);
    const float ox = static_cast<float>(t_field.x());
    const float oy = static_cast<float>(t_field.y());
    const float oz = static_cast<float>(t_field.z());
    const float fx0 = static_cast<float>(rx0), fx1 = static_cast<float>(rx1);
    const float fy0 = static_cast<float>(ry0), fy1 = static_cast<float>(ry1);
    const float cx0 = static_cast<float>(carpet.x_min), cy0 = static_cast<float>(carpet.y_min);
    const float line_inv = static_cast<float>(1.0 / kLineRes);
    const float tex_inv = static_cast<float>(1.0 / kTexRes);
    const float light_inv = static_cast<float>(1.0 / kLightRes);
    const float wall_inv = static_cast<float>(1.0 / kWallRes);
    const float height = static_cast<float>(opt.wall_height_mm);
    const int cy_ = opt.carpet.y, cu = opt.carpet.u, cv_ = opt.carpet.v;
    const int ly = opt.line.y, lu = opt.line.u, lv = opt.line.v;
    const int floor_y = opt.floor.y, floor_u = opt.floor.u, floor_v = opt.floor.v;
    const float duxf = static_cast<float>(du.x()), duyf = static_cast<float>(du.y()),
                duzf = static_cast<float>(du.z());
    std::array<const std::uint8_t*, kLineLevels> lcs{};
    std::array<int, kLineLevels> lws{};
    const std::uint8_t* any = line_any.data();
    const int any_w = line_w >> kAnyShift;
    for (std::size_t l = 0; l < lcs.size(); ++l) {
      lcs[l] = line_levels[l].ptr<std::uint8_t>(0);
      lws[l] = line_levels[l].cols;
    }
    std::array<const std::int8_t*, kGrainLevels> grains{};
    for (std::size_t l = 0; l < grains.size(); ++l) grains[l] = grain[l].data();
    // A ground pixel's footprint is about distance / f across and that over
    // the ray's slope along; the grain level follows their geometric mean.
    const float inv_f = static_cast<float>(2.0 / (k.fx + k.fy) / kTexRes);
    const std::uint8_t* li = light.data();
    for (int v = 0; v < k.height; ++v) {
      const Vec3 row = base + static_cast<double>(v) * dv;
      const float rxf = static_cast<float>(row.x()), ryf = static_cast<float>(row.y()),
                  rzf = static_cast<float>(row.z());
      auto* out = img.ptr<std::uint8_t>(v);
      float foot = 1e9f;
      std::size_t level = kGrainLevels - 1;
      for (int u = 0; u < k.width; ++u, out += 3) {
        const float uf = static_cast<float>(u);
        const float dx = rxf + uf * duxf;
        const float dy = ryf + uf * duyf;
        const float dz = rzf + uf * duzf;
        if (dz < 0.0f) {
          const float t = -oz / dz;
          const float gx = ox + t * dx;
          const float gy = oy + t * dy;
          if (gx > fx0 && gx < fx1 && gy > fy0 && gy < fy1) {
            const int lix = static_cast<int>((gx - fx0) * light_inv);
            const int liy = static_cast<int>((gy - fy0) * light_inv);
            const int g = li[liy * light_w + lix];
            const int tx = static_cast<int>(gx * tex_inv + 65536.0f) & (kTexSize - 1);
            const int ty = static_cast<int>(gy * tex_inv + 65536.0f) & (kTexSize - 1);
            if ((u & 7) == 0) {
              // Footprint in grain texels (geometric mean of across and
              // along), once per 8 pixels: it changes slowly.
              const float dn = std::sqrt(dx * dx + dy * dy + dz * dz);
              foot = t * inv_f * dn * std::sqrt(dn / -dz);
              level = foot < 1.5f ? 0 : foot < 3.0f ? 1 : foot < 6.0f ? 2 : foot < 12.0f ? 3 : 4;
            }
            const int tex = grains[level][(ty >> level) * (kTexSize >> level) + (tx >> level)];
            const float lxf = (gx - cx0) * line_inv;
            const float lyf = (gy - cy0) * line_inv;
            if (lxf >= 0.0f && lyf >= 0.0f && lxf < static_cast<float>(line_w) &&
                lyf < static_cast<float>(line_h)) {
              const int lx = static_cast<int>(lxf);
              const int lyi = static_cast<int>(lyf);
              int cov = 0;
              if (any[(lyi >> kAnyShift) * any_w + (lx >> kAnyShift)] != 0) {
                // Line texels are 2x the grain's: footprint / 2 in level-0 texels.
                const std::size_t ll = foot < 3.0f ? 0 : foot < 6.0f ? 1 : foot < 12.0f ? 2 : 3;
                cov = lcs[ll][(lyi >> ll) * lws[ll] + (lx >> ll)];
              }
              int y0, uu, vv;
              if (cov == 0) {
                y0 = (cy_ + tex) * g;
                uu = cu - tex / 5;
                vv = cv_ + tex / 5;
              } else {
                const int inv = 256 - cov;
                // White paint saturates: the light moves it half as much.
                const int yc = (cy_ + tex) * g;
                const int yl = (ly + tex / 4) * ((g + 128) >> 1);
                y0 = (yc * inv + yl * cov) >> 8;
                uu = ((cu - tex / 5) * inv + lu * cov) >> 8;
                vv = ((cv_ + tex / 5) * inv + lv * cov) >> 8;
              }
              if (g > 128) {  // sunlit: brighter and paler
                uu += ((128 - uu) * (g - 128)) >> 8;
                vv += ((128 - vv) * (g - 128)) >> 8;
              }
              out[0] = sat(y0 >> 7);
              out[1] = static_cast<std::uint8_t>(uu);
              out[2] = static_cast<std::uint8_t>(vv);
            } else {
              out[0] = sat(((floor_y + tex / 3) * g) >> 7);
              out[1] = static_cast<std::uint8_t>(floor_u);
              out[2] = static_cast<std::uint8_t>(floor_v);
            }
            continue;
          }
        }
        // The walls or the ceiling.
        float tw = std::numeric_limits<float>::max();
        int wall = -1;
        if (dx > 0.0f) {
          tw = (fx1 - ox) / dx;
          wall = 1;
        } else if (dx < 0.0f) {
          tw = (fx0 - ox) / dx;
          wall = 0;
        }
        float ty_ = std::numeric_limits<float>::max();
        if (dy > 0.0f) ty_ = (fy1 - oy) / dy;
        else if (dy < 0.0f) ty_ = (fy0 - oy) / dy;
        if (ty_ < tw) {
          tw = ty_;
          wall = dy > 0.0f ? 3 : 2;
        }
        const float wz = oz + tw * dz;
        if (wall >= 0 && tw > 0.0f && wz < height && wz >= 0.0f) {
          const cv::Mat& cells = walls[static_cast<std::size_t>(wall)].cells;
          const float along = wall < 2 ? (oy + tw * dy - fy0) : (ox + tw * dx - fx0);
          const int c = std::clamp(static_cast<int>(along * wall_inv), 0, cells.cols - 1);
          const int r = std::clamp(static_cast<int>(wz * wall_inv), 0, cells.rows - 1);
          const auto* p = cells.ptr<std::uint8_t>(r) + 3 * c;
          out[0] = p[0];
          out[1] = p[1];
          out[2] = p[2];
        } else if (dz > 0.0f) {
          const float tc = (height - oz) / dz;
          const int c = std::clamp(static_cast<int>((ox + tc * dx - fx0) * wall_inv), 0, ceiling.cols - 1);
          const int r = std::clamp(static_cast<int>((oy + tc * dy - fy0) * wall_inv), 0, ceiling.rows - 1);
          const auto* p = ceiling.ptr<std::uint8_t>(r) + 3 * c;
          out[0] = p[0];
          out[1] = p[1];
          out[2] = p[2];
        } else {
          out[0] = static_cast<std::uint8_t>(floor_y);
          out[1] = static_cast<std::uint8_t>(floor_u);
          out[2] = static_cast<std::uint8_t>(floor_v);
        }
      }
    }
  }

  const cv::Mat& vignette_for(int w, int h) {
    if (vignette.cols != w || vignette.rows != h) {
      vignette.create(h, w, CV_16U);
      const double cx = (w - 1) / 2.0, cy = (h - 1) / 2.0;
      const double r2max = cx * cx + cy * cy;
      for (int v = 0; v < h; ++v) {
        for (int u = 0; u < w; ++u) {
          const double r2 = ((u - cx) * (u - cx) + (v - cy) * (v - cy)) / r2max;
          const double gain = opt.vignetting ? 1.06 - 0.2 * r2 : 1.0;
          vignette.at<std::uint16_t>(v, u) = static_cast<std::uint16_t>(std::lround(gain * 256.0));
        }
      }
    }
    return vignette;
  }

  void pack(std::span<std::uint8_t> yuyv, std::uint64_t frame) {
    const cv::Mat& vig = vignette_for(k.width, k.height);
    const std::size_t wrap = kNoiseSize - 1;
    std::size_t off = static_cast<std::size_t>((frame * 0x9E3779B97F4A7C15ull) >> 40) & wrap;
    const std::int8_t* nz = noise.data();
    const bool with_noise = opt.noise;
    std::uint8_t* dst = yuyv.data();
    for (int v = 0; v < k.height; ++v) {
      const std::uint8_t* s = img.ptr<std::uint8_t>(v);
      const std::uint16_t* g = vig.ptr<std::uint16_t>(v);
      const int w = k.width;
      for (int u = 0; u < w; u += 2) {
        // A mild horizontal smoothing of Y, as the camera's demosaicing does.
        const int l = u > 0 ? s[3 * (u - 1)] : s[3 * u];
        const int y0c = s[3 * u];
        const int y1c = s[3 * u + 3];
        const int r = u + 2 < w ? s[3 * (u + 2)] : y1c;
        int y0 = ((l + 2 * y0c + y1c + 2) >> 2) * g[u] >> 8;
        int y1 = ((y0c + 2 * y1c + r + 2) >> 2) * g[u + 1] >> 8;
        int uu = (s[3 * u + 1] + s[3 * u + 4] + 1) >> 1;
        int vv = (s[3 * u + 2] + s[3 * u + 5] + 1) >> 1;
        if (with_noise) {
          y0 += nz[off];
          y1 += nz[(off + 1) & wrap];
          uu += nz[(off + 2) & wrap] / 2;
          vv += nz[(off + 3) & wrap] / 2;
          off = (off + 4) & wrap;
        }
        dst[0] = sat(y0);
        dst[1] = sat(uu);
        dst[2] = sat(y1);
        dst[3] = sat(vv);
        dst += 4;
      }
    }
  }

  void fill_truth(const RenderScene& scene, const std::vector<std::pair<std::size_t, std::size_t>>& robot_solids,
                  const BallDraw& ball, Visibility& truth) {
    truth = Visibility{};
    // Per id: count and bounding box.
    std::array<std::size_t, 256> count{};
    std::array<ImageBox, 256> box{};
    for (auto& b : box) b = {k.width, k.height, -1, -1};
    for (int v = 0; v < k.height; ++v) {
      const std::uint8_t* row = ids.ptr<std::uint8_t>(v);
      for (int u = 0; u < k.width; ++u) {
        const std::uint8_t id = row[u];
        if (id == kIdGround) continue;
        ++count[id];
        auto& b = box[id];
        b.u0 = std::min(b.u0, u);
        b.u1 = std::max(b.u1, u);
        b.v0 = std::min(b.v0, v);
        b.v1 = std::max(b.v1, v);
      }
    }
    // Robots.
    for (std::size_t i = 0; i < scene.robots.size() && i < static_cast<std::size_t>(kMaxRobots); ++i) {
      const auto& rob = scene.robots[i];
      const std::uint8_t id = static_cast<std::uint8_t>(1 + i);
      if (!rob.visible || count[id] == 0) continue;
      VisibleRobot vr;
      vr.team = rob.team;
      vr.player = rob.player;
      vr.box = box[id];
      vr.pixel_count = count[id];
      vr.ground_point = rob.pose.position();
      vr.ground_pixel = project(Vec3(rob.pose.x(), rob.pose.y(), 0.0));
      vr.ground_point_in_image = vr.ground_pixel && k.contains(*vr.ground_pixel);
      // Its full area: drawn alone onto a canvas three images wide and high.
      const int mw = 3 * k.width, mh = 3 * k.height;
      if (mask.cols != mw || mask.rows != mh) mask = cv::Mat::zeros(mh, mw, CV_8U);
      mask_dirty_x0 = mask_dirty_y0 = std::numeric_limits<int>::max();
      mask_dirty_x1 = mask_dirty_y1 = std::numeric_limits<int>::min();
      const auto [first, last] = robot_solids[i];
      for (std::size_t s = first; s < last; ++s) draw_solid(dynamic[s], &mask, {k.width, k.height});
      const cv::Rect dirty = cv::Rect(cv::Point(mask_dirty_x0, mask_dirty_y0),
                                      cv::Point(mask_dirty_x1, mask_dirty_y1)) &
                             cv::Rect(0, 0, mw, mh);
      std::size_t full = 0;
      if (dirty.area() > 0) {
        full = static_cast<std::size_t>(cv::countNonZero(mask(dirty)));
        mask(dirty).setTo(0);
      }
      vr.visible_fraction = full > 0 ? std::min(1.0, static_cast<double>(count[id]) / static_cast<double>(full)) : 0.0;
      truth.robots.push_back(vr);
    }
    // Ball.
    if (ball.drawn && count[kIdBall] > 0 && scene.ball) {
      VisibleBall vb;
      vb.centre = ball.pixel;
      vb.radius_px = ball.radius_px;
      vb.position = *scene.ball;
      const double area = core::kPi * ball.radius_px * ball.radius_px;
      vb.visible_fraction = area > 0 ? std::min(1.0, static_cast<double>(count[kIdBall]) / area) : 0.0;
      truth.ball = vb;
    }
    // Ground features: visible where their pixel shows the ground.
    auto ground_visible = [&](const P2& p, Eigen::Vector2d* pixel) {
      const auto px = project(Vec3(p.x, p.y, 0.0));
      if (!px || !k.contains(*px)) return false;
      if (pixel) *pixel = *px;
      const int iu = std::clamp(static_cast<int>(std::lround(px->x())), 0, k.width - 1);
      const int iv = std::clamp(static_cast<int>(std::lround(px->y())), 0, k.height - 1);
      return ids.at<std::uint8_t>(iv, iu) == kIdGround;
    };
    std::vector<LinePoint> points;
    bool circle_seen = false;
    for (const auto& s : line_samples) {
      Eigen::Vector2d px;
      if (ground_visible(s.p, &px)) {
        points.push_back({s.p, px});
        circle_seen = circle_seen || s.circle;
      }
    }
    if (points.size() > opt.max_line_points) {
      std::vector<LinePoint> picked;
      picked.reserve(opt.max_line_points);
      for (std::size_t i = 0; i < opt.max_line_points; ++i) {
        picked.push_back(points[i * points.size() / opt.max_line_points]);
      }
      points = std::move(picked);
    }
    truth.line_points = std::move(points);
    auto landmark = [&](LandmarkType type, const P2& p, double direction) {
      VisibleLandmark l{type, p, direction, project(Vec3(p.x, p.y, 0.0)), false};
      l.pixel_in_image = l.pixel && k.contains(*l.pixel);
      truth.landmarks.push_back(l);
    };
    for (const auto& c : field.corners()) {
      if (!ground_visible(c.position, nullptr)) continue;
      const LandmarkType t = c.type == core::CornerType::L   ? LandmarkType::LCorner
                             : c.type == core::CornerType::T ? LandmarkType::TCorner
                                                             : LandmarkType::XCorner;
      landmark(t, c.position, c.direction);
    }
    if (circle_seen) landmark(LandmarkType::CentreCircle, field.centre_circle().centre, 0.0);
    for (const auto& m : field.penalty_marks()) {
      if (ground_visible(m, nullptr)) landmark(LandmarkType::PenaltyMark, m, 0.0);
    }
    const auto& posts = field.goal_posts();
    for (std::size_t i = 0; i < posts.size(); ++i) {
      if (count[kIdPost0 + i] > 0) landmark(LandmarkType::GoalPost, posts[i].position, 0.0);
    }
  }

  void render(const RenderScene& scene, const CameraView& view, std::span<std::uint8_t> yuyv,
              Visibility* truth) {
    const auto& ki = view.intrinsics;
    if (ki.width <= 0 || ki.height <= 0 || ki.width % 2 != 0 || !(ki.fx > 0.0) || !(ki.fy > 0.0)) {
      throw RenderError("render: unusable intrinsics " + std::to_string(ki.width) + "x" +
                        std::to_string(ki.height) + " (width must be even and positive, fx, fy > 0)");
    }
    if (yuyv.size() != yuyv_size(ki.width, ki.height)) {
      throw RenderError("render: YUYV buffer of " + std::to_string(yuyv.size()) +
                        " bytes for a " + std::to_string(ki.width) + "x" +
                        std::to_string(ki.height) + " image, expected " +
                        std::to_string(yuyv_size(ki.width, ki.height)) + " bytes");
    }
    if (scene.robots.size() > static_cast<std::size_t>(kMaxRobots)) {
      throw RenderError("render: " + std::to_string(scene.robots.size()) +
                        " robots, at most " + std::to_string(kMaxRobots));
    }
    k = ki;
    r_cf = view.camera_in_field.rotation_matrix().transpose();
    t_field = view.camera_in_field.translation();
    want_ids = truth != nullptr;
    img.create(k.height, k.width, CV_8UC3);
    if (want_ids) {
      ids.create(k.height, k.width, CV_8U);
      ids.setTo(kIdGround);
    }

    draw_background();

    // Objects far to near.
    dynamic.clear();
    std::vector<std::pair<std::size_t, std::size_t>> robot_solids(scene.robots.size());
    for (std::size_t i = 0; i < scene.robots.size(); ++i) {
      const auto& rob = scene.robots[i];
      const std::size_t first = dynamic.size();
      if (rob.visible) {
        const int n = static_cast<int>(opt.jerseys.size());
        const int idx = ((rob.team - 1) % n + n) % n;
        add_robot(dynamic, rob.pose, opt.robot_body, opt.robot_joints,
                  opt.jerseys[static_cast<std::size_t>(idx)], static_cast<std::uint8_t>(1 + i));
      }
      robot_solids[i] = {first, dynamic.size()};
    }
    struct Item {
      double depth;
      int kind;  // 0 static solid, 1 dynamic solid, 2 net, 3 ball
      std::size_t index;
    };
    std::vector<Item> items;
    items.reserve(statics.size() + dynamic.size() + nets.size() + 1);
    for (std::size_t i = 0; i < statics.size(); ++i) {
      items.push_back({(statics[i].centre - t_field).squaredNorm(), 0, i});
    }
    for (std::size_t i = 0; i < dynamic.size(); ++i) {
      items.push_back({(dynamic[i].centre - t_field).squaredNorm(), 1, i});
    }
    for (std::size_t i = 0; i < nets.size(); ++i) {
      items.push_back({(nets[i].centre - t_field).squaredNorm(), 2, i});
    }
    if (scene.ball) {
      const double r = field.dimensions().ball_diameter / 2.0;
      items.push_back({(Vec3(scene.ball->x, scene.ball->y, r) - t_field).squaredNorm(), 3, 0});
    }
    std::sort(items.begin(), items.end(), [](const Item& a, const Item& b) { return a.depth > b.depth; });
    BallDraw ball;
    for (const auto& it : items) {
      switch (it.kind) {
        case 0: draw_solid(statics[it.index]); break;
        case 1: draw_solid(dynamic[it.index]); break;
        case 2: draw_net(nets[it.index]); break;
        default: ball = draw_ball(*scene.ball); break;
      }
    }

    if (truth) fill_truth(scene, robot_solids, ball, *truth);

    // Motion blur along the rows while the head turns.
    const double blur = std::abs(scene.turn_rate_rad_s) * opt.exposure_s * k.fx;
    if (std::isfinite(blur) && blur >= 1.5) {
      const int kw = std::min(k.width / 4, static_cast<int>(std::lround(blur)));
      if (kw >= 2) cv::blur(img, img, cv::Size(kw, 1), cv::Point(-1, -1), cv::BORDER_REPLICATE);
    }

    pack(yuyv, scene.frame_number);
  }
};

Renderer::Renderer(const core::FieldModel& field, RenderOptions options)
    : impl_(std::make_unique<Impl>(field, std::move(options))) {}
Renderer::~Renderer() = default;
Renderer::Renderer(Renderer&&) noexcept = default;
Renderer& Renderer::operator=(Renderer&&) noexcept = default;

const RenderOptions& Renderer::options() const { return impl_->opt; }
const core::FieldModel& Renderer::field() const { return impl_->field; }

void Renderer::render(const RenderScene& scene, const CameraView& view, std::span<std::uint8_t> yuyv,
                      Visibility* truth) {
  impl_->render(scene, view, yuyv, truth);
}

}  // namespace slat::sim::render
