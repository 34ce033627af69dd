// The room around the carpet: walls with posters, doors and shelves, the
// ceiling's lamps, and people and boxes standing between carpet and walls.
#include "render_internal.hpp"

#include "slat/core/angle.hpp"

#include <opencv2/imgproc.hpp>

namespace slat::sim::render {
namespace {

using namespace detail;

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

}  // namespace

using namespace detail;

Yuv Renderer::Impl::palette_colour(std::mt19937& rng) {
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

void Renderer::Impl::build_room(std::mt19937& rng) {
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

void Renderer::Impl::build_clutter(std::mt19937& rng) {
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

}  // namespace slat::sim::render
