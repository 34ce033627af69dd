#include "slat/runtime/process.hpp"

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <optional>

#include <spdlog/spdlog.h>

#include "slat/core/logging.hpp"
#include "slat/runtime/board.hpp"

namespace slat::runtime {

namespace {

std::atomic<bool> g_stop{false};

void on_stop_signal(int) { g_stop.store(true); }

constexpr core::Nanoseconds kStatsWindow = core::kNanosPerSecond;
constexpr core::Nanoseconds kPublishInterval = 100 * core::kNanosPerMilli;
// How long an input wait blocks before the loop looks at the stop flag and
// beats its heartbeat again.
constexpr core::Nanoseconds kInputPoll = 100 * core::kNanosPerMilli;

double to_ms(core::Nanoseconds ns) { return static_cast<double>(ns) * 1e-6; }

void sleep_until(core::Nanoseconds deadline) {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(deadline / core::kNanosPerSecond);
  ts.tv_nsec = static_cast<long>(deadline % core::kNanosPerSecond);
  // EINTR (a stop signal) returns early; the loop then sees the stop flag.
  clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr);
}

}  // namespace

void install_stop_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;  // no SA_RESTART: sleeps and waits return so the loop can end
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

// ------------------------------------------------------------ CycleStats ---

void CycleStats::begin(core::Nanoseconds now) {
  if (previous_start_ != 0) {
    period_sum_ms_ += to_ms(now - previous_start_);
    ++periods_;
  }
  previous_start_ = now;
  cycle_start_ = now;
  if (window_start_ == 0) window_start_ = now;
}

void CycleStats::end(core::Nanoseconds now, bool overrun) {
  const double work_ms = to_ms(now - cycle_start_);
  ++cycles_;
  if (overrun) ++overruns_;
  work_sum_ms_ += work_ms;
  max_ms_ = std::max(max_ms_, work_ms);
  if (now - window_start_ >= kStatsWindow) {
    max_last_ms_ = max_ms_;
    max_ms_ = 0;
    window_start_ = now;
  }
}

void CycleStats::fill(ProcessStats& out) const {
  out.cycles = cycles_;
  out.overruns = overruns_;
  out.errors = errors_;
  out.cycle_mean_ms = cycles_ ? work_sum_ms_ / static_cast<double>(cycles_) : 0.0;
  out.cycle_max_ms = std::max(max_last_ms_, max_ms_);
  out.period_mean_ms = periods_ ? period_sum_ms_ / static_cast<double>(periods_) : 0.0;
}

// --------------------------------------------------------------- Context ---

Context::Context(std::string process_name, CommonOptions options)
    : process_name_(std::move(process_name)),
      options_(std::move(options)),
      started_ns_(core::monotonic_ns()) {}

shm::BoardName Context::board(const std::string& kind) const {
  return board(kind, options_.team, options_.player);
}

shm::BoardName Context::board(const std::string& kind, int team, int player) const {
  return shm::BoardName{options_.ns, team, player, kind};
}

void Context::attach(shm::BoardWriter& board) {
  board_ = &board;
  // Every process board holds these (runtime::ProcessBoard).
  stats_writer_ = board.latest<ProcessStats>(ProcessEntry::name);
  step_writer_ = board.latest<StepAck>(StepEntry::name);
  publish();
}

core::Nanoseconds Context::now() const {
  return options_.lockstep ? sim_now_ : core::monotonic_ns();
}

bool Context::stop_requested() const { return g_stop.load(std::memory_order_relaxed); }
void Context::request_stop() { g_stop.store(true); }

void Context::publish() {
  if (!board_) return;
  board_->heartbeat();
  ProcessStats s;
  s.process.assign(process_name_);
  s.pid = getpid();
  s.started_ns = started_ns_;
  s.target_rate_hz = target_rate_hz_;
  stats_.fill(s);
  stats_writer_.write(s);
  last_publish_ns_ = core::monotonic_ns();
}

void Context::run_cycle(const std::function<void()>& cycle, core::Nanoseconds start,
                        bool overrun) {
  stats_.begin(start);
  run_guarded(cycle);
  stats_.end(core::monotonic_ns(), overrun);
  publish_if_due();
}

void Context::run_guarded(const std::function<void()>& cycle) {
  try {
    cycle();
  } catch (const std::exception& e) {
    // One bad cycle (a bad frame, a bad message) must not end the process.
    stats_.count_error();
    spdlog::error("cycle failed: {}", e.what());
  }
}

void Context::run_fixed_rate(double rate_hz, const std::function<void()>& cycle) {
  if (!(rate_hz > 0)) throw std::invalid_argument("loop rate must be positive");
  target_rate_hz_ = rate_hz;
  const auto period = static_cast<core::Nanoseconds>(1e9 / rate_hz);
  core::Nanoseconds next = core::monotonic_ns();
  bool overrun = false;
  while (!stop_requested()) {
    const core::Nanoseconds start = core::monotonic_ns();
    run_cycle(cycle, start, overrun);
    next += period;
    const core::Nanoseconds now = core::monotonic_ns();
    overrun = now > next;
    if (overrun) {
      next = now;  // start again at once, but do not burst to catch up
    } else {
      sleep_until(next);
    }
  }
  publish();
}

