// bench_keyframe: the keyframe gate's cost per frame against its baselines,
// side by side on the same frames: a robot walks towards two others, 8
// rendered 640x480 frames, each preprocessed once for the gate's inputs.
//   BM_EntropyGate      e_t of each frame against the previous (candidates
//                       only), the previous frame's k-d tree and line normals
//                       built beforehand, as the gate keeps them with its keyframe
//   BM_EntropyGateKeyframeTaken   what taking a frame as the new keyframe costs
//                       on top (its k-d tree and line normals)
//   BM_EntropyGateOneOff           entropy_score on bare candidates (slat-keyframe
//                       score): both of the above
//   BM_MovingObjectTerm, BM_StationaryObjectTerm, BM_DownsampleLines
//                       the parts of BM_EntropyGate
//   BM_EntropyGateWalk, BM_OrbGateWalk, BM_HistogramGateWalk
//                       a 2 s walk (60 more rendered frames, small steps)
//                       through each gate as it runs: keyframes taken where it
//                       decides, each frame timed (median_us, mean_us per frame)
//   BM_OrbGate          ORB detection and matching against the previous frame
//   BM_HistogramGate    grey-level histogram entropy
// The targets: the gate at most 0.1 ms per frame for up to 10
// moving-object candidates and 300 line points, and at least 50x cheaper
// than ORB. The *WorstCase variants score exactly that many.
#include <benchmark/benchmark.h>
#include <opencv2/core.hpp>

#include <algorithm>
#include <chrono>
#include <numeric>
#include <random>

#include "slat/core/angle.hpp"
#include "slat/core/field.hpp"
#include "slat/core/nao_kinematics.hpp"
#include "slat/perception/keyframe/baselines.hpp"
#include "slat/perception/keyframe/gate.hpp"
#include "slat/perception/keyframe/icp.hpp"
#include "slat/perception/preprocessing/preprocessing.hpp"
#include "slat/sim/render/renderer.hpp"
#include "slat/sim/render/yuyv.hpp"

namespace {

namespace core = slat::core;
namespace kf = slat::perception::keyframe;
namespace pre = slat::perception::preprocessing;
namespace render = slat::sim::render;

const std::string kSource = SLAT_SOURCE_DIR;

struct BenchFrame {
  kf::GateContent content;
  cv::Mat grey;
};

/// Renders the bench scene (a still robot, a walker, the ball) from the
/// watcher's pose and preprocesses it, as slat-perception would.
class BenchCamera {
 public:
  BenchCamera()
      : config_(core::load_camera_config(kSource + "/config")),
        field_(core::FieldModel::load(kSource + "/config")),
        renderer_(field_),
        preprocessor_(pre::Preprocessor::load(kSource + "/config")),
        camera_(core::camera_model(config_, core::CameraId::upper, core::TorsoState{}, 0.0, 0.2)) {}

  BenchFrame frame(const core::RobotPose& watcher, double walker_x, const kf::OdometryPose& odometry, int number) {
    const std::vector<render::RenderRobot> robots{{watcher, 1, 1, false},
                                                  {core::RobotPose(-700, 400, 3.0), 2, 1, true},
                                                  {core::RobotPose(walker_x, -900, 1.5), 2, 2, true}};
    render::RenderScene scene;
    scene.robots = robots;
    scene.ball = core::Point2<core::FieldFrame>(-1200, 300);
    scene.frame_number = static_cast<std::uint64_t>(number);
    std::vector<std::uint8_t> yuyv(render::yuyv_size(camera_.width(), camera_.height()));
    renderer_.render(scene, render::CameraView::of_robot(watcher, camera_), yuyv);
    pre::PreprocessingOutput out;
    preprocessor_.run({yuyv, camera_.width(), camera_.height()}, camera_, out);
    BenchFrame f;
    f.content = {kf::ground_points(out.objects), kf::ground_points(out.lines), odometry};
    const cv::Mat packed(camera_.height(), camera_.width(), CV_8UC2, yuyv.data());
    cv::extractChannel(packed, f.grey, 0);
    return f;
  }

