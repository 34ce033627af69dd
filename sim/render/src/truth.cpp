// The ground truth of a frame, from the same drawing as the image: per id
// its pixels in the id buffer; robots' full areas drawn alone; ground
// features where their pixel shows the ground.
#include "render_internal.hpp"

#include "slat/core/angle.hpp"

#include <limits>

namespace slat::sim::render {

using namespace detail;

void Renderer::Impl::build_line_samples() {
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

Renderer::Impl::IdCounts Renderer::Impl::count_ids() const {
  IdCounts seen;
  auto& count = seen.count;
  auto& box = seen.box;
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
  return seen;
}

std::size_t Renderer::Impl::full_area(const RobotSolids& robot_solids, std::size_t i) {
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
  return full;
}

void Renderer::Impl::visible_robots(const RenderScene& scene, const RobotSolids& robot_solids,
                                    const IdCounts& ids_seen, Visibility& truth) {
  for (std::size_t i = 0; i < scene.robots.size() && i < static_cast<std::size_t>(kMaxRobots); ++i) {
    const auto& rob = scene.robots[i];
    const std::uint8_t id = static_cast<std::uint8_t>(1 + i);
    if (!rob.visible || ids_seen.count[id] == 0) continue;
    VisibleRobot vr;
    vr.team = rob.team;
    vr.player = rob.player;
    vr.box = ids_seen.box[id];
    vr.pixel_count = ids_seen.count[id];
    vr.ground_point = rob.pose.position();
    vr.ground_pixel = project(Vec3(rob.pose.x(), rob.pose.y(), 0.0));
    vr.ground_point_in_image = vr.ground_pixel && k.contains(*vr.ground_pixel);
    // Its full area: drawn alone onto a canvas three images wide and high.
    const std::size_t full = full_area(robot_solids, i);
    vr.visible_fraction = full > 0 ? std::min(1.0, static_cast<double>(ids_seen.count[id]) / static_cast<double>(full)) : 0.0;
    truth.robots.push_back(vr);
  }
}

bool Renderer::Impl::ground_visible(const P2& p, Eigen::Vector2d* pixel) const {
  const auto px = project(Vec3(p.x, p.y, 0.0));
  if (!px || !k.contains(*px)) return false;
  if (pixel) *pixel = *px;
  const int iu = std::clamp(static_cast<int>(std::lround(px->x())), 0, k.width - 1);
  const int iv = std::clamp(static_cast<int>(std::lround(px->y())), 0, k.height - 1);
  return ids.at<std::uint8_t>(iv, iu) == kIdGround;
}

void Renderer::Impl::visible_ground(const IdCounts& ids_seen, Visibility& truth) const {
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
    if (ids_seen.count[kIdPost0 + i] > 0) landmark(LandmarkType::GoalPost, posts[i].position, 0.0);
  }
}

void Renderer::Impl::fill_truth(const RenderScene& scene, const RobotSolids& robot_solids, const BallDraw& ball,
                                Visibility& truth) {
  truth = Visibility{};
  const IdCounts ids_seen = count_ids();
  visible_robots(scene, robot_solids, ids_seen, truth);
  // Ball.
  if (ball.drawn && ids_seen.count[kIdBall] > 0 && scene.ball) {
    VisibleBall vb;
    vb.centre = ball.pixel;
    vb.radius_px = ball.radius_px;
    vb.position = *scene.ball;
    const double area = core::kPi * ball.radius_px * ball.radius_px;
    vb.visible_fraction = area > 0 ? std::min(1.0, static_cast<double>(ids_seen.count[kIdBall]) / area) : 0.0;
    truth.ball = vb;
  }
  // Ground features: visible where their pixel shows the ground.
  visible_ground(ids_seen, truth);
}

}  // namespace slat::sim::render
