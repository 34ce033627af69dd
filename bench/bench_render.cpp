// One synthetic camera frame: the upper camera at 640x480 and the lower at
// 320x240, with ten robots and the ball on the field, with and without the
// ground truth (which adds an id buffer and the visibility scan).
#include "slat/core/field.hpp"
#include "slat/core/nao_kinematics.hpp"
#include "slat/sim/render/renderer.hpp"

#include <benchmark/benchmark.h>

#include <cstdint>
#include <vector>

namespace {

using namespace slat;

struct Setup {
  core::FieldModel field = core::FieldModel::from_dimensions({});
  sim::render::Renderer renderer{field};
  std::vector<sim::render::RenderRobot> robots;

  Setup() {
    for (int i = 0; i < 10; ++i) {
      const int team = i < 5 ? 1 : 2;
      robots.push_back({core::RobotPose(-3500.0 + 800.0 * i, (i % 3 - 1) * 1200.0, 0.3 * i), team,
                        i % 5 + 1});
    }
  }
};

Setup& setup() {
  static Setup s;
  return s;
}

void render_frame(benchmark::State& state, core::CameraId id, bool with_truth) {
  Setup& s = setup();
  const core::CameraConfig config = core::CameraConfig::nao_v6();
  // Robot at the own penalty mark, looking over the field with the head
  // turned a little: the field, goals, robots and clutter all in view.
  const core::RobotPose pose(-3200.0, 400.0, 0.15);
  const auto camera = core::camera_model(config, id, config.upright(), 0.2,
                                         id == core::CameraId::upper ? 0.1 : 0.3);
  const auto view = sim::render::CameraView::of_robot(pose, camera);
  std::vector<std::uint8_t> buffer(sim::render::yuyv_size(camera.width(), camera.height()));
  sim::render::RenderScene scene;
  scene.robots = s.robots;
  scene.ball = core::Point2<core::FieldFrame>(-2500.0, 300.0);
  sim::render::Visibility truth;
  for (auto _ : state) {
    scene.frame_number++;
    s.renderer.render(scene, view, buffer, with_truth ? &truth : nullptr);
    benchmark::DoNotOptimize(buffer.data());
    benchmark::ClobberMemory();
  }
  state.SetLabel(std::to_string(camera.width()) + "x" + std::to_string(camera.height()));
}

void BM_RenderUpper640x480(benchmark::State& state) { render_frame(state, core::CameraId::upper, false); }
void BM_RenderUpper640x480WithTruth(benchmark::State& state) { render_frame(state, core::CameraId::upper, true); }
void BM_RenderLower320x240(benchmark::State& state) { render_frame(state, core::CameraId::lower, false); }
void BM_RenderLower320x240WithTruth(benchmark::State& state) { render_frame(state, core::CameraId::lower, true); }

BENCHMARK(BM_RenderUpper640x480)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RenderUpper640x480WithTruth)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RenderLower320x240)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RenderLower320x240WithTruth)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
