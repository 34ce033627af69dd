// slat-motion: executes behavior's motion request with the pendulum walk and
// the keyframe motions (MotionEngine), and writes odometry, head and torso,
// joint targets and its status to the motion board.
//
//   in the sim: one cycle per sim tick (--lockstep) or at --rate; the sim
//               moves the true body by the executed walk on the board
//   on a NAO:   --lola PATH: one cycle per LoLA packet (83 Hz); the LoLA
//               bridge thread answers LoLA and sits the robot down if the
//               cycles stop (lola_bridge.hpp)
//               --lola-bridge: the same through slat-lola-bridge's board, a
//               process of its own that sits the robot down even when
//               motion dies (lola_board.hpp); how a NAO runs it
#include <spdlog/spdlog.h>

#include <chrono>
#include <mutex>
#include <thread>

#include "slat/motion/board.hpp"
#include "slat/motion/engine.hpp"
#include "slat/motion/lola_board.hpp"
#include "slat/motion/lola_bridge.hpp"
#include "slat/motion/request.hpp"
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
  explicit RequestSource(shm::BoardName behavior_board) : behavior_(std::move(behavior_board)) {}

  motion::MotionRequest current(core::Nanoseconds now, bool& stale, std::uint64_t& version) {
    if (behavior_.board() && behavior_.board()->replaced()) behavior_.close();
    stale = true;
    version = 0;
    // No board: behavior has not started yet; stand until it does.
    if (!behavior_.open() || !behavior_.board()->writer_status().alive) return {};
    const auto request = behavior_.read<"request">();
    if (!request || now - request->info.stamp_ns > kBehaviorStaleAfter) return {};
    stale = false;
    version = request->info.version;
    return request->value;
  }

 private:
  shm::Reader<motion::BehaviorRequest> behavior_;
};

/// What a cycle writes to the motion board, and the history it keeps.
class BoardOut {
 public:
  explicit BoardOut(shm::Writer<motion::Board>& board) : board_(board) {}

  void write(const motion::MotionEngine& engine, const std::optional<motion::Imu>& imu,
             core::Nanoseconds now, bool stale, std::uint64_t version,
             const motion::JointArray* measured, motion::MotionStatus status) {
    motion::MotionState state;
    state.sample.stamp_ns = now;
    engine.fill_sample(state.sample, imu);
    const auto& executed = engine.walk().executed();
    state.vx_mm_s = executed.vx_mm_s;
    state.vy_mm_s = executed.vy_mm_s;
    state.omega_rad_s = executed.omega_rad_s;
    state.walking = engine.walk().walking() ? 1 : 0;
    state.behavior_stale = stale ? 1 : 0;
    state.request_version = version;
    state.action = engine.action();
    state.action_elapsed_s = engine.action_elapsed_s();
    state.action_contact_s = engine.action_contact_s();
    history_buffer_.push(state.sample);
    board_.write<"state">(state, now);
    board_.write<"history">(history_buffer_, now);

    motion::MotionJoints joints;
    joints.stamp_ns = now;
    joints.target = engine.joints();
    joints.stiffness.fill(engine.stiffness());
    joints.measured = measured ? *measured : engine.joints();
    joints.measured_from_robot = measured ? 1 : 0;
    board_.write<"joints">(joints, now);

    status.action = engine.action();
    status.fall_state = engine.fall_state();
    status.legs_exact = engine.walk().legs_exact() ? 1 : 0;
    status.steps = engine.walk().steps_taken();
    board_.write<"status">(status, now);
  }

 private:
  shm::Writer<motion::Board>& board_;
  motion::MotionHistory history_buffer_;
};

}  // namespace

