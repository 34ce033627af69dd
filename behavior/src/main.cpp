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

    // reads: motion (odometry, the action), perception (the world model), team (the GameController)
    shm::Reader<motion::Board> motion_board(ctx.board<motion::Board>());
    shm::Reader<perception::Board> perception_board(ctx.board<perception::Board>());
    shm::Reader<net::TeamBoard> team_board(ctx.board<net::TeamBoard>());
    if (!motion_board.wait_open(30 * core::kNanosPerSecond)) throw std::runtime_error("no motion board appeared within 30 s");
    // writes: the behavior board (the request to motion, the status)
    shm::Writer<behavior::Board> board(ctx.board<behavior::Board>());
    ctx.attach(board);

    behavior::ScriptFollower follower(me ? me->script : behavior::Script{});
    DeadReckoning dead_reckoning(me ? me->start : core::RobotPose{});

    ctx.run_periodic(rate_hz, runtime::Phase::behavior, [&] {
      const auto state = motion_board.read<"state">();
      if (!state) return;  // motion has not written yet
      const auto now = ctx.now();
      const double t = core::to_seconds(now);
      const auto dead_reckoned = dead_reckoning.update(state->value.sample.odometry);
      const auto world = perception_board.read<"world">();
      const auto model = world ? std::optional(world->value) : std::nullopt;
      behavior::BehaviorStatus status;
      motion::MotionRequest request;
      if (game) {
        const auto view = model ? behavior::view_from(*model, player, dead_reckoned, now, game_params->view)
                                : behavior::TeamView{player, dead_reckoned, {}, std::nullopt, {}};
        const auto gamecontroller = team_board.read<"game">();
        const auto situation = behavior::read_situation(
            gamecontroller ? gamecontroller->value : net::GameControllerState{}, team, player);
        const auto out = game->step(situation, view, state->value.action, t);
        request = out.request;
        status.game.assign(net::to_string(situation.phase));
        status.role.assign(out.role);
        status.state.assign(out.state);
        status.target = out.target;
        status.believed_pose = view.own_pose;
      } else {
        request = follower.step(dead_reckoned, t);
        status.game.assign("scripted");
        status.role.assign(me ? "scripted" : "idle");
        status.state.assign(follower.state_name());
        status.target = follower.target(dead_reckoned);
        status.believed_pose = model && model->own.valid ? model->own.pose : dead_reckoned;
        status.waypoint = static_cast<std::uint32_t>(follower.index());
        status.finished = follower.finished() ? 1 : 0;
      }
      board.write<"request">(request, now);
      board.write<"status">(status, now);
    });
  });
}
