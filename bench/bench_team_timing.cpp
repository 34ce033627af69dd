// Motion's timing while the whole team runs on this machine (issue 8):
//  - cycle jitter: |period - 10 ms| of slat-motion's 100 Hz loop, p50 / p99 /
//    max, from the stamps in its motion history, for the three robots of
//    the default game scene (sim, perception, behavior and net of all three
//    running in real time), against the same slat-motion running alone as
//    the baseline, side by side in this program;
//  - request to steps: from the behavior request that turns a standing robot
//    into a walking one (READY) to motion's first state that walks.
// Each is one run of ~20 s (Iterations(1)); the numbers are the counters.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <cmath>
#include <functional>
#include <limits>
#include <numeric>
#include <optional>
#include <thread>
#include <vector>

#include "slat/behavior/board.hpp"
#include "slat/core/time.hpp"
#include "slat/motion/board.hpp"
#include "slat/shm/board.hpp"
#include "slat/testing/child_process.hpp"
#include "slat/testing/unique_ns.hpp"

using namespace slat;

namespace {

constexpr double kPeriod_us = 10'000;  // slat-motion's 100 Hz without LoLA

/// Collects the cycle periods of one robot's motion from its history.
class PeriodLog {
 public:
  explicit PeriodLog(shm::BoardName board) : board_(std::move(board)) {}

  void poll() {
    const auto h = board_.read<"history">();
    if (!h) return;
    for (std::uint32_t i = h->value.count; i-- > 0;) {  // oldest first
      const auto stamp = h->value.back(i).stamp_ns;
      if (stamp <= last_) continue;
      if (last_ != 0) jitter_us_.push_back(std::abs(static_cast<double>(stamp - last_) / 1e3 - kPeriod_us));
      last_ = stamp;
    }
  }
  std::optional<motion::MotionState> state() {
    const auto s = board_.read<"state">();
    if (!s) return std::nullopt;
    return s->value;
  }
  std::vector<double>& jitter_us() { return jitter_us_; }

 private:
  shm::Reader<motion::Board> board_;
  core::Nanoseconds last_ = 0;
  std::vector<double> jitter_us_;
};

constexpr double kNone = std::numeric_limits<double>::quiet_NaN();

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return kNone;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(p * static_cast<double>(v.size())))];
}

void report(benchmark::State& state, std::vector<double> all) {
  state.counters["jitter_p50_us"] = percentile(all, 0.5);
  state.counters["jitter_p99_us"] = percentile(all, 0.99);
  state.counters["jitter_max_us"] = all.empty() ? kNone : *std::max_element(all.begin(), all.end());
  state.counters["cycles"] = static_cast<double>(all.size());
}

void poll_for(double seconds, const std::function<void()>& poll) {
  const auto end = core::monotonic_ns() + static_cast<core::Nanoseconds>(seconds * 1e9);
  while (core::monotonic_ns() < end) {
    poll();
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
}

void BM_MotionAlone(benchmark::State& state) {
  for (auto _ : state) {
    test::ScopedNamespace ns("jit");
    test::ChildProcess motion({test::program("slat-motion"), "--ns", ns.name(), "--team", "1", "--player", "1",
                               "--config-dir", SLAT_BENCH_SOURCE_DIR "/config", "--log-level", "warn"});
    PeriodLog log(ns.board("motion"));
    poll_for(20, [&] { log.poll(); });
    motion.kill(SIGTERM);
    motion.wait();
    report(state, log.jitter_us());
  }
}

void BM_MotionWithTheWholeTeam(benchmark::State& state) {
  for (auto _ : state) {
    test::ScopedNamespace ns("jit");
    const auto out = std::filesystem::temp_directory_path() / ("slat-bench-team-" + ns.name());
    test::ChildProcess team({test::program("slat-team"), "--ns", ns.name(), "--scenario",
                             SLAT_BENCH_SOURCE_DIR "/config/scenarios/default.yaml", "--config-dir",
                             SLAT_BENCH_SOURCE_DIR "/config", "--out", out.string(), "--duration", "24",
                             "--log-level", "warn"});
    std::vector<PeriodLog> logs;
    std::vector<shm::Reader<behavior::Board>> behavior;
    for (int p = 1; p <= 3; ++p) behavior.emplace_back(ns.board("behavior", 1, p));
    std::vector<std::optional<core::Nanoseconds>> asked(3), walked(3);
    for (int p = 1; p <= 3; ++p) logs.emplace_back(ns.board("motion", 1, p));
    poll_for(22, [&] {
      for (std::size_t i = 0; i < logs.size(); ++i) {
        logs[i].poll();
        const auto request = behavior[i].read<"request">();
        if (!asked[i] && request && request->value.mode == motion::MotionMode::walk) asked[i] = request->info.written_ns;
        const auto motion_state = logs[i].state();
        if (asked[i] && !walked[i] && motion_state && motion_state->walking) walked[i] = motion_state->sample.stamp_ns;
      }
    });
    team.kill(SIGTERM);
    team.wait();
    std::filesystem::remove_all(out);
    std::vector<double> all, latency_ms;
    for (auto& l : logs) all.insert(all.end(), l.jitter_us().begin(), l.jitter_us().end());
    for (std::size_t i = 0; i < 3; ++i) {
      if (asked[i] && walked[i]) latency_ms.push_back(static_cast<double>(*walked[i] - *asked[i]) / 1e6);
    }
    report(state, all);
    state.counters["request_to_steps_ms_mean"] =
        latency_ms.empty() ? kNone : std::accumulate(latency_ms.begin(), latency_ms.end(), 0.0) / static_cast<double>(latency_ms.size());
    state.counters["request_to_steps_ms_max"] =
        latency_ms.empty() ? kNone : *std::max_element(latency_ms.begin(), latency_ms.end());
  }
}

}  // namespace

BENCHMARK(BM_MotionAlone)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();
BENCHMARK(BM_MotionWithTheWholeTeam)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();
BENCHMARK_MAIN();
