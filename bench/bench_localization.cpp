// MR-SLAT localization (perception/localization): the per-frame prediction
// and a keyframe's measurement update on a filter holding the own robot, 5
// teammates, T opponent tracks and the ball, with H hypotheses; and how the
// cost grows with T and H. The inputs are the localization tests' synthetic
// world (tests/perception/localization/synthetic.hpp). Baseline, side by
// side: one range/bearing update through a textbook dense EKF (full
// Jacobian, P = (I - K H) P) against the filter's sparse one, same state.
#include "../tests/perception/localization/synthetic.hpp"

#include "slat/perception/localization/localizer.hpp"
#include "slat/perception/localization/pose_from_one_frame.hpp"
#include "slat/perception/team/team_message.hpp"

#include <benchmark/benchmark.h>

#include <Eigen/Cholesky>

#include <map>
#include <memory>
#include <optional>
#include <tuple>
#include <vector>

namespace {

using namespace slat;
using namespace slat::perception;
using namespace slat::perception::localization;
using localization::testing::kFrame;
using localization::testing::SeenRobot;
using localization::testing::SyntheticWorld;

constexpr int kTeammates = 5;

struct Setup {
  SyntheticWorld world{1};
  LocalizationParams params;
  std::optional<Localizer> localizer;
  core::RobotPose truth{-1500.0, 0.0, 0.0};
  std::vector<core::RobotPose> mates;
  std::vector<SeenRobot> opponents;
  core::Point2<core::FieldFrame> ball{0.0, 300.0};
  ViewCone view{0.0, 0.9, 6000.0};
  core::Nanoseconds stamp = kFrame;
  std::uint32_t sequence = 1;
  Detections keyframe;

  net::TeamMeasurement message(int player, core::Nanoseconds at) {
    const auto& pose = mates[static_cast<std::size_t>(player - 2)];
    std::vector<SeenRobot> seen = opponents;
    seen.push_back({truth.position(), 1});
    net::TeamMeasurement m = team_message(world.see(pose, {0.0, 0.9, 6000.0}, seen, ball), at, core::OdometryDelta(), 0.5);
    m.player = player;
    m.sequence = sequence++;
    m.pose_x_mm = pose.x();
    m.pose_y_mm = pose.y();
    m.pose_theta_rad = pose.theta();
    m.pose_covariance = {900.0, 0, 0, 0, 900.0, 0, 0, 0, 4e-4};
    return m;
  }

