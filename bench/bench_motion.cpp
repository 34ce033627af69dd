// Motion's per-cycle costs, each next to a baseline run in the same program:
//
//   ik/forward_both_legs   baseline: forward kinematics of both legs
//   ik/solve_legs          inverse kinematics of both legs (coupled
//                          HipYawPitch, both legs solved twice, branch checks
//                          and the forward check of the result)
//   walk/velocity_only     baseline: the old walk (limits and odometry only)
//   walk/lipm_cycle        one 10 ms cycle of the pendulum walk (footstep
//                          plan at step starts, pendulum, feet, leg IK)
//   lola/parse_sensors     one LoLA sensor packet parsed by key names
//   lola/pack_actuators    one actuator packet packed
//
// The summary prints each cost as a ratio to its baseline.
#include <benchmark/benchmark.h>

#include <map>
#include <random>

#include "slat/motion/leg_kinematics.hpp"
#include "slat/motion/lipm_walk.hpp"
#include "slat/motion/lola.hpp"

using namespace slat::motion;

namespace {

std::vector<std::pair<LegJoints, LegJoints>> random_poses() {
  std::mt19937_64 rng(1);
  auto u = [&](const JointRange& r) { return std::uniform_real_distribution<double>(r.min, r.max)(rng); };
  std::vector<std::pair<LegJoints, LegJoints>> poses;
  const LegLimits l = LegLimits::of(Side::left), r = LegLimits::of(Side::right);
  for (int i = 0; i < 1024; ++i) {
    const double shared = u(l.hip_yaw_pitch);
    poses.push_back({{shared, u(l.hip_roll), u(l.hip_pitch), u(l.knee_pitch), u(l.ankle_pitch), u(l.ankle_roll)},
                     {shared, u(r.hip_roll), u(r.hip_pitch), u(r.knee_pitch), u(r.ankle_pitch), u(r.ankle_roll)}});
  }
  return poses;
}

void forward_both_legs(benchmark::State& state) {
  const auto poses = random_poses();
  std::size_t i = 0;
  for (auto _ : state) {
    const auto& p = poses[i++ % poses.size()];
    benchmark::DoNotOptimize(sole_in_torso(Side::left, p.first));
    benchmark::DoNotOptimize(sole_in_torso(Side::right, p.second));
  }
}
BENCHMARK(forward_both_legs)->Name("ik/forward_both_legs");

void solve_both_legs(benchmark::State& state) {
  const auto poses = random_poses();
  std::vector<std::pair<Eigen::Isometry3d, Eigen::Isometry3d>> targets;
  for (const auto& p : poses) targets.push_back({sole_in_torso(Side::left, p.first), sole_in_torso(Side::right, p.second)});
  std::size_t i = 0;
  for (auto _ : state) {
    const auto& t = targets[i++ % targets.size()];
    benchmark::DoNotOptimize(solve_legs(t.first, t.second));
  }
}
BENCHMARK(solve_both_legs)->Name("ik/solve_legs");

void velocity_walk(benchmark::State& state) {
  WalkController walk;
  MotionRequest r;
  r.mode = MotionMode::walk;
  r.vx_mm_s = 200;
  r.vy_mm_s = 50;
  r.omega_rad_s = 0.3;
  for (auto _ : state) benchmark::DoNotOptimize(walk.step(r, 0.01));
}
BENCHMARK(velocity_walk)->Name("walk/velocity_only");

void lipm_cycle(benchmark::State& state) {
  LipmWalk walk;
  for (auto _ : state) {
    walk.step({200, 50, 0.3}, 0.01);
    benchmark::DoNotOptimize(walk.joints());
  }
}
BENCHMARK(lipm_cycle)->Name("walk/lipm_cycle");

void parse_sensors(benchmark::State& state) {
  const std::string packet = lola::pack(lola::Sensors{});
  for (auto _ : state) benchmark::DoNotOptimize(lola::parse_sensors(packet));
}
BENCHMARK(parse_sensors)->Name("lola/parse_sensors");

void pack_actuators(benchmark::State& state) {
  lola::Actuators a;
  for (auto _ : state) benchmark::DoNotOptimize(lola::pack(a));
}
BENCHMARK(pack_actuators)->Name("lola/pack_actuators");

/// Prints each cost with its ratio to the baseline after the runs.
class RatioReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const auto& r : runs) {
      // CPU time (the machine is shared); one run, or the mean of repetitions.
      if (r.run_type == Run::RT_Iteration || r.aggregate_name == "mean") {
        ns_[r.run_name.function_name] = r.GetAdjustedCPUTime();
      }
    }
  }
  void Finalize() override {
    ConsoleReporter::Finalize();
    auto ratio = [&](const char* what, const char* base) {
      if (ns_.count(what) && ns_.count(base)) {
        std::printf("%-22s %9.0f ns CPU   %6.1f x %s (%.0f ns)\n", what, ns_[what], ns_[what] / ns_[base],
                    base, ns_[base]);
      }
    };
    std::printf("\nsummary (ratio to the baseline run in this program)\n");
    ratio("ik/solve_legs", "ik/forward_both_legs");
    ratio("walk/lipm_cycle", "walk/velocity_only");
    ratio("lola/parse_sensors", "lola/pack_actuators");
  }

 private:
  std::map<std::string, double> ns_;
};

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  return 0;
}
