// Camera-frame polygons: clipped to the near plane, projected to fixed-point
// pixels and filled (into the image and the id buffer, or a mask).
#include "render_internal.hpp"

#include <opencv2/imgproc.hpp>

namespace slat::sim::render {
namespace detail {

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

}  // namespace detail

using namespace detail;

int Renderer::Impl::project_polygon(const Polygon& poly, std::array<cv::Point, 16>& pts) const {
  const Polygon c = clip_near(poly);
  for (int i = 0; i < c.n; ++i) pts[static_cast<std::size_t>(i)] = fixed(c.p[static_cast<std::size_t>(i)]);
  return c.n;
}

void Renderer::Impl::draw_solid(const Solid& s, cv::Mat* only_mask, cv::Point offset) {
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

}  // namespace slat::sim::render
