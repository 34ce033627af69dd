// slat-behavior: what the robot does. Two behaviors:
//  - the game (behavior/game_behavior.hpp): the GameController's state, the
//    planner's roles and the role state machines, from localization's world
//    model. On a robot, and for a scenario's `control: game` robots.
//  - the scripted role of a scenario: the robot follows its waypoints by dead
//    reckoning (the start pose moved by the odometry), as the walkers of the
//    thesis's experiments walked their paths, so that every run of a scenario
//    walks the same path whatever the keyframe gate and localization do.
// Its status reports localization's own pose as the believed pose (dead
// reckoning while there is none).
//
// reads:  motion board (state: odometry, the action being played),
//         perception board (world), team board (game: the GameController)
// writes: behavior board (request, status)
#include <cstring>

#include <spdlog/spdlog.h>

#include "slat/behavior/board.hpp"
#include "slat/behavior/game_behavior.hpp"
#include "slat/behavior/scenario_role.hpp"
#include "slat/core/field.hpp"
#include "slat/motion/board.hpp"
#include "slat/net/board.hpp"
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

/// The latest value of an entry on a board another process writes, once that
/// board exists (its process may start later, or not at all).
template <class T>
class LatestFrom {
 public:
  LatestFrom(shm::BoardName board, shm::BoardLayout layout, std::string entry)
      : board_(std::move(board)), layout_(std::move(layout)), entry_(std::move(entry)) {}

  std::optional<T> read() {
    if (!reader_) {
      reader_ = shm::BoardReader::try_open(board_, layout_);
      if (!reader_) return std::nullopt;
      value_ = reader_->latest<T>(entry_);
    }
    const auto v = value_.read();
    if (!v) return std::nullopt;
    return v->value;
  }

 private:
  shm::BoardName board_;
  shm::BoardLayout layout_;
  std::string entry_;
  std::optional<shm::BoardReader> reader_;
  shm::EntryReader<T> value_;
};

void copy_text(char* out, std::size_t size, const char* text) {
  std::strncpy(out, text, size - 1);
  out[size - 1] = '\0';
}

}  // namespace

int main(int argc, char** argv) {
  runtime::Process process("slat-behavior", "Behavior: the game, or the scripted role of a scenario");
  std::filesystem::path scenario;
  double rate_hz = 30;
  process.cli().add_option("--scenario", scenario, "scenario file with this robot's script (none: play the game)")
      ->check(CLI::ExistingFile);
  process.cli().add_option("--rate", rate_hz, "cycle rate (Hz)")->check(CLI::Range(1.0, 200.0));

  return process.run(argc, argv, [&](runtime::Context& ctx) {
    const int team = ctx.options().team, player = ctx.options().player;
    const auto me = scenario.empty() ? std::nullopt : behavior::load_scripted_robot(scenario, team, player);
    if (!scenario.empty() && !me) spdlog::warn("{} has no robot {}.{}: standing", scenario.string(), team, player);
    const bool plays_game = scenario.empty() || (me && me->plays_game);

    const auto field = core::FieldModel::load(ctx.config_dir());
    std::optional<behavior::GameBehavior> game;
    std::optional<behavior::GameParams> game_params;
    if (plays_game) {
      game_params = behavior::load_game_params(ctx.config_dir(), field.dimensions());
      game.emplace(field.dimensions(), *game_params);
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
    LatestFrom<perception::WorldModel> world(ctx.board(std::string(perception::kBoard)),
                                             perception::board_layout(), "world");
    LatestFrom<net::GameControllerState> gamecontroller(ctx.board(std::string(net::kBoard)), net::board_layout(),
                                                        "game");

    ctx.run_periodic(rate_hz, runtime::Phase::behavior, [&] {
      const auto state = motion_state.read();
      if (!state) return;  // motion has not written yet
      const auto now = ctx.now();
      const double t = core::to_seconds(now);
      const auto dead_reckoned = dead_reckoning.update(state->value.sample.odometry);
      const auto model = world.read();
      behavior::BehaviorStatus status;
      motion::MotionRequest request;
      if (game) {
        const auto view = model ? behavior::view_from(*model, player, dead_reckoned, now, game_params->view)
                                : behavior::TeamView{player, dead_reckoned, {}, std::nullopt, {}};
        const auto situation =
            behavior::read_situation(gamecontroller.read().value_or(net::GameControllerState{}), team, player);
        const auto out = game->step(situation, view, static_cast<motion::Action>(state->value.action), t);
        request = out.request;
        copy_text(status.game, sizeof status.game, behavior::to_string(situation.phase));
        copy_text(status.role, sizeof status.role, out.role.c_str());
        copy_text(status.state, sizeof status.state, out.state.c_str());
        status.target = out.target;
        status.believed_pose = view.own_pose;
      } else {
        request = follower.step(dead_reckoned, t);
        copy_text(status.game, sizeof status.game, "scripted");
        copy_text(status.role, sizeof status.role, me ? "scripted" : "idle");
        copy_text(status.state, sizeof status.state, follower.state_name());
        status.target = follower.target(dead_reckoned);
        status.believed_pose = model && model->own.valid ? model->own.pose : dead_reckoned;
        status.waypoint = static_cast<std::uint32_t>(follower.index());
        status.finished = follower.finished() ? 1 : 0;
      }
      request_out.write(request, now);
      status_out.write(status, now);
    });
  });
}
