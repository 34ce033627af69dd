#include "harness.hpp"

#include "slat/core/angle.hpp"
#include "slat/core/nao_kinematics.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <sstream>
#include <cstdio>
#include <cstdlib>
#include "slat/testing/source_tree.hpp"

namespace slat::perception::detection::test {
namespace {

using FieldPoint = core::Point2<core::FieldFrame>;

double uniform(std::mt19937& rng, double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); }
double gauss(std::mt19937& rng, double sigma) { return std::normal_distribution<double>(0.0, sigma)(rng); }

/// A point at distance d and bearing b from the camera's view on the ground.
FieldPoint ahead(const core::RobotPose& pose, double view, double d, double b) {
  const double a = pose.rotation().angle() + view + b;
  return {pose.translation().x() + d * std::cos(a), pose.translation().y() + d * std::sin(a)};
}

bool on_carpet(const FieldPoint& p) { return std::abs(p.x) < 5000.0 && std::abs(p.y) < 3500.0; }

struct Shares {
  float white = 0, black = 0;
};
Shares shares_in(const Frame& f, int u0, int v0, int u1, int v1) {
  const YuyvView img = f.view();
  int white = 0, black = 0, total = 0;
  for (int v = std::max(0, v0); v <= std::min(img.height - 1, v1); ++v) {
    for (int u = std::max(0, u0); u <= std::min(img.width - 1, u1); ++u) {
      const auto p = img.at(u, v);
      // As the preprocessing's default colour table classifies.
      const bool neutral = std::abs(p.u - 128) <= 18 && std::abs(p.v - 128) <= 18;
      white += (neutral && p.y >= 150) ? 1 : 0;
      black += (neutral && p.y <= 55) ? 1 : 0;
      ++total;
    }
  }
  if (total == 0) return {};
  return {static_cast<float>(white) / static_cast<float>(total), static_cast<float>(black) / static_cast<float>(total)};
}

void add_candidate(const Frame& f, MovingObjectCandidates& out, double u0, double v0, double u1, double v1,
                   bool cuts_boundary) {
  const int w = f.camera.width(), h = f.camera.height();
  const int iu0 = std::clamp(static_cast<int>(std::lround(u0)), 0, w - 1);
  const int iv0 = std::clamp(static_cast<int>(std::lround(v0)), 0, h - 1);
  const int iu1 = std::clamp(static_cast<int>(std::lround(u1)), 0, w - 1);
  const int iv1 = std::clamp(static_cast<int>(std::lround(v1)), 0, h - 1);
  if (iu1 <= iu0 || iv1 <= iv0 || out.count >= MovingObjectCandidates::kMax) return;
  MovingObjectCandidate& c = out.candidates[out.count++];
  c.u0 = static_cast<std::uint16_t>(iu0);
  c.v0 = static_cast<std::uint16_t>(iv0);
  c.u1 = static_cast<std::uint16_t>(iu1);
  c.v1 = static_cast<std::uint16_t>(iv1);
  c.foot = {static_cast<float>(0.5 * (iu0 + iu1)), static_cast<float>(iv1) + 0.5f};
  const auto g = f.camera.pixel_to_ground(c.foot.u, c.foot.v);
  c.ground_valid = g ? 1 : 0;
  if (g) c.ground = *g;
  c.cuts_boundary = cuts_boundary ? 1 : 0;
  c.pixel_count = static_cast<std::uint32_t>((iu1 - iu0 + 1) * (iv1 - iv0 + 1));
  const Shares s = shares_in(f, iu0, iv0, iu1, iv1);
  c.white_share = s.white;
  c.black_share = s.black;
}

/// Pixel distance from px to the image of the straight field line through
/// the ground point c along d (robot frame).
std::optional<double> image_distance(const core::CameraModel& camera, const Eigen::Vector2d& px,
                                     const Eigen::Vector2d& c, const Eigen::Vector2d& d) {
  const auto p0 = camera.ground_to_pixel(RobotPoint(c - 150.0 * d));
  const auto p1 = camera.ground_to_pixel(RobotPoint(c + 150.0 * d));
  if (!p0 || !p1 || (*p1 - *p0).norm() < 1e-6) return std::nullopt;
  const Eigen::Vector2d dir = (*p1 - *p0).normalized();
  const Eigen::Vector2d r = px - *p0;
  return std::abs(r.x() * dir.y() - r.y() * dir.x());
}

double nearest_line_px(const Frame& f, const Eigen::Vector2d& ground) {
  const auto px = f.camera.ground_to_pixel(RobotPoint(ground));
  if (!px || !f.camera.intrinsics().contains(*px)) return -1.0;  // not measurable
  double best = std::numeric_limits<double>::infinity();
  for (const auto& line : field().lines()) {
    const Eigen::Vector2d a = f.to_robot(line.segment.a).vec();
    const Eigen::Vector2d b = f.to_robot(line.segment.b).vec();
    const Eigen::Vector2d d = (b - a).normalized();
    const double t = std::clamp(d.dot(ground - a), 0.0, (b - a).norm());
    const Eigen::Vector2d c = a + t * d;
    if ((c - ground).norm() > 400.0) continue;
    if (const auto dist = image_distance(f.camera, *px, c, d)) best = std::min(best, *dist);
  }
  return best;
}

sim::render::LandmarkType truth_type(LandmarkKind k) {
  using T = sim::render::LandmarkType;
  switch (k) {
    case LandmarkKind::l_corner: return T::LCorner;
    case LandmarkKind::t_corner: return T::TCorner;
    case LandmarkKind::x_corner: return T::XCorner;
    case LandmarkKind::centre_circle: return T::CentreCircle;
    case LandmarkKind::penalty_mark: return T::PenaltyMark;
    case LandmarkKind::goal_post: return T::GoalPost;
  }
  return T::LCorner;
}

bool is_corner(LandmarkKind k) {
  return k == LandmarkKind::l_corner || k == LandmarkKind::t_corner || k == LandmarkKind::x_corner;
}

}  // namespace