int main(int argc, char** argv) {
  runtime::Process process("slat-motion", "Motion: walk and keyframe motions, odometry, the LoLA bridge");
  double rate_hz = 100;
  std::string lola_path;
  int missed_for_safe_sit = 3;
  double lola_silent_after_s = 0.1;
  double debug_stall_after_s = 0;
  process.cli().add_option("--rate", rate_hz, "cycle rate without LoLA (Hz)")->check(CLI::Range(10.0, 1000.0));
  process.cli()
      .add_option("--lola", lola_path, "run on LoLA at this Unix socket (a NAO: /tmp/robocup)")
      ->expected(0, 1)
      ->default_str(motion::lola::kDefaultSocket);
  bool through_bridge = false;
  process.cli().add_flag("--lola-bridge", through_bridge,
                         "on a NAO: LoLA through slat-lola-bridge's board (the bridge sits the robot down if motion dies)");
  process.cli()
      .add_option("--lola-missed-cycles", missed_for_safe_sit,
                  "LoLA packets without a motion cycle before the bridge sits the robot down")
      ->check(CLI::Range(1, 100));
  process.cli()
      .add_option("--lola-silent-after", lola_silent_after_s, "no LoLA packet for this long is reported (s)")
      ->check(CLI::Range(0.02, 10.0));

  process.cli()
      .add_option("--debug-stall-after", debug_stall_after_s,
                  "tests: the LoLA cycle hangs after this many seconds (the bridge must sit down)")
      ->group("");

  return process.run(argc, argv, [&](runtime::Context& ctx) {
    const bool on_lola = process.cli().count("--lola") > 0 || through_bridge;
    if (on_lola && lola_path.empty()) lola_path = motion::lola::kDefaultSocket;
    // reads: behavior's request; writes: the motion board
    RequestSource requests(ctx.board<motion::BehaviorRequest>());
    shm::Writer<motion::Board> board(ctx.board<motion::Board>());
    ctx.attach(board);
    BoardOut out(board);

    const auto library = motion::MotionLibrary::load(ctx.config_dir());
    const motion::KeyframeMotion sit = library.get("sit");
    motion::MotionEngine engine(library);
    if (board.board().took_over()) {
      // A restarted motion continues the odometry its predecessor left.
      shm::Reader<motion::Board> previous(board.name());
      if (const auto last = previous.read<"state">()) {
        engine.walk().reset_odometry(last->value.sample.odometry);
        spdlog::info("took over the motion board; odometry continues from ({:.0f}, {:.0f})",
                     last->value.sample.odometry.x(), last->value.sample.odometry.y());
      }
    }
    if (!on_lola) {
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
        engine.step(request, core::to_seconds(now), dt);
        out.write(engine, std::nullopt, now, stale, version, nullptr, {});
      });
      return;
    }

    std::unique_ptr<motion::lola::Link> bridge;
    if (through_bridge) {
      spdlog::info("on LoLA through slat-lola-bridge");
      bridge = std::make_unique<motion::lola::BoardLink>(ctx.board<motion::lola::BridgeBoard>());
    } else {
      spdlog::info("on LoLA at {}", lola_path);
      bridge = std::make_unique<motion::lola::Bridge>(lola_path, sit, missed_for_safe_sit);
    }
    std::optional<motion::lola::Sensors> sensors;
    bool silent_reported = false;
    bool started = false;  // the first packet: stand up from where the joints are
    core::Nanoseconds started_ns = 0;
    ctx.run_on_input(
        [&](core::Nanoseconds timeout) {
          // A cycle per LoLA packet; without packets one now and then, so the
          // board says LoLA is silent.
          sensors = bridge->wait_for_sensors(std::min<core::Nanoseconds>(timeout, 100 * core::kNanosPerMilli));
          return true;
        },
        [&] {
          const core::Nanoseconds now = ctx.now();
          const auto stats = bridge->stats();
          motion::MotionStatus status;
          status.lola = 1;
          status.lola_connected = stats.connected ? 1 : 0;
          status.lola_packets = stats.packets;
          status.lola_malformed = stats.malformed;
          status.lola_last_packet_ns = stats.last_packet_ns;
          status.safe_sit = stats.safe_sit ? 1 : 0;
          status.safe_sits = stats.safe_sits;
          const bool silent = stats.last_packet_ns == 0 ||
                              core::to_seconds(now - stats.last_packet_ns) > lola_silent_after_s;
          status.lola_silent = silent ? 1 : 0;
          if (silent != silent_reported) {
            if (silent) spdlog::warn("no LoLA packet for {:.2f} s", lola_silent_after_s);
            else spdlog::info("LoLA packets arrive");
            silent_reported = silent;
          }
          bool stale = true;
          std::uint64_t version = 0;
          const auto request = requests.current(now, stale, version);
          std::optional<motion::Imu> imu;
          if (sensors && !started) {
            engine.start_from(sensors->position);
            started = true;
            started_ns = now;
          }
          if (debug_stall_after_s > 0 && started &&
              core::to_seconds(now - started_ns) > debug_stall_after_s) {
            spdlog::warn("--debug-stall-after: the cycle hangs now");
            while (!ctx.stop_requested()) std::this_thread::sleep_for(std::chrono::milliseconds(10));
            return;
          }
          if (sensors) {
            imu = motion::Imu{sensors->angles[0], sensors->angles[1], sensors->gyroscope[0],
                              sensors->gyroscope[1]};
            engine.step(request, core::to_seconds(now), 1.0 / motion::lola::kCycleHz, imu);
            motion::JointArray stiffness;
            stiffness.fill(engine.stiffness());
            bridge->set_targets(engine.joints(), stiffness);
          }
          out.write(engine, imu, now, stale, version, sensors ? &sensors->position : nullptr, status);
        });
  });
}
