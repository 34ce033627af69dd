// The goals: posts and crossbar as prisms, the net's frame of thin bars and
// its mesh as lines.
#include "render_internal.hpp"

#include "slat/core/angle.hpp"

#include <opencv2/imgproc.hpp>

namespace slat::sim::render {

using namespace detail;

void Renderer::Impl::build_goals() {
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

void Renderer::Impl::draw_net(const NetPanel& p) {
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

}  // namespace slat::sim::render