const core::FieldModel& field() {
  static const core::FieldModel f = core::FieldModel::load(slat::test::config_dir());
  return f;
}

sim::render::Renderer& renderer() {
  static sim::render::Renderer r(field());
  return r;
}

Frame random_frame(std::uint32_t seed) {
  std::mt19937 rng(seed);
  const bool upper = uniform(rng, 0, 1) < 0.75;
  const double yaw = uniform(rng, -0.8, 0.8);
  const double pitch = upper ? uniform(rng, -0.05, 0.45) : uniform(rng, -0.1, 0.3);
  core::RobotPose pose;
  if (uniform(rng, 0, 1) < 0.35) {
    // Looking at the centre circle from 1-3 m.
    const double a = uniform(rng, -core::kPi, core::kPi);
    const double d = uniform(rng, 1000.0, 3000.0);
    pose = core::RobotPose(d * std::cos(a), d * std::sin(a), a + core::kPi - yaw + uniform(rng, -0.3, 0.3));
  } else {
    pose = core::RobotPose(uniform(rng, -4300, 4300), uniform(rng, -2800, 2800), uniform(rng, -core::kPi, core::kPi));
  }
  std::vector<sim::render::RenderRobot> robots;
  const int n = std::uniform_int_distribution<int>(0, 6)(rng);
  for (int i = 0; i < n * 3 && static_cast<int>(robots.size()) < n; ++i) {
    const FieldPoint p = ahead(pose, yaw, uniform(rng, 500, 4500), uniform(rng, -0.6, 0.6));
    const bool free = on_carpet(p) && core::distance(p, FieldPoint(pose.translation())) > 400.0 &&
                      std::none_of(robots.begin(), robots.end(), [&](const sim::render::RenderRobot& r) {
                        return core::distance(p, FieldPoint(r.pose.translation())) < 450.0;
                      });
    if (!free) continue;
    const int team = uniform(rng, 0, 1) < 0.5 ? 1 : 2;
    robots.push_back({core::RobotPose(p.x, p.y, uniform(rng, -core::kPi, core::kPi)), team,
                      static_cast<int>(robots.size()) + 1, true});
  }
  sim::render::RenderScene scene;
  scene.robots = robots;
  scene.ball = std::nullopt;
  if (uniform(rng, 0, 1) < 0.8) {
    const FieldPoint b = ahead(pose, yaw, uniform(rng, 300, 3500), uniform(rng, -0.5, 0.5));
    if (on_carpet(b)) scene.ball = b;
  }
  scene.frame_number = seed;
  return render_frame(pose, upper, yaw, pitch, scene);
}