  Setup(int tracks, int hypotheses, bool camera_correlation) {
    // Keep exactly H hypotheses: nothing pruned or merged, no branching
    // beyond the bound.
    if (!camera_correlation) params.association.camera_error.correlation_s = 0.0;
    params.association.max_hypotheses = static_cast<std::size_t>(hypotheses);
    params.association.prune_log_weight = -1e12;
    params.association.merge_distance_mm = -1.0;
    params.tracks.max_tracks = 10;
    localizer.emplace(params, world.field(), 1, 1);
    std::vector<PoseGuess> guesses;
    for (int h = 0; h < hypotheses; ++h) {
      guesses.push_back({core::RobotPose(truth.x() + 20.0 * h, truth.y(), truth.theta()),
                         Eigen::Vector3d(1e4, 1e4, 0.01).asDiagonal()});
    }
    localizer->reset(guesses, stamp);
    for (int t = 0; t < tracks; ++t) {
      opponents.push_back({{-500.0 + 600.0 * (t % 5), -1800.0 + 900.0 * (t % 5) + 450.0 * (t / 5)}, 2});
    }
    for (int p = 0; p < kTeammates; ++p) mates.emplace_back(-3000.0 + 600.0 * p, 2000.0 - 800.0 * p, -0.5);
    // Two seconds of play: tracks start, teammates enter.
    for (int i = 0; i < 60; ++i) {
      stamp += kFrame;
      localizer->predict(stamp, core::OdometryDelta());
      if (i % 3 == 0) localizer->update_keyframe(stamp, world.see(truth, view, opponents, ball), view);
      if (i % 12 == 0) {
        for (int p = 2; p < 2 + kTeammates; ++p) localizer->add_teammate_message(message(p, stamp));
      }
    }
    keyframe = world.see(truth, view, opponents, ball);
  }
};

/// camera_correlation false: the camera's error taken as white (the
/// baseline of association.camera_error).
Setup& setup(int tracks, int hypotheses, bool camera_correlation = true) {
  static std::map<std::tuple<int, int, bool>, std::unique_ptr<Setup>> cache;
  auto& s = cache[{tracks, hypotheses, camera_correlation}];
  if (!s) s = std::make_unique<Setup>(tracks, hypotheses, camera_correlation);
  return *s;
}

void label(benchmark::State& state, const Localizer& l) {
  const auto& h = l.best();
  state.counters["hypotheses"] = static_cast<double>(l.hypotheses().size());
  state.counters["tracks"] = static_cast<double>(h.tracks.size());
  state.counters["teammates"] = static_cast<double>(h.ekf.robot_count() - 1);
  state.counters["state_dim"] = static_cast<double>(h.ekf.dim());
}

// --- per frame --------------------------------------------------------------

void BM_Predict(benchmark::State& state) {
  Setup& s = setup(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  constexpr int kFrames = 30;  // one second: snapshots for late messages included
  std::optional<Localizer> l;
  for (auto _ : state) {
    state.PauseTiming();
    l.reset();  // freeing a copy is not what is measured
    l.emplace(*s.localizer);
    core::Nanoseconds t = s.stamp;
    state.ResumeTiming();
    for (int i = 0; i < kFrames; ++i) {
      t += kFrame;
      l->predict(t, core::OdometryDelta(6.0, 0.0, 0.01));
    }
    benchmark::DoNotOptimize(l->best().ekf.state().data());
  }
  label(state, *s.localizer);
  state.counters["us_per_predict"] = benchmark::Counter(static_cast<double>(state.iterations()) * kFrames * 1e-6,
                                                        benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

// --- per keyframe -----------------------------------------------------------

void BM_KeyframeUpdate(benchmark::State& state) {
  Setup& s = setup(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)), state.range(2) != 0);
  std::optional<Localizer> l;
  for (auto _ : state) {
    state.PauseTiming();
    l.reset();
    l.emplace(*s.localizer);
    state.ResumeTiming();
    l->update_keyframe(s.stamp, s.keyframe, s.view);
    benchmark::DoNotOptimize(l->best().ekf.state().data());
  }
  label(state, *s.localizer);
  const auto& d = s.keyframe;
  state.counters["landmarks"] = d.landmark_count;
  state.counters["lines"] = d.line_count;
  state.counters["robots"] = d.robot_count;
}

/// One teammate's message, in order (at the latest stamp) or 0.3 s late
/// (restore a snapshot and re-apply 9 frames and 3 keyframes).
void BM_TeammateMessage(benchmark::State& state) {
  Setup& s = setup(5, static_cast<int>(state.range(0)));
  const bool late = state.range(1) != 0;
  // Fresh messages from player 2 after the set-up's last one.
  Localizer base = *s.localizer;
  core::Nanoseconds t = s.stamp;
  for (int i = 0; i < 12; ++i) {
    t += kFrame;
    base.predict(t, core::OdometryDelta(6.0, 0.0, 0.01));
    if (i % 3 == 2) base.update_keyframe(t, s.keyframe, s.view);
  }
  const net::TeamMeasurement m = s.message(2, late ? t - 9 * kFrame : t);
  std::optional<Localizer> l;
  for (auto _ : state) {
    state.PauseTiming();
    l.reset();
    l.emplace(base);
    state.ResumeTiming();
    benchmark::DoNotOptimize(l->add_teammate_message(m));
  }
  label(state, base);
}

/// A keyframe of the own robot and one message of each of the 5 teammates.
void BM_KeyframeAndTeamMessages(benchmark::State& state) {
  Setup& s = setup(5, static_cast<int>(state.range(0)));
  std::vector<net::TeamMeasurement> messages;
  for (int p = 2; p < 2 + kTeammates; ++p) messages.push_back(s.message(p, s.stamp));
  std::optional<Localizer> l;
  for (auto _ : state) {
    state.PauseTiming();
    l.reset();
    l.emplace(*s.localizer);
    state.ResumeTiming();
    l->update_keyframe(s.stamp, s.keyframe, s.view);
    for (const auto& m : messages) l->add_teammate_message(m);
    benchmark::DoNotOptimize(l->best().ekf.state().data());
  }
  label(state, *s.localizer);
}

// --- baseline: one measurement, dense against sparse ------------------------

void BM_RangeBearingUpdate(benchmark::State& state) {
  const bool dense = state.range(0) != 0;
  Setup& s = setup(5, 1);
  const AugmentedEkf base = s.localizer->best().ekf;
  PolarMeasurement m;
  m.z << 2000.0, 0.3;
  m.R = Eigen::Vector2d(1e4, 1e-3).asDiagonal();
  const Eigen::Vector2d landmark = (base.robot_pose(0) * core::Point2<core::RobotFrame>(polar_to_point(m.z))).vec();
  const int n = base.dim();
  for (auto _ : state) {
    state.PauseTiming();
    AugmentedEkf ekf = base;
    state.ResumeTiming();
    if (!dense) {
      benchmark::DoNotOptimize(ekf.range_bearing(0, -1, landmark, m, true));
      // A single map measurement waits for the rest of the state: reading
      // the covariance applies it, so that both sides do the whole update.
      benchmark::DoNotOptimize(ekf.covariance().data());
    } else {
      localization::testing::textbook_map_update(ekf.mutable_state(), ekf.mutable_covariance(), landmark, m);
      benchmark::DoNotOptimize(ekf.covariance().data());
    }
  }
  state.counters["state_dim"] = n;
  state.SetLabel(dense ? "dense textbook EKF (baseline)" : "sparse AugmentedEkf");
}

/// What a relocalization costs once: the keyframe's explanations over
/// +-2 sigma of the widened pose (1.6 m, 1.2 rad) from a 500 mm, pi/8 grid,
/// against the whole field half of a robot that knows nothing (baseline).
void BM_PosesFromOneFrame(benchmark::State& state) {
  Setup& s = setup(0, 1);
  const bool local = state.range(0) != 0;
  OneFrameSearch search;
  if (local) {
    const auto& ap = s.params.association;
    const double reach = 2.0 * ap.relocalize_sigma_mm;
    search.area = {s.truth.x() - reach, s.truth.x() + reach, s.truth.y() - reach, s.truth.y() + reach};
    search.heading_rad = s.truth.theta();
    search.heading_half_range_rad = 2.0 * ap.relocalize_sigma_rad;
  } else {
    search.area = {-4500.0, 0.0, -3000.0, 3000.0};
  }
  std::size_t found = 0;
  for (auto _ : state) found = poses_from_one_frame(s.params, s.world.field(), s.keyframe, s.view, search).size();
  state.counters["found"] = static_cast<double>(found);
  state.SetLabel(local ? "relocalization: near the estimate" : "field half (baseline)");
}

}  // namespace

BENCHMARK(BM_PosesFromOneFrame)->ArgName("local")->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Predict)->ArgNames({"tracks", "hyps"})->Args({5, 1})->Args({5, 8})->Args({0, 8})->Args({10, 8})->Args({5, 2})->Args({5, 4})->Unit(benchmark::kMicrosecond);
// camera 0: the camera's error taken as white, beside the same set-up with it correlated in time.
BENCHMARK(BM_KeyframeUpdate)->ArgNames({"tracks", "hyps", "camera"})
    ->Args({5, 1, 1})->Args({5, 2, 1})->Args({5, 4, 1})->Args({5, 8, 1})->Args({0, 8, 1})->Args({10, 8, 1})
    ->Args({0, 1, 1})->Args({10, 1, 1})->Args({5, 1, 0})->Args({5, 8, 0})
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_TeammateMessage)->ArgNames({"hyps", "late"})->Args({1, 0})->Args({8, 0})->Args({1, 1})->Args({8, 1})->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_KeyframeAndTeamMessages)->ArgName("hyps")->Arg(1)->Arg(8)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_RangeBearingUpdate)->ArgName("dense")->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

BENCHMARK_MAIN();