 private:
  core::CameraConfig config_;
  core::FieldModel field_;
  render::Renderer renderer_;
  pre::Preprocessor preprocessor_;
  core::CameraModel camera_;
};

std::vector<BenchFrame> walk_frames() {
  BenchCamera camera;
  std::vector<BenchFrame> frames;
  for (int i = 0; i < 8; ++i) {
    const core::RobotPose pose(-2500 + 40.0 * i, -200, core::deg_to_rad(5.0 * i));
    frames.push_back(camera.frame(pose, -1000 + 30.0 * i, kf::OdometryPose(40.0 * i, 0, core::deg_to_rad(5.0 * i)), i));
  }
  return frames;
}

// A 2 s walk at 30 frames/s: 150 mm/s forward and turning 0.2 rad/s
// towards a still and a walking robot, as the gate sees a walk (frame to
// frame small changes, the reference kept over several frames).
struct Sequence {
  std::vector<BenchFrame> frames;
  std::vector<Eigen::Vector2d> self_velocity;  // robot frame, mm/s
};

Sequence walk_sequence() {
  BenchCamera camera;
  constexpr int kFrames = 60;
  constexpr double kDt = 1.0 / 30, kSpeed = 150, kTurn = 0.2;
  Sequence seq;
  for (int i = 0; i < kFrames; ++i) {
    const double t = kDt * i, heading = kTurn * t;
    const core::RobotPose pose(-2500 + kSpeed * t, -200, heading);
    seq.frames.push_back(camera.frame(pose, -1000 + 200 * t, kf::OdometryPose(kSpeed * t, 0, heading), i));
    seq.self_velocity.push_back(Eigen::Rotation2Dd(-heading) * Eigen::Vector2d(kSpeed, 0));
  }
  return seq;
}

const Sequence& sequence() {
  static const auto s = walk_sequence();
  return s;
}

const std::vector<BenchFrame>& frames() {
  static const auto f = walk_frames();
  return f;
}

kf::GateFrame gate_frame(const BenchFrame& f) {
  return {f.content.moving, f.content.lines, f.content.odometry, {200, 0}, f.grey};
}

/// The rendered frames as keyframes, each prepared once (k-d tree, normals).
std::vector<kf::KeyframeReference> references(const kf::StationaryObjectParams& params) {
  std::vector<kf::KeyframeReference> out;
  for (const auto& f : frames()) out.emplace_back(f.content, params);
  return out;
}

void rendered_counters(benchmark::State& state) {
  const auto& fs = frames();
  double moving = 0, lines = 0;
  for (const auto& f : fs) {
    moving += static_cast<double>(f.content.moving.size());
    lines += static_cast<double>(f.content.lines.size());
  }
  state.counters["moving"] = moving / static_cast<double>(fs.size());
  state.counters["line_points"] = lines / static_cast<double>(fs.size());
}

/// The baseline of our two additions to E: the thesis's, one way and over
/// every line point.
kf::EntropyGateParams thesis_error() {
  kf::EntropyGateParams params;
  params.stationary.symmetric_error = false;
  params.stationary.max_range_mm = 0;
  return params;
}

/// The gate on each rendered frame against the one before, as a keyframe.
void entropy_gate_on_rendered(benchmark::State& state, const kf::EntropyGateParams& params) {
  const auto& fs = frames();
  const auto refs = references(params.stationary);
  std::size_t i = 1;
  double iterations = 0, scored = 0;
  for (auto _ : state) {
    const auto score = kf::entropy_score(refs[i - 1], gate_frame(fs[i]), params);
    benchmark::DoNotOptimize(score);
    iterations += score.stationary.icp_iterations;
    ++scored;
    i = i + 1 == fs.size() ? 1 : i + 1;
  }
  rendered_counters(state);
  state.counters["icp_iterations"] = iterations / scored;
}

void BM_EntropyGate(benchmark::State& state) { entropy_gate_on_rendered(state, {}); }
BENCHMARK(BM_EntropyGate)->Unit(benchmark::kMicrosecond);

void BM_EntropyGateThesisError(benchmark::State& state) { entropy_gate_on_rendered(state, thesis_error()); }
BENCHMARK(BM_EntropyGateThesisError)->Unit(benchmark::kMicrosecond);

void BM_EntropyGateKeyframeTaken(benchmark::State& state) {
  const auto& fs = frames();
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(kf::KeyframeReference(fs[i].content, kf::EntropyGateParams{}.stationary));
    i = (i + 1) % fs.size();
  }
  rendered_counters(state);
}
BENCHMARK(BM_EntropyGateKeyframeTaken)->Unit(benchmark::kMicrosecond);

