// The ball: a shaded white disk with twelve black patches, rolled with the
// ball's position.
#include "render_internal.hpp"

#include "slat/core/angle.hpp"

#include <opencv2/imgproc.hpp>

namespace slat::sim::render {

using namespace detail;

Renderer::Impl::BallDraw Renderer::Impl::draw_ball(const P2& ball) {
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

}  // namespace slat::sim::render
