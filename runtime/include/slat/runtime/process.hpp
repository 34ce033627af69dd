#pragma once
// One way to write a process main:
//
//   int main(int argc, char** argv) {
//     slat::runtime::Process process("slat-motion", "Walks the robot");
//     double rate_hz = 100;
//     process.cli().add_option("--rate", rate_hz, "cycle rate");
//     return process.run(argc, argv, [&](slat::runtime::Context& ctx) {
//       shm::Reader<behavior::Board> behavior(ctx.board<behavior::Board>());  // reads
//       shm::Writer<motion::Board> board(ctx.board<motion::Board>());         // writes
//       ctx.attach(board);
//       ctx.run_periodic(rate_hz, runtime::Phase::motion, [&] { ... one cycle ... });
//     });
//   }
//
// run() parses the common options (--team, --player, --config-dir, --ns,
// --log-level, --lockstep), sets up logging, makes SIGINT/SIGTERM end the loop cleanly,
// and turns exceptions into a logged error and a non-zero exit status.
#include <atomic>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "slat/core/time.hpp"
#include "slat/runtime/clock.hpp"
#include "slat/runtime/process_stats.hpp"
#include "slat/shm/board.hpp"
#include "slat/shm/board_spec.hpp"

namespace slat::runtime {

struct CommonOptions {
  int team = 1;
  int player = 1;
  std::filesystem::path config_dir = "config";
  std::string ns{shm::kDefaultNamespace};
  std::string log_level = "info";
  bool lockstep = false;  // step on the sim's clock instead of keeping own time
};

/// Cycle-time bookkeeping of a loop (kept apart from the loop so it is testable).
class CycleStats {
 public:
  void begin(core::Nanoseconds now);
  void end(core::Nanoseconds now, bool overrun);
  void count_error() { ++errors_; }
  void fill(ProcessStats& out) const;

 private:
  std::uint64_t cycles_ = 0;
  std::uint64_t overruns_ = 0;
  std::uint64_t errors_ = 0;
  core::Nanoseconds cycle_start_ = 0;
  core::Nanoseconds previous_start_ = 0;
  double work_sum_ms_ = 0;
  double period_sum_ms_ = 0;
  std::uint64_t periods_ = 0;
  double max_ms_ = 0;          // over the current window
  double max_last_ms_ = 0;     // of the last complete window
  core::Nanoseconds window_start_ = 0;
};

class Context {
 public:
  Context(std::string process_name, CommonOptions options);

  const CommonOptions& options() const { return options_; }
  const std::filesystem::path& config_dir() const { return options_.config_dir; }
  /// The name of this robot's board of the given kind.
  shm::BoardName board(const std::string& kind) const;
  /// The name of another robot's (or the sim's: team 0, player 0) board.
  shm::BoardName board(const std::string& kind, int team, int player) const;
  /// The same for a board declared with shm::BoardSpec.
  template <class Spec>
  shm::BoardName board() const {
    return board(std::string(Spec::kind));
  }
  template <class Spec>
  shm::BoardName board(int team, int player) const {
    return board(std::string(Spec::kind), team, player);
  }

  /// Heartbeat, statistics and step acknowledgements go to this board from
  /// now on; it must be a runtime::ProcessBoard (runtime/board.hpp).
  void attach(shm::BoardWriter& board);
  template <class Spec>
  void attach(shm::Writer<Spec>& writer) {
    attach(writer.board());
  }

  /// The time of the current cycle: the sim's tick time in lockstep, the
  /// monotonic clock otherwise. Stamp everything a cycle writes with it.
  core::Nanoseconds now() const;
  bool lockstep() const { return options_.lockstep; }

  /// True once SIGINT or SIGTERM arrived (or request_stop was called).
  bool stop_requested() const;
  void request_stop();

  /// Runs `cycle` at a fixed rate until stopped. An overrun starts the next
  /// cycle at once and counts it; the loop never bursts to catch up.
  void run_fixed_rate(double rate_hz, const std::function<void()>& cycle);
  /// Runs `cycle` at rate_hz: on the monotonic clock, or in lockstep once per
  /// period of sim time in the given phase (acknowledging every tick).
  void run_periodic(double rate_hz, Phase phase, const std::function<void()>& cycle);
  /// One part of a cycle in lockstep: the phase of the tick it runs in.
  struct PhaseStep {
    Phase phase;
    std::function<void()> step;
  };
  /// Lockstep only: a cycle in parts, once per period of sim time, each part
  /// in its phase of the same tick (the first part decides whether the tick
  /// has a cycle; the statistics time the first part). Acknowledges every
  /// tick of every phase.
  void run_lockstep_steps(double rate_hz, const std::vector<PhaseStep>& steps);
  /// Runs `cycle` whenever `wait_for_input(timeout)` returns true, until
  /// stopped; the heartbeat goes on while no input comes.
  void run_on_input(const std::function<bool(core::Nanoseconds timeout)>& wait_for_input,
                    const std::function<void()>& cycle);
  /// Publishes heartbeat and statistics now (loops do it on their own).
  void publish();
  /// Beats the heartbeat, and publishes the statistics when they are due.
  void publish_if_due();

 private:
  void run_cycle(const std::function<void()>& cycle, core::Nanoseconds start, bool overrun);
  void run_guarded(const std::function<void()>& cycle);

  std::string process_name_;
  CommonOptions options_;
  shm::BoardWriter* board_ = nullptr;
  shm::EntryWriter<ProcessStats> stats_writer_;
  shm::EntryWriter<StepAck> step_writer_;
  core::Nanoseconds sim_now_ = 0;
  CycleStats stats_;
  double target_rate_hz_ = 0;
  core::Nanoseconds started_ns_ = 0;
  core::Nanoseconds last_publish_ns_ = 0;
};

class Process {
 public:
  Process(std::string name, std::string description);
  /// Add process-specific options and flags here before run().
  CLI::App& cli() { return app_; }
  /// Parses argv and runs body. Returns the exit status: 0 after a clean
  /// stop, 2 for wrong command-line use, 1 for an error (logged).
  int run(int argc, char** argv, const std::function<void(Context&)>& body);

 private:
  std::string name_;
  CLI::App app_;
  CommonOptions options_;
};

/// Installs the SIGINT/SIGTERM handlers that Context::stop_requested reads.
void install_stop_handlers();

}  // namespace slat::runtime