void BM_EntropyGateOneOff(benchmark::State& state) {
  const auto& fs = frames();
  const kf::EntropyGateParams params;
  std::size_t i = 1;
  for (auto _ : state) {
    benchmark::DoNotOptimize(kf::entropy_score(fs[i - 1].content, gate_frame(fs[i]), params));
    i = i + 1 == fs.size() ? 1 : i + 1;
  }
  rendered_counters(state);
}
BENCHMARK(BM_EntropyGateOneOff)->Unit(benchmark::kMicrosecond);

void BM_MovingObjectTerm(benchmark::State& state) {
  const auto& fs = frames();
  const kf::MovingObjectParams params;
  std::size_t i = 1;
  for (auto _ : state) {
    benchmark::DoNotOptimize(kf::moving_object_term(fs[i - 1].content.moving, fs[i].content.moving, {200, 0}, params));
    i = i + 1 == fs.size() ? 1 : i + 1;
  }
  rendered_counters(state);
}
BENCHMARK(BM_MovingObjectTerm)->Unit(benchmark::kMicrosecond);

void BM_StationaryObjectTerm(benchmark::State& state) {
  const auto& fs = frames();
  const kf::StationaryObjectParams params;
  const auto refs = references(params);
  std::size_t i = 1;
  for (auto _ : state) {
    const auto since = fs[i - 1].content.odometry.inverse() * fs[i].content.odometry;
    benchmark::DoNotOptimize(kf::stationary_object_term(refs[i - 1].lines, fs[i].content.lines, since, params));
    i = i + 1 == fs.size() ? 1 : i + 1;
  }
  rendered_counters(state);
}
BENCHMARK(BM_StationaryObjectTerm)->Unit(benchmark::kMicrosecond);

void BM_DownsampleLines(benchmark::State& state) {
  const auto& fs = frames();
  std::vector<std::vector<Eigen::Vector2d>> points;
  for (const auto& f : fs) {
    auto& p = points.emplace_back();
    for (const auto& l : f.content.lines) p.push_back(l.vec());
  }
  const double cell = kf::IcpParams{}.downsample_cell_mm;
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(kf::downsample(points[i], cell));
    i = (i + 1) % points.size();
  }
  rendered_counters(state);
  double kept = 0;
  for (const auto& p : points) kept += static_cast<double>(kf::downsample(p, cell).size());
  state.counters["kept"] = kept / static_cast<double>(points.size());
}
BENCHMARK(BM_DownsampleLines)->Unit(benchmark::kMicrosecond);

// 10 moving-object candidates and 300 line points in both frames, the
// current ones moved a little.
struct WorstCase {
  kf::GateContent keyframe, current;
  WorstCase() {
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> x(500, 4000), y(-2000, 2000), jitter(-40, 40);
    for (int i = 0; i < 10; ++i) keyframe.moving.emplace_back(x(rng), y(rng));
    for (int i = 0; i < 300; ++i) {
      // Points on four lines, as a view of the field has them.
      const double s = (i % 75) * 40.0;
      const int line = i / 75;
      keyframe.lines.emplace_back(line % 2 ? 800 + s : 1500 + 700 * line, line % 2 ? -1500 + 1000 * line : -1500 + s);
    }
    for (const auto& p : keyframe.moving) current.moving.emplace_back(p.x + jitter(rng), p.y + jitter(rng));
    for (const auto& p : keyframe.lines) current.lines.emplace_back(p.x + 30, p.y - 20);
    current.odometry = kf::OdometryPose(30, -20, 0.01);
  }
  kf::GateFrame frame() const { return {current.moving, current.lines, current.odometry, {150, 0}, {}}; }
};

void entropy_gate_on_worst_case(benchmark::State& state, const kf::EntropyGateParams& params) {
  const WorstCase w;
  const kf::KeyframeReference reference(w.keyframe, params.stationary);
  const auto frame = w.frame();
  int iterations = 0;
  for (auto _ : state) {
    const auto score = kf::entropy_score(reference, frame, params);
    benchmark::DoNotOptimize(score);
    iterations = score.stationary.icp_iterations;
  }
  state.counters["icp_iterations"] = iterations;
}

void BM_EntropyGateWorstCase(benchmark::State& state) { entropy_gate_on_worst_case(state, {}); }
BENCHMARK(BM_EntropyGateWorstCase)->Unit(benchmark::kMicrosecond);

