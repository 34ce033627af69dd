// bench_preprocessing: image preprocessing per 640x480 frame, stage by stage
// (segmentation, field boundary, line candidates, moving-object candidates),
// on a sim render and on the real NAO v6 images when SLAT_REAL_DATA (or
// ../shared/datasets/nao-v6-field-poses next to the source) holds them.
#include "slat/core/angle.hpp"
#include "slat/core/field.hpp"
#include "slat/core/nao_kinematics.hpp"
#include "slat/perception/preprocessing/preprocessing.hpp"
#include "slat/perception/preprocessing/real_data.hpp"
#include "slat/sim/render/renderer.hpp"
#include "slat/sim/render/yuyv.hpp"

#include <benchmark/benchmark.h>
#include <opencv2/imgcodecs.hpp>

#include <string>
#include <vector>

namespace {

namespace pre = slat::perception::preprocessing;
namespace core = slat::core;
namespace render = slat::sim::render;

struct Frame {
  std::string name;
  std::vector<std::uint8_t> yuyv;
  core::CameraModel camera;
};

const std::string kSource = SLAT_BENCH_SOURCE_DIR;

std::vector<Frame> frames() {
  std::vector<Frame> out;
  const core::CameraConfig config = core::load_camera_config(kSource + "/config");
  const core::FieldModel field = core::FieldModel::load(kSource + "/config");
  render::Renderer renderer(field);
  const std::vector<render::RenderRobot> robots{{core::RobotPose(0, 0, 1.0), 2, 1},
                                                 {core::RobotPose(300, 1500, 0.0), 1, 2}};
  Frame f{"render", std::vector<std::uint8_t>(render::yuyv_size(640, 480)),
          pre::real_camera(config, core::CameraId::upper, {0.0552, 0.1257, -0.0186, -0.0627}, 640, 480)};
  render::RenderScene scene;
  scene.robots = robots;
  scene.ball = core::Point2<core::FieldFrame>(500, 700);
  renderer.render(scene, render::CameraView::of_robot(core::RobotPose(1300, 1220, core::deg_to_rad(-135)), f.camera), f.yuyv);
  out.push_back(std::move(f));
  if (const auto dir = pre::real_data_dir(kSource + "/../shared/datasets/nao-v6-field-poses")) {
    const core::CameraConfig real_config = pre::real_camera_config(kSource + "/config");  // the dataset robot's
    for (int n = 1; n <= 5; ++n) {
      const auto pose = *dir / ("pose" + std::to_string(n));
      const auto rec = pre::read_real_record(pose / "record.csv");
      const cv::Mat bgr = cv::imread((pose / "imagetop.jpg").string(), cv::IMREAD_COLOR);
      if (bgr.empty()) continue;
      Frame r{"real" + std::to_string(n), std::vector<std::uint8_t>(render::yuyv_size(bgr.cols, bgr.rows)),
              pre::real_camera(real_config, core::CameraId::upper, rec, bgr.cols, bgr.rows)};
      render::bgr_to_yuyv(bgr, r.yuyv);
      out.push_back(std::move(r));
    }
  }
  return out;
}

const std::vector<Frame>& all_frames() {
  static const std::vector<Frame> f = frames();
  return f;
}
const pre::ColorTable& table() {
  static const pre::ColorTable t = pre::ColorTable::load(kSource + "/config");
  return t;
}

enum class Stage { segmentation, boundary, lines, objects, all };

void run_stage(benchmark::State& state, const Frame& f, Stage stage) {
  const pre::YuyvView view{f.yuyv, f.camera.width(), f.camera.height()};
  pre::ClassImage classes;
  pre::segment(view, f.camera, table(), classes);
  const auto boundary = pre::find_field_boundary(classes, view, f.camera);
  pre::Preprocessor all(table());
  pre::PreprocessingOutput out;
  for (auto _ : state) {
    switch (stage) {
      case Stage::segmentation:
        pre::segment(view, f.camera, table(), classes);
        benchmark::DoNotOptimize(classes.classes.data());
        break;
      case Stage::boundary: benchmark::DoNotOptimize(pre::find_field_boundary(classes, view, f.camera)); break;
      case Stage::lines: benchmark::DoNotOptimize(pre::find_line_candidates(classes, boundary, f.camera)); break;
      case Stage::objects: benchmark::DoNotOptimize(pre::find_moving_objects(classes, boundary, f.camera)); break;
      case Stage::all:
        all.run(view, f.camera, out);
        benchmark::DoNotOptimize(out.lines.count);
        break;
    }
  }
}

const int registered = [] {
  const std::pair<const char*, Stage> stages[] = {{"segmentation", Stage::segmentation}, {"boundary", Stage::boundary},
                                                  {"lines", Stage::lines}, {"objects", Stage::objects},
                                                  {"all", Stage::all}};
  for (const Frame& f : all_frames()) {
    for (const auto& [name, stage] : stages) {
      benchmark::RegisterBenchmark(("preprocessing/" + f.name + "/" + name).c_str(),
                                   [&f, stage](benchmark::State& s) { run_stage(s, f, stage); })
          ->Unit(benchmark::kMicrosecond);
    }
  }
  return 0;
}();

}  // namespace

BENCHMARK_MAIN();
