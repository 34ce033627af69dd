// slat-motion: the first form of motion. At its cycle rate it executes the
// walk request on the behavior board within the NAO's limits, integrates the
// odometry of what it executed and writes it, with head angles and torso, to
// the motion board. In the sim, the sim moves the true body from that board.
#include <spdlog/spdlog.h>

#include "slat/motion/board.hpp"
#include "slat/motion/request.hpp"
#include "slat/motion/walk.hpp"
#include "slat/runtime/process.hpp"

using namespace slat;

namespace {

// Behavior is stale when its board has no live writer or its request is
// older than this (in the loop's time, so lockstep stays deterministic):
// motion then stands instead of walking on an old request.
constexpr core::Nanoseconds kBehaviorStaleAfter = 500 * core::kNanosPerMilli;

/// The request motion follows: behavior's latest, or standing when behavior
/// is gone or silent.
class RequestSource {
 public:
  explicit RequestSource(shm::BoardName behavior_board) : name_(std::move(behavior_board)) {}

  motion::MotionRequest current(core::Nanoseconds now, bool& stale, std::uint64_t& version) {
    if (!reader_ || reader_->replaced()) connect();
    stale = true;
    version = 0;
    if (!reader_ || !reader_->writer_status().alive) return {};
    const auto request = entry_.read();
    if (!request || now - request->info.stamp_ns > kBehaviorStaleAfter) return {};
    stale = false;
    version = request->info.version;
    return request->value;
  }

 private:
  void connect() {
    reader_.reset();
    try {
      reader_ = shm::BoardReader::open_any(name_);
      entry_ = reader_->latest<motion::MotionRequest>("request");
    } catch (const shm::BoardNotFound&) {
      // Behavior has not started yet: stand until it does.
    }
  }

  shm::BoardName name_;
  std::optional<shm::BoardReader> reader_;
  shm::EntryReader<motion::MotionRequest> entry_;
};

}  // namespace

int main(int argc, char** argv) {
  runtime::Process process("slat-motion", "Motion: executes walk requests, integrates odometry");
  double rate_hz = 100;
  process.cli().add_option("--rate", rate_hz, "cycle rate (Hz)")->check(CLI::Range(10.0, 1000.0));

  return process.run(argc, argv, [&](runtime::Context& ctx) {
    shm::BoardWriter board(ctx.board(std::string(motion::kBoard)), motion::board_layout());
    ctx.attach(board);
    auto state_out = board.latest<motion::MotionState>("state");
    auto history_out = board.latest<motion::MotionHistory>("history");

    motion::WalkController walk;
    motion::MotionHistory history;
    if (board.took_over()) {
      // A restarted motion continues the odometry its predecessor left.
      const auto reader = shm::BoardReader::open(board.name(), motion::board_layout());
      if (const auto last = reader.latest<motion::MotionState>("state").read()) {
        walk.reset_odometry(last->value.sample.odometry);
        spdlog::info("took over the motion board; odometry continues from ({:.0f}, {:.0f})",
                     last->value.sample.odometry.x(), last->value.sample.odometry.y());
      }
    }
    RequestSource requests(ctx.board("behavior"));
    const double period_s = 1.0 / rate_hz;
    std::optional<core::Nanoseconds> last_time;

    ctx.run_periodic(rate_hz, runtime::Phase::motion, [&] {
      const core::Nanoseconds now = ctx.now();
      // Real time: integrate over the time that passed (bounded, in case the
      // process was stopped); lockstep: exactly one period.
      double dt = period_s;
      if (!ctx.lockstep() && last_time) dt = std::clamp(core::to_seconds(now - *last_time), 0.0, 0.1);
      last_time = now;

      bool stale = true;
      std::uint64_t version = 0;
      const auto request = requests.current(now, stale, version);
      const auto executed = walk.step(request, dt);

      motion::MotionState state;
      state.sample.stamp_ns = now;
      walk.fill_body(request, core::to_seconds(now), state.sample);
      state.vx_mm_s = executed.vx_mm_s;
      state.vy_mm_s = executed.vy_mm_s;
      state.omega_rad_s = executed.omega_rad_s;
      state.walking = walk.walking() ? 1 : 0;
      state.behavior_stale = stale ? 1 : 0;
      state.request_version = version;
      history.push(state.sample);
      state_out.write(state, now);
      history_out.write(history, now);
    });
  });
}
