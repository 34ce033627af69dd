// slat-lola-bridge: on a NAO, the one process that talks to LoLA. It answers
// every LoLA packet with the newest joint targets of slat-motion (the motion
// board's "joints" entry) and puts the sensors on its own board for motion's
// cycle. When motion's targets stop (motion hangs, crashed or was killed)
// it sits the robot down and goes limp, as NaoTH's LoLA adaptor does when
// "the core is dead": a robot never stands stiff with no one in charge.
//
// reads:  motion board (joints: targets and stiffness)
// writes: lola board (sensors, status)
#include <spdlog/spdlog.h>

#include "slat/motion/board.hpp"
#include "slat/motion/engine.hpp"
#include "slat/motion/lola_board.hpp"
#include "slat/runtime/process.hpp"

using namespace slat;

int main(int argc, char** argv) {
  runtime::Process process("slat-lola-bridge", "LoLA's socket for slat-motion, and the robot's safe sit when motion stops");
  std::string socket_path = motion::lola::kDefaultSocket;
  int missed_for_safe_sit = 3;
  process.cli().add_option("--lola", socket_path, "LoLA's Unix socket")->capture_default_str();
  process.cli()
      .add_option("--missed-cycles", missed_for_safe_sit, "LoLA packets without new targets before the robot sits down")
      ->check(CLI::Range(1, 100));

  return process.run(argc, argv, [&](runtime::Context& ctx) {
    shm::Reader<motion::Board> motion_board(ctx.board<motion::Board>());
    shm::Writer<motion::lola::BridgeBoard> board(ctx.board<motion::lola::BridgeBoard>());
    ctx.attach(board);
    const auto library = motion::MotionLibrary::load(ctx.config_dir());
    const motion::KeyframeMotion sit = library.get("sit");
    motion::lola::Bridge bridge(socket_path, sit, missed_for_safe_sit);
    spdlog::info("LoLA at {}; motion's targets from its board", socket_path);

    std::uint64_t joints_taken = 0, targets_taken = 0;
    std::optional<motion::lola::Sensors> sensors;
    ctx.run_on_input(
        [&](core::Nanoseconds timeout) {
          sensors = bridge.wait_for_sensors(std::min<core::Nanoseconds>(timeout, 100 * core::kNanosPerMilli));
          return true;
        },
        [&] {
          const auto now = ctx.now();
          if (sensors) board.write<"sensors">(*sensors, now);
          // Only targets newer than the last: a dead motion's last targets
          // stay on its board, and must not keep the robot stiff.
          if (motion_board.open() && motion_board.entry<"joints">().version() > joints_taken) {
            if (const auto j = motion_board.read<"joints">()) {
              joints_taken = j->info.version;
              bridge.set_targets(j->value.target, j->value.stiffness);
              ++targets_taken;
            }
          }
          const auto stats = bridge.stats();
          motion::lola::LolaBridgeStatus status;
          status.connected = stats.connected ? 1 : 0;
          status.packets = stats.packets;
          status.malformed = stats.malformed;
          status.last_packet_ns = stats.last_packet_ns;
          status.safe_sit = stats.safe_sit ? 1 : 0;
          status.safe_sits = stats.safe_sits;
          status.targets_taken = targets_taken;
          board.write<"status">(status, now);
        });
  });
}