void BM_EntropyGateWorstCaseThesisError(benchmark::State& state) {
  entropy_gate_on_worst_case(state, thesis_error());
}
BENCHMARK(BM_EntropyGateWorstCaseThesisError)->Unit(benchmark::kMicrosecond);

void BM_EntropyGateWorstCaseKeyframeTaken(benchmark::State& state) {
  const WorstCase w;
  for (auto _ : state) benchmark::DoNotOptimize(kf::KeyframeReference(w.keyframe, kf::EntropyGateParams{}.stationary));
}
BENCHMARK(BM_EntropyGateWorstCaseKeyframeTaken)->Unit(benchmark::kMicrosecond);

void BM_MovingObjectTermWorstCase(benchmark::State& state) {
  const WorstCase w;
  const kf::MovingObjectParams params;
  for (auto _ : state) {
    benchmark::DoNotOptimize(kf::moving_object_term(w.keyframe.moving, w.current.moving, {150, 0}, params));
  }
}
BENCHMARK(BM_MovingObjectTermWorstCase)->Unit(benchmark::kMicrosecond);

/// Each frame of the walk through a gate (fresh at each iteration), timed
/// one by one: the median and mean per frame, keyframes included.
void run_sequence(benchmark::State& state, kf::GateMethod method) {
  const auto& seq = sequence();
  kf::GateParams params;
  params.method = method;
  std::vector<double> us;
  int keyframes = 0;
  double iterations = 0;
  for (auto _ : state) {
    auto gate = kf::make_gate(params);
    keyframes = 0;
    iterations = 0;
    for (std::size_t i = 0; i < seq.frames.size(); ++i) {
      const auto& f = seq.frames[i];
      const kf::GateFrame frame{f.content.moving, f.content.lines, f.content.odometry, seq.self_velocity[i], f.grey};
      const auto start = std::chrono::steady_clock::now();
      const auto score = gate->decide(frame);
      us.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count());
      benchmark::DoNotOptimize(score);
      keyframes += score.keyframe ? 1 : 0;
      iterations += score.stationary.icp_iterations;
    }
  }
  std::vector<double> sorted = us;
  std::sort(sorted.begin(), sorted.end());
  double lines = 0, moving = 0;
  for (const auto& f : seq.frames) {
    lines += static_cast<double>(f.content.lines.size());
    moving += static_cast<double>(f.content.moving.size());
  }
  state.counters["line_points"] = lines / static_cast<double>(seq.frames.size());
  state.counters["moving"] = moving / static_cast<double>(seq.frames.size());
  state.counters["frames"] = static_cast<double>(seq.frames.size());
  state.counters["keyframes"] = keyframes;
  if (method == kf::GateMethod::entropy) {
    state.counters["icp_iterations"] = iterations / static_cast<double>(seq.frames.size());
  }
  state.counters["median_us"] = sorted[sorted.size() / 2];
  state.counters["mean_us"] = std::accumulate(us.begin(), us.end(), 0.0) / static_cast<double>(us.size());
}

void BM_EntropyGateWalk(benchmark::State& state) { run_sequence(state, kf::GateMethod::entropy); }
BENCHMARK(BM_EntropyGateWalk)->Unit(benchmark::kMillisecond);

void BM_OrbGateWalk(benchmark::State& state) { run_sequence(state, kf::GateMethod::orb); }
BENCHMARK(BM_OrbGateWalk)->Unit(benchmark::kMillisecond);

void BM_HistogramGateWalk(benchmark::State& state) { run_sequence(state, kf::GateMethod::histogram); }
BENCHMARK(BM_HistogramGateWalk)->Unit(benchmark::kMillisecond);

void BM_OrbGate(benchmark::State& state) {
  const auto& fs = frames();
  kf::OrbGate gate({});
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(gate.decide(gate_frame(fs[i])));
    i = (i + 1) % fs.size();
  }
}
BENCHMARK(BM_OrbGate)->Unit(benchmark::kMicrosecond);

void BM_HistogramGate(benchmark::State& state) {
  const auto& fs = frames();
  kf::HistogramGate gate({});
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(gate.decide(gate_frame(fs[i])));
    i = (i + 1) % fs.size();
  }
}
BENCHMARK(BM_HistogramGate)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
