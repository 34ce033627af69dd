// Object detection per 640x480 frame (perception/detection) on rendered
// frames: random camera poses and robot layouts (the accuracy test's), with
// candidates from the renderer's truth, and, when perception/preprocessing
// is built, with the preprocessing's own candidates. Only detection is timed.
#include "../tests/perception/detection/harness.hpp"

#include "slat/perception/detection/detection.hpp"

#ifdef SLAT_BENCH_WITH_PREPROCESSING
#include "slat/perception/preprocessing/preprocessing.hpp"
#endif

#include <benchmark/benchmark.h>

#include <filesystem>
#include <random>
#include <vector>

namespace {

using namespace slat::perception;
namespace det = slat::perception::detection;

struct Input {
  det::test::Frame frame;
  LineCandidates lines;
  MovingObjectCandidates objects;
  FieldBoundary boundary;  // none for the truth candidates: no posts at the carpet's edge are looked for
};

const std::filesystem::path kConfig = std::filesystem::path(SLAT_SOURCE_DIR) / "config";

/// 32 frames of the upper camera (640x480; the lower one is 320x240).
const std::vector<Input>& truth_inputs() {
  static const std::vector<Input> inputs = [] {
    std::vector<Input> out;
    for (std::uint32_t seed = 1; out.size() < 32; ++seed) {
      Input in{det::test::random_frame(seed), {}, {}, {}};
      if (in.frame.camera.width() != 640) continue;
      std::mt19937 rng(seed * 7919u);
      in.lines = det::test::synthetic_line_candidates(in.frame, rng);
      in.objects = det::test::synthetic_object_candidates(in.frame, rng);
      out.push_back(std::move(in));
    }
    return out;
  }();
  return inputs;
}

template <class Run>
void over_frames(benchmark::State& state, const std::vector<Input>& inputs, Run run) {
  const auto params = det::DetectionParams::load(kConfig);
  std::size_t i = 0;
  Detections out;
  for (auto _ : state) {
    const Input& in = inputs[i++ % inputs.size()];
    run(in, params, out);
    benchmark::DoNotOptimize(&out);
    benchmark::ClobberMemory();
  }
  state.SetLabel("640x480, " + std::to_string(inputs.size()) + " frames");
}

void BM_DetectTruthCandidates(benchmark::State& state) {
  over_frames(state, truth_inputs(), [](const Input& in, const det::DetectionParams& p, Detections& out) {
    det::detect(in.lines, in.objects, in.boundary, in.frame.camera, in.frame.view(), p, out);
  });
}
BENCHMARK(BM_DetectTruthCandidates)->Unit(benchmark::kMicrosecond);

void BM_FieldFeaturesTruthCandidates(benchmark::State& state) {
  over_frames(state, truth_inputs(), [](const Input& in, const det::DetectionParams& p, Detections& out) {
    det::detect_field_features(in.lines, in.frame.camera, in.frame.view(), p, out);
  });
}
BENCHMARK(BM_FieldFeaturesTruthCandidates)->Unit(benchmark::kMicrosecond);

void BM_ObjectsTruthCandidates(benchmark::State& state) {
  over_frames(state, truth_inputs(), [](const Input& in, const det::DetectionParams& p, Detections& out) {
    det::detect_objects(in.objects, in.boundary, in.frame.camera, in.frame.view(), p, out);
  });
}
BENCHMARK(BM_ObjectsTruthCandidates)->Unit(benchmark::kMicrosecond);

#ifdef SLAT_BENCH_WITH_PREPROCESSING
const std::vector<Input>& preprocessed_inputs() {
  static const std::vector<Input> inputs = [] {
    std::vector<Input> out;
    preprocessing::Preprocessor pre = preprocessing::Preprocessor::load(kConfig);
    for (const Input& t : truth_inputs()) {
      Input in{t.frame, {}, {}, {}};
      preprocessing::PreprocessingOutput candidates;
      pre.run({in.frame.yuyv, in.frame.camera.width(), in.frame.camera.height()}, in.frame.camera, candidates);
      in.lines = candidates.lines;
      in.objects = candidates.objects;
      in.boundary = candidates.boundary;
      out.push_back(std::move(in));
    }
    return out;
  }();
  return inputs;
}

void BM_DetectPreprocessedCandidates(benchmark::State& state) {
  over_frames(state, preprocessed_inputs(), [](const Input& in, const det::DetectionParams& p, Detections& out) {
    det::detect(in.lines, in.objects, in.boundary, in.frame.camera, in.frame.view(), p, out);
  });
}
BENCHMARK(BM_DetectPreprocessedCandidates)->Unit(benchmark::kMicrosecond);

/// Robots, posts and the ball from the preprocessing's regions, given the
/// frame's field features (feet are looked for above its lines and circle)
/// or none (the baseline: the region's own feet). Both start from a copy of
/// a Detections, so that the difference is the markings' cost.
template <bool kWithMarkings>
void BM_ObjectsPreprocessed(benchmark::State& state) {
  const auto params = det::DetectionParams::load(kConfig);
  const auto& inputs = preprocessed_inputs();
  std::vector<Detections> features(inputs.size());
  for (std::size_t k = 0; k < inputs.size(); ++k) {
    if (kWithMarkings) {
      det::detect_field_features(inputs[k].lines, inputs[k].frame.camera, inputs[k].frame.view(), params, features[k]);
    }
  }
  std::size_t i = 0;
  Detections out;
  for (auto _ : state) {
    const std::size_t k = i++ % inputs.size();
    out = features[k];
    det::detect_objects(inputs[k].objects, inputs[k].boundary, inputs[k].frame.camera, inputs[k].frame.view(), params, out);
    benchmark::DoNotOptimize(&out);
    benchmark::ClobberMemory();
  }
  state.SetLabel(kWithMarkings ? "feet above the frame's lines and circle" : "baseline: no markings");
}
BENCHMARK(BM_ObjectsPreprocessed<false>)->Name("BM_ObjectsPreprocessed/baseline")->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ObjectsPreprocessed<true>)->Name("BM_ObjectsPreprocessed/with_markings")->Unit(benchmark::kMicrosecond);
#endif

}  // namespace

BENCHMARK_MAIN();