void Context::run_periodic(double rate_hz, Phase phase, const std::function<void()>& cycle) {
  if (options_.lockstep) {
    run_lockstep_steps(rate_hz, {{phase, cycle}});
  } else {
    run_fixed_rate(rate_hz, cycle);
  }
}

void Context::run_lockstep_steps(double rate_hz, const std::vector<PhaseStep>& steps) {
  if (!(rate_hz > 0)) throw std::invalid_argument("loop rate must be positive");
  if (steps.empty()) throw std::invalid_argument("lockstep needs at least one step");
  if (!options_.lockstep) throw std::logic_error("run_lockstep_steps without --lockstep");
  if (!board_) throw std::logic_error("lockstep needs attach() to a board for its acknowledgements");
  target_rate_hz_ = rate_hz;
  shm::Reader<ClockBoard> clock_board(board<ClockBoard>(0, 0));
  if (!clock_board.wait_open(30 * core::kNanosPerSecond)) {
    throw std::runtime_error("lockstep: no sim clock at " + clock_board.name().segment());
  }
  const auto& clock = clock_board.entry<"clock">();
  const auto period = static_cast<core::Nanoseconds>(1e9 / rate_hz);
  std::optional<core::Nanoseconds> next_cycle;
  std::optional<std::uint64_t> cycle_tick;  // the tick whose first step ran
  std::uint64_t seen = 0;
  while (!stop_requested()) {
    if (!clock.wait_newer(seen, kInputPoll)) {
      publish_if_due();
      continue;
    }
    const auto tick = clock.read();
    if (!tick) continue;
    seen = tick->info.version;
    board_->heartbeat();  // alive while the clock moves, whichever phase it is in
    // The run is over: stay (heartbeat on) until told to stop, so that a
    // supervisor does not take the end of the run for a crash.
    if (!tick->value.running) continue;
    const auto step = std::find_if(steps.begin(), steps.end(), [&](const PhaseStep& s) {
      return static_cast<std::uint32_t>(s.phase) == tick->value.phase;
    });
    if (step == steps.end()) continue;
    sim_now_ = tick->value.sim_time_ns;
    if (step == steps.begin()) {
      // Work once per period of sim time; acknowledge every tick of the phase.
      if (!next_cycle || sim_now_ >= *next_cycle) {
        cycle_tick = tick->value.tick;
        run_cycle(step->step, core::monotonic_ns(), false);
        next_cycle = next_cycle ? *next_cycle + period : sim_now_ + period;
      }
    } else if (cycle_tick == tick->value.tick) {
      run_guarded(step->step);
    }
    step_writer_.write(StepAck{tick->value.tick, tick->value.phase, sim_now_}, sim_now_);
  }
  publish();
}

void Context::publish_if_due() {
  if (!board_) return;
  board_->heartbeat();
  if (core::monotonic_ns() - last_publish_ns_ >= kPublishInterval) publish();
}

void Context::run_on_input(const std::function<bool(core::Nanoseconds)>& wait_for_input,
                           const std::function<void()>& cycle) {
  target_rate_hz_ = 0;
  while (!stop_requested()) {
    if (wait_for_input(kInputPoll)) {
      if (stop_requested()) break;
      run_cycle(cycle, core::monotonic_ns(), false);
    } else {
      publish_if_due();
    }
  }
  publish();
}

// --------------------------------------------------------------- Process ---

Process::Process(std::string name, std::string description)
    : name_(std::move(name)), app_(std::move(description), name_) {
  if (const char* dir = std::getenv("SLAT_CONFIG_DIR")) options_.config_dir = dir;
  app_.add_option("--team", options_.team, "team number")->check(CLI::Range(1, 255));
  app_.add_option("--player", options_.player, "player number")->check(CLI::Range(1, 255));
  app_.add_option("--config-dir", options_.config_dir, "folder of the YAML configuration")
      ->capture_default_str();
  app_.add_option("--ns", options_.ns, "namespace of the blackboards")->capture_default_str();
  app_.add_flag("--lockstep", options_.lockstep, "step on the simulator's clock");
  app_.add_option("--log-level", options_.log_level,
                  "trace, debug, info, warn, error, critical or off")
      ->capture_default_str();
}

int Process::run(int argc, char** argv, const std::function<void(Context&)>& body) {
  try {
    app_.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help exits 0; every real usage error exits 2 with CLI11's message.
    return app_.exit(e) == 0 ? 0 : 2;
  }
  if (!shm::is_valid_name_part(options_.ns)) {
    std::fprintf(stderr, "%s: --ns '%s': use letters, digits, '_' or '-' (at most 32)\n",
                 name_.c_str(), options_.ns.c_str());
    return 2;
  }
  try {
    core::setup_logging(name_, options_.log_level);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: --log-level: %s\n", name_.c_str(), e.what());
    return 2;
  }
  install_stop_handlers();
  try {
    Context ctx(name_, options_);
    spdlog::info("starting: team {} player {} ns {} config {}", options_.team, options_.player,
                 options_.ns, options_.config_dir.string());
    body(ctx);
    spdlog::info("stopped");
    return 0;
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
}

}  // namespace slat::runtime