Frame render_frame(const core::RobotPose& pose, bool upper, double head_yaw, double head_pitch,
                   const sim::render::RenderScene& scene) {
  const core::CameraConfig config = core::CameraConfig::nao_v6();
  Frame f{pose,
          core::camera_model(config, upper ? core::CameraId::upper : core::CameraId::lower, config.upright(),
                             head_yaw, head_pitch),
          {}, {}};
  f.yuyv.resize(sim::render::yuyv_size(f.camera.width(), f.camera.height()));
  renderer().render(scene, sim::render::CameraView::of_robot(pose, f.camera), f.yuyv, &f.truth);
  return f;
}

LineCandidates synthetic_line_candidates(const Frame& f, std::mt19937& rng) {
  LineCandidates out;
  auto add = [&](double u, double v) {
    if (out.count >= LineCandidates::kMax) return;
    const auto g = f.camera.pixel_to_ground(u, v);
    if (!g) return;
    out.points[out.count++] = {{static_cast<float>(u), static_cast<float>(v)}, *g};
  };
  for (const auto& lp : f.truth.line_points) add(lp.pixel.x() + gauss(rng, 0.7), lp.pixel.y() + gauss(rng, 0.7));
  for (const auto& l : f.truth.landmarks) {
    if (l.type != sim::render::LandmarkType::PenaltyMark || !l.pixel_in_image) continue;
    for (int i = 0; i < 3; ++i) add(l.pixel->x() + gauss(rng, 1.5), l.pixel->y() + gauss(rng, 1.5));
  }
  // Outliers: white runs on robots, the ball, sun patches.
  for (int i = 0; i < 3; ++i) add(uniform(rng, 0, f.camera.width() - 1), uniform(rng, f.camera.height() / 2.0, f.camera.height() - 1));
  return out;
}

MovingObjectCandidates synthetic_object_candidates(const Frame& f, std::mt19937& rng) {
  MovingObjectCandidates out;
  const double box_noise = 2.0;
  // Every robot its own region (a segmentation may merge touching robots;
  // the end-to-end test sees that).
  std::vector<sim::render::ImageBox> boxes;
  for (const auto& r : f.truth.robots) {
    if (r.pixel_count >= 40) boxes.push_back(r.box);
  }
  for (const auto& b : boxes) {
    add_candidate(f, out, b.u0 + gauss(rng, box_noise), b.v0 + gauss(rng, box_noise), b.u1 + gauss(rng, box_noise),
                  b.v1 + gauss(rng, 1.0), false);
  }
  if (f.truth.ball && f.truth.ball->visible_fraction > 0.3) {
    const auto& b = *f.truth.ball;
    add_candidate(f, out, b.centre.x() - b.radius_px + gauss(rng, 0.7), b.centre.y() - b.radius_px + gauss(rng, 0.7),
                  b.centre.x() + b.radius_px + gauss(rng, 0.7), b.centre.y() + b.radius_px + gauss(rng, 0.7), false);
  }
  for (const auto& l : f.truth.landmarks) {
    if (l.type != sim::render::LandmarkType::GoalPost) continue;
    const Eigen::Vector2d c = f.to_robot(l.position).vec();
    const Eigen::Vector2d side = Eigen::Vector2d(-c.y(), c.x()).normalized() * 60.0;
    double u0 = 1e9, v0 = 1e9, u1 = -1e9, v1 = -1e9;
    bool ok = true;
    for (const double s : {-1.0, 1.0}) {
      for (const double z : {0.0, 800.0}) {
        const Eigen::Vector2d g = c + s * side - 50.0 * c.normalized();
        const auto px = f.camera.project(core::Point3<core::RobotFrame>(g.x(), g.y(), z));
        if (!px) { ok = false; continue; }
        u0 = std::min(u0, px->x()); u1 = std::max(u1, px->x());
        v0 = std::min(v0, px->y()); v1 = std::max(v1, px->y());
      }
    }
    if (ok) add_candidate(f, out, u0, v0, u1, v1, true);
  }
  // Clutter: patches of carpet, lines and whatever else a segmentation splits off.
  for (int i = 0; i < 3; ++i) {
    const double u = uniform(rng, 0, f.camera.width() - 40), v = uniform(rng, 0, f.camera.height() - 40);
    add_candidate(f, out, u, v, u + uniform(rng, 8, 60), v + uniform(rng, 8, 60), false);
  }
  return out;
}

