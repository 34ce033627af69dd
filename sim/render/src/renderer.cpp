// The renderer's frame: the view checked, the background, the objects far
// to near, the truth from the id buffer, then what the camera adds.
#include "render_internal.hpp"

#include <string>

namespace slat::sim::render {

using namespace detail;

namespace {

void check_view(const RenderScene& scene, const CameraView& view, std::span<std::uint8_t> yuyv) {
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
}

}  // namespace

Renderer::Impl::Impl(const core::FieldModel& f, RenderOptions o) : field(f), opt(std::move(o)) {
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
  build_noise(rng);
}

Renderer::Impl::BallDraw Renderer::Impl::draw_objects(const RenderScene& scene) {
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
  return ball;
}

void Renderer::Impl::render(const RenderScene& scene, const CameraView& view, std::span<std::uint8_t> yuyv,
                            Visibility* truth) {
  check_view(scene, view, yuyv);
  const auto& ki = view.intrinsics;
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
  const RobotSolids robot_solids = add_robots(scene);
  const BallDraw ball = draw_objects(scene);

  if (truth) fill_truth(scene, robot_solids, ball, *truth);

  motion_blur(scene.turn_rate_rad_s);

  pack(yuyv, scene.frame_number);
}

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