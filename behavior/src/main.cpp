// slat-behavior: the first form of behavior. It runs the scripted role: the
// robot follows its waypoints from the scenario by dead reckoning (the start
// pose moved by the odometry), as the walkers of the thesis's experiments
// walked their paths: so every run of a scenario walks the same path, whatever
// the keyframe gate and localization do, and runs compare fairly. Its status
// reports localization's own pose from the perception board as the believed
// pose (dead reckoning while there is none).
//
// reads:  motion board (state), perception board (world: the own pose)
// writes: behavior board (request, status)
#include <cstring>

#include <spdlog/spdlog.h>

#include "slat/behavior/board.hpp"
#include "slat/behavior/scenario_role.hpp"
#include "slat/motion/board.hpp"
#include "slat/perception/board.hpp"
#include "slat/runtime/process.hpp"

using namespace slat;

namespace {

/// Dead reckoning: the start pose moved by the odometry since the first sample.
class DeadReckoning {
 public:
  explicit DeadReckoning(core::RobotPose start) : start_(start) {}
  core::RobotPose update(const core::Pose2D<core::OdometryFrame, core::RobotFrame>& odometry) {
    if (!first_) first_ = odometry;
    return start_ * (first_->inverse() * odometry);
  }

 private:
  core::RobotPose start_;
  std::optional<core::Pose2D<core::OdometryFrame, core::RobotFrame>> first_;
};

/// Localization's own pose from the perception board, when it has one.
class LocalizedPose {
 public:
  explicit LocalizedPose(runtime::Context& ctx) : perception_board_(ctx.board(std::string(perception::kBoard))) {}

  std::optional<core::RobotPose> read() {
    if (!perception_) {
      perception_ = shm::BoardReader::try_open(perception_board_, perception::board_layout());
      if (!perception_) return std::nullopt;  // perception is not (yet) running
      world_ = perception_->latest<perception::WorldModel>("world");
    }
    const auto world = world_.read();
    if (!world || !world->value.own.valid) return std::nullopt;
    return world->value.own.pose;
  }

 private:
  shm::BoardName perception_board_;
  std::optional<shm::BoardReader> perception_;
  shm::EntryReader<perception::WorldModel> world_;
};

void copy_text(char* out, std::size_t size, const char* text) {
  std::strncpy(out, text, size - 1);
  out[size - 1] = '\0';
}

}  // namespace

int main(int argc, char** argv) {
  runtime::Process process("slat-behavior", "Behavior: the scripted role of a scenario");
  std::filesystem::path scenario;
  double rate_hz = 30;
  process.cli().add_option("--scenario", scenario, "scenario file with this robot's script")
      ->check(CLI::ExistingFile);
  process.cli().add_option("--rate", rate_hz, "cycle rate (Hz)")->check(CLI::Range(1.0, 200.0));

  return process.run(argc, argv, [&](runtime::Context& ctx) {
    const auto me = scenario.empty() ? std::nullopt
                                     : behavior::load_scripted_robot(scenario, ctx.options().team,
                                                                     ctx.options().player);
    if (!scenario.empty() && !me) {
      spdlog::warn("{} has no robot {}.{}: standing", scenario.string(), ctx.options().team,
                   ctx.options().player);
    }
    shm::BoardWriter board(ctx.board(std::string(behavior::kBoard)), behavior::board_layout());
    ctx.attach(board);
    auto request_out = board.latest<motion::MotionRequest>("request");
    auto status_out = board.latest<behavior::BehaviorStatus>("status");

    auto motion_board = shm::BoardReader::wait_open(ctx.board(std::string(motion::kBoard)),
                                                    motion::board_layout(),
                                                    30 * core::kNanosPerSecond);
    if (!motion_board) throw std::runtime_error("no motion board appeared within 30 s");
    const auto motion_state = motion_board->latest<motion::MotionState>("state");

    behavior::ScriptFollower follower(me ? me->script : behavior::Script{});
    DeadReckoning dead_reckoning(me ? me->start : core::RobotPose{});
    LocalizedPose localized(ctx);

    ctx.run_periodic(rate_hz, runtime::Phase::behavior, [&] {
      const auto state = motion_state.read();
      if (!state) return;  // motion has not written yet
      const auto pose = dead_reckoning.update(state->value.sample.odometry);
      const double t = core::to_seconds(ctx.now());
      const auto request = follower.step(pose, t);
      request_out.write(request, ctx.now());

      behavior::BehaviorStatus status;
      copy_text(status.role, sizeof status.role, me ? "scripted" : "idle");
      copy_text(status.state, sizeof status.state, follower.state_name());
      status.target = follower.target(pose);
      status.believed_pose = localized.read().value_or(pose);
      status.waypoint = static_cast<std::uint32_t>(follower.index());
      status.finished = follower.finished() ? 1 : 0;
      status_out.write(status, ctx.now());
    });
  });
}