double percentile(std::vector<double> values, double q) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const auto k = static_cast<std::size_t>(std::clamp(q, 0.0, 1.0) * static_cast<double>(values.size() - 1));
  return values[k];
}

double Scores::line_share_within(double px) const {
  if (line_px.empty()) return 0.0;
  const auto n = std::count_if(line_px.begin(), line_px.end(), [&](double d) { return d <= px; });
  return static_cast<double>(n) / static_cast<double>(line_px.size());
}

void Scores::add(const Frame& f, const Detections& det) {
  add_lines(f, det);
  add_landmarks(f, det);
  add_robots(f, det);
  add_ball(f, det);
}

void Scores::add_lines(const Frame& f, const Detections& det) {
  // Lines: sampled every 100 mm, reprojected, against the true lines' images.
  for (std::uint32_t i = 0; i < det.line_count; ++i) {
    const Eigen::Vector2d a = det.lines[i].a.vec(), b = det.lines[i].b.vec();
    const int n = std::max(2, static_cast<int>((b - a).norm() / 100.0));
    double worst = 0.0;
    for (int k = 0; k <= n; ++k) {
      const double d = nearest_line_px(f, a + (b - a) * (static_cast<double>(k) / n));
      if (d >= 0.0) line_px.push_back(d);
      worst = std::max(worst, d);
    }
    if (worst > 2.0 && std::getenv("DETDBG")) {
      std::fprintf(stderr, "BAD line %.0f %.0f -> %.0f %.0f support %u worst %.1f px\n", a.x(), a.y(), b.x(), b.y(),
                   det.lines[i].support, worst);
    }
  }
}

void Scores::add_landmarks(const Frame& f, const Detections& det) {
  std::optional<Eigen::Vector2d> truth_circle;
  for (const auto& l : f.truth.landmarks) {
    if (l.type == sim::render::LandmarkType::CentreCircle) truth_circle = f.to_robot(l.position).vec();
  }
  const bool circle_counts = truth_circle && truth_circle->norm() <= 3000.0;
  circles_truth += circle_counts ? 1 : 0;
  for (std::uint32_t i = 0; i < det.landmark_count; ++i) {
    const auto& l = det.landmarks[i];
    const Eigen::Vector2d p = l.position.vec();
    if (l.kind == LandmarkKind::centre_circle) {
      if (!truth_circle || (*truth_circle - p).norm() > 500.0) {
        ++circles_false;
        if (std::getenv("DETDBG")) std::fprintf(stderr, "FP circle at %.0f %.0f score %.2f\n", p.x(), p.y(), double(l.score));
      } else if (circle_counts) {
        ++circles_found;
        circle_error_mm.push_back((*truth_circle - p).norm());
      }
      continue;
    }
    double best = 1e9;
    sim::render::LandmarkType best_type{};
    for (const auto& t : f.truth.landmarks) {
      const double d = (f.to_robot(t.position).vec() - p).norm();
      const bool same_family = is_corner(l.kind) ? (t.type == sim::render::LandmarkType::LCorner ||
                                                    t.type == sim::render::LandmarkType::TCorner ||
                                                    t.type == sim::render::LandmarkType::XCorner)
                                                 : t.type == truth_type(l.kind);
      if (same_family && d < best) {
        best = d;
        best_type = t.type;
      }
    }
    const double tol = 150.0 + 0.08 * p.norm();
    if (is_corner(l.kind)) {
      ++corners;
      corners_right_type += (best < tol && best_type == truth_type(l.kind)) ? 1 : 0;
    } else if (l.kind == LandmarkKind::penalty_mark) {
      // The centre mark is the same cross (detection cannot tell it from a
      // penalty mark without the circle): counted apart.
      if ((f.to_robot(FieldPoint(0.0, 0.0)).vec() - p).norm() < tol) {
        ++centre_marks;
        continue;
      }
      ++marks;
      marks_true += best < tol ? 1 : 0;
      if (best >= tol && std::getenv("DETDBG")) {
        const auto px = f.camera.ground_to_pixel(l.position);
        std::fprintf(stderr, "FP mark at %.0f %.0f px %.0f %.0f nearest true mark %.0f mm\n", p.x(), p.y(),
                     px ? px->x() : -1.0, px ? px->y() : -1.0, best);
      }
    } else if (l.kind == LandmarkKind::goal_post) {
      ++posts;
      posts_true += best < tol ? 1 : 0;
      if (best >= tol && std::getenv("DETDBG")) std::fprintf(stderr, "FP post at %.0f %.0f (nearest %.0f mm)\n", p.x(), p.y(), best);
    }
  }
}

