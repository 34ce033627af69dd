// The background, pixel by pixel: the ray through each pixel meets the
// ground (carpet with its lines, grain and light, or the floor around it),
// a wall or the ceiling. Float arithmetic: this is the renderer's hot loop.
#include "render_internal.hpp"

#include <limits>

namespace slat::sim::render {

using namespace detail;

/// What the pixel loop needs of a frame, as floats and table pointers: the
/// camera's position, the room's and the carpet's corners, the tables'
/// resolutions, the colours.
struct Renderer::Impl::Backdrop {
  float ox, oy, oz;          // the camera in the field
  float fx0, fx1, fy0, fy1;  // the room's walls
  float cx0, cy0;            // the carpet's corner
  float line_inv, tex_inv, light_inv, wall_inv;
  float height;  // of the walls
  int carpet_y, carpet_u, carpet_v;
  int line_y, line_u, line_v;
  int floor_y, floor_u, floor_v;
  std::array<const std::uint8_t*, kLineLevels> lcs{};
  std::array<int, kLineLevels> lws{};
  const std::uint8_t* any;
  int any_w;
  int line_w, line_h;
  std::array<const std::int8_t*, kGrainLevels> grains{};
  // A ground pixel's footprint is about distance / f across and that over
  // the ray's slope along; the grain level follows their geometric mean.
  float inv_f;
  const std::uint8_t* li;
  int light_w;
  const std::array<Wall, 4>& walls;
  const cv::Mat& ceiling;

  explicit Backdrop(const Impl& r)
      : ox(static_cast<float>(r.t_field.x())),
        oy(static_cast<float>(r.t_field.y())),
        oz(static_cast<float>(r.t_field.z())),
        fx0(static_cast<float>(r.rx0)),
        fx1(static_cast<float>(r.rx1)),
        fy0(static_cast<float>(r.ry0)),
        fy1(static_cast<float>(r.ry1)),
        cx0(static_cast<float>(r.carpet.x_min)),
        cy0(static_cast<float>(r.carpet.y_min)),
        line_inv(static_cast<float>(1.0 / kLineRes)),
        tex_inv(static_cast<float>(1.0 / kTexRes)),
        light_inv(static_cast<float>(1.0 / kLightRes)),
        wall_inv(static_cast<float>(1.0 / kWallRes)),
        height(static_cast<float>(r.opt.wall_height_mm)),
        carpet_y(r.opt.carpet.y),
        carpet_u(r.opt.carpet.u),
        carpet_v(r.opt.carpet.v),
        line_y(r.opt.line.y),
        line_u(r.opt.line.u),
        line_v(r.opt.line.v),
        floor_y(r.opt.floor.y),
        floor_u(r.opt.floor.u),
        floor_v(r.opt.floor.v),
        any(r.line_any.data()),
        any_w(r.line_w >> kAnyShift),
        line_w(r.line_w),
        line_h(r.line_h),
        inv_f(static_cast<float>(2.0 / (r.k.fx + r.k.fy) / kTexRes)),
        li(r.light.data()),
        light_w(r.light_w),
        walls(r.walls),
        ceiling(r.ceiling) {
    for (std::size_t l = 0; l < lcs.size(); ++l) {
      lcs[l] = r.line_levels[l].ptr<std::uint8_t>(0);
      lws[l] = r.line_levels[l].cols;
    }
    for (std::size_t l = 0; l < grains.size(); ++l) grains[l] = r.grain[l].data();
  }

  /// The pixel whose ray (dx, dy, dz) goes down, if it meets the ground
  /// inside the room; foot and level are the row's grain footprint and
  /// level, updated every 8 pixels.
  bool ground_pixel(int u, float dx, float dy, float dz, float& foot, std::size_t& level,
                    std::uint8_t* out) const {
    const float t = -oz / dz;
    const float gx = ox + t * dx;
    const float gy = oy + t * dy;
    if (!(gx > fx0 && gx < fx1 && gy > fy0 && gy < fy1)) return false;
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
      carpet_pixel(lxf, lyf, g, tex, foot, out);
    } else {
      out[0] = sat(((floor_y + tex / 3) * g) >> 7);
      out[1] = static_cast<std::uint8_t>(floor_u);
      out[2] = static_cast<std::uint8_t>(floor_v);
    }
    return true;
  }

  /// The carpet at line-table texel (lxf, lyf), with light gain g (128 = 1)
  /// and grain tex; painted lines blend in by their coverage.
  void carpet_pixel(float lxf, float lyf, int g, int tex, float foot, std::uint8_t* out) const {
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
      y0 = (carpet_y + tex) * g;
      uu = carpet_u - tex / 5;
      vv = carpet_v + tex / 5;
    } else {
      const int inv = 256 - cov;
      // White paint saturates: the light moves it half as much.
      const int yc = (carpet_y + tex) * g;
      const int yl = (line_y + tex / 4) * ((g + 128) >> 1);
      y0 = (yc * inv + yl * cov) >> 8;
      uu = ((carpet_u - tex / 5) * inv + line_u * cov) >> 8;
      vv = ((carpet_v + tex / 5) * inv + line_v * cov) >> 8;
    }
    if (g > 128) {  // sunlit: brighter and paler
      uu += ((128 - uu) * (g - 128)) >> 8;
      vv += ((128 - vv) * (g - 128)) >> 8;
    }
    out[0] = sat(y0 >> 7);
    out[1] = static_cast<std::uint8_t>(uu);
    out[2] = static_cast<std::uint8_t>(vv);
  }

  /// The walls or the ceiling (or, below the walls' foot, the floor).
  void room_pixel(float dx, float dy, float dz, std::uint8_t* out) const {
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
};

void Renderer::Impl::draw_background() {
  const auto rcf = r_cf.transpose();  // camera -> field
  const double ifx = 1.0 / k.fx;
  const double ify = 1.0 / k.fy;
  // Ray through (u, v) in the field frame: base + u * du + v * dv.
  const Vec3 du = -rcf.col(1) * ifx;
  const Vec3 dv = -rcf.col(2) * ify;
  const Vec3 base = rcf.col(0) + rcf.col(1) * (k.cx * ifx) + rcf.col(2) * (k.cy * ify);
  const Backdrop backdrop(*this);
  const float duxf = static_cast<float>(du.x()), duyf = static_cast<float>(du.y()),
              duzf = static_cast<float>(du.z());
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
      if (dz < 0.0f && backdrop.ground_pixel(u, dx, dy, dz, foot, level, out)) continue;
      backdrop.room_pixel(dx, dy, dz, out);
    }
  }
}

}  // namespace slat::sim::render