namespace {

/// Robots: one detection for at most one robot, the nearest pairs first,
/// over every robot in the picture (a detection of a robot that does not
/// count, its feet out of view say, is not another robot's).
struct RobotAssignment {
  std::vector<const DetectedRobot*> assigned;  // per truth robot
  std::vector<char> detection_used;            // per detection
};

RobotAssignment assign_robots(const Frame& f, const Detections& det) {
  RobotAssignment result{std::vector<const DetectedRobot*>(f.truth.robots.size(), nullptr),
                         std::vector<char>(det.robot_count, 0)};
  auto& assigned = result.assigned;
  auto& detection_used = result.detection_used;
  struct Pair {
    double distance;
    std::size_t truth, detection;
  };
  std::vector<Pair> pairs;
  for (std::size_t t = 0; t < f.truth.robots.size(); ++t) {
    const Eigen::Vector2d g = f.to_robot(f.truth.robots[t].ground_point).vec();
    for (std::uint32_t i = 0; i < det.robot_count; ++i) {
      const double d = (det.robots[i].position.vec() - g).norm();
      if (d < 150.0 + 0.25 * g.norm()) pairs.push_back({d, t, i});
    }
  }
  std::sort(pairs.begin(), pairs.end(), [](const Pair& a, const Pair& b) { return a.distance < b.distance; });
  for (const auto& pair : pairs) {
    if (assigned[pair.truth] || detection_used[pair.detection]) continue;
    assigned[pair.truth] = &det.robots[pair.detection];
    detection_used[pair.detection] = 1;
  }
  return result;
}

}  // namespace

void Scores::add_robots(const Frame& f, const Detections& det) {
  const RobotAssignment pairs = assign_robots(f, det);
  const auto& assigned = pairs.assigned;
  const auto& detection_used = pairs.detection_used;
  for (std::size_t t = 0; t < f.truth.robots.size(); ++t) {
    const auto& r = f.truth.robots[t];
    const Eigen::Vector2d g = f.to_robot(r.ground_point).vec();
    const bool feet_visible = r.ground_pixel && std::abs(r.box.v1 - r.ground_pixel->y()) < 25.0 &&
                              r.box.v1 + 3 < f.camera.height();
    if (!r.ground_point_in_image || r.visible_fraction < 0.5 || !feet_visible || g.norm() > 4000.0) continue;
    ++robots_truth;
    if (!assigned[t] && std::getenv("DETDBG")) {
      std::fprintf(stderr, "MISSED robot box %d %d %d %d at %.0f %.0f\n", r.box.u0, r.box.v0, r.box.u1, r.box.v1, g.x(), g.y());
    }
    if (const DetectedRobot* d = assigned[t]) {
      ++robots_found;
      robot_rel_error.push_back((d->position.vec() - g).norm() / g.norm());
      robot_range_bias.push_back((d->position.vec().norm() - g.norm()) / g.norm());
      if (robot_rel_error.back() > 0.1 && std::getenv("DETDBG")) {
        std::fprintf(stderr, "FAR robot box %d %d %d %d at %.0f %.0f detected at %.0f %.0f box %d %d %d %d\n", r.box.u0,
                     r.box.v0, r.box.u1, r.box.v1, g.x(), g.y(), d->position.x, d->position.y, d->u0, d->v0, d->u1, d->v1);
      }
      if (d->team != 0) {
        ++team_known;
        team_correct += d->team == r.team ? 1 : 0;
      }
    }
  }
  for (std::uint32_t i = 0; i < det.robot_count; ++i) {
    const Eigen::Vector2d p = det.robots[i].position.vec();
    if (p.norm() > 4000.0) continue;
    ++robot_detections;
    // True: the detection of a robot in the picture; a second detection of
    // the same robot counts as false.
    const bool real = detection_used[i] != 0;
    robot_true_detections += real ? 1 : 0;
    if (!real && std::getenv("DETDBG")) {
      std::fprintf(stderr, "FP robot box %d %d %d %d at %.0f %.0f\n", det.robots[i].u0, det.robots[i].v0,
                   det.robots[i].u1, det.robots[i].v1, p.x(), p.y());
      for (const auto& r : f.truth.robots) {
        const Eigen::Vector2d g = f.to_robot(r.ground_point).vec();
        std::fprintf(stderr, "   truth box %d %d %d %d at %.0f %.0f vis %.2f\n", r.box.u0, r.box.v0, r.box.u1, r.box.v1,
                     g.x(), g.y(), r.visible_fraction);
      }
    }
  }
}

void Scores::add_ball(const Frame& f, const Detections& det) {
  std::optional<Eigen::Vector2d> ball;
  if (f.truth.ball) ball = f.to_robot(f.truth.ball->position).vec();
  const bool ball_counts = ball && f.truth.ball->visible_fraction >= 0.5 && ball->norm() <= 3000.0 &&
                           f.camera.intrinsics().contains(f.truth.ball->centre);
  balls_truth += ball_counts ? 1 : 0;
  if (det.ball.valid) {
    const Eigen::Vector2d p = det.ball.position.vec();
    if (!ball || (p - *ball).norm() > 0.3 * ball->norm() + 100.0) {
      ++balls_false;
    } else if (ball_counts) {
      ++balls_found;
      ball_rel_error.push_back((p - *ball).norm() / ball->norm());
    }
  }
}

std::string Scores::report() const {
  std::ostringstream s;
  auto ratio = [](int a, int b) { return b > 0 ? static_cast<double>(a) / b : 0.0; };
  s << "lines: " << line_px.size() << " sampled points, within 2 px " << 100.0 * line_share_within(2.0)
    << "%, median " << percentile(line_px, 0.5) << " px, p95 " << percentile(line_px, 0.95) << " px\n";
  s << "centre circle (<= 3 m): found " << circles_found << "/" << circles_truth << ", false " << circles_false
    << ", error median " << percentile(circle_error_mm, 0.5) << " mm, p95 " << percentile(circle_error_mm, 0.95)
    << " mm, max " << percentile(circle_error_mm, 1.0) << " mm\n";
  s << "robots (<= 4 m): recall " << 100.0 * ratio(robots_found, robots_truth) << "% (" << robots_found << "/"
    << robots_truth << "), precision " << 100.0 * ratio(robot_true_detections, robot_detections) << "% ("
    << robot_true_detections << "/" << robot_detections << "), error/distance median "
    << 100.0 * percentile(robot_rel_error, 0.5) << "%, p95 " << 100.0 * percentile(robot_rel_error, 0.95)
    << "%, max " << 100.0 * percentile(robot_rel_error, 1.0) << "%, range error/distance median "
    << 100.0 * percentile(robot_range_bias, 0.5) << "%; team known " << team_known << ", correct "
    << team_correct << "\n";
  s << "ball (<= 3 m): found " << balls_found << "/" << balls_truth << ", false " << balls_false
    << ", error/distance median " << 100.0 * percentile(ball_rel_error, 0.5) << "%, p95 "
    << 100.0 * percentile(ball_rel_error, 0.95) << "%, max " << 100.0 * percentile(ball_rel_error, 1.0) << "%\n";
  s << "corners: " << corners_right_type << "/" << corners << " at a true corner of the same type; penalty marks "
    << marks_true << "/" << marks << " true (" << centre_marks << " more on the centre mark); goal posts " << posts_true << "/" << posts << " true\n";
  return s.str();
}

}  // namespace slat::perception::detection::test
