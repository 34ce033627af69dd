#include "simulation.hpp"

#include "tick.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>

namespace slat::sim {

namespace fs = std::filesystem;

namespace {

/// The run folder's folders, and its visibility log (which fails first if the folder cannot be written).
std::ofstream open_run_folder(const fs::path& out) {
  for (const char* folder : {"truth", "odometry", "estimate", "keyframes", "behavior"}) {
    fs::create_directories(out / folder);
  }
  std::ofstream visibility(out / "truth" / "visibility.jsonl");
  if (!visibility) throw std::runtime_error("cannot write to " + out.string());
  return visibility;
}

}  // namespace

Simulation::Simulation(runtime::Context& ctx, const SimOptions& options)
    : ctx_(ctx),
      options_(options),
      field_(core::FieldModel::load(ctx.config_dir())),
      scenario_(load_scenario(options.scenario, field_)),
      world_(scenario_, field_),
      clock_board_(ctx.board<runtime::ClockBoard>(0, 0)),
      truth_board_(ctx.board<TruthBoard>(0, 0)),
      game_controller_(scenario_.game, options.gc_address, options.gc_port),
      cameras_(field_, core::load_camera_config(ctx.config_dir()), scenario_,
               options.record_frames ? options.out / "frames" : fs::path()),
      lockstep_(options.ack_timeout_s, [&ctx] { ctx.publish_if_due(); }, [&ctx] { return ctx.stop_requested(); }) {
  ctx.attach(clock_board_);
  duration_s_ = options.duration_s > 0 ? options.duration_s : scenario_.duration_s;
  visibility_ = open_run_folder(options.out);
  for (std::size_t i = 0; i < world_.robots().size(); ++i) {
    const auto& r = world_.robots()[i];
    const auto id = robot_id(r.config.team, r.config.player);
    truth_tum_.emplace(id, std::make_unique<TumWriter>(options.out / "truth" / ("robot_" + id + ".tum")));
    if (r.config.stack) add_stack_robot(i);
  }
  ball_tum_ = std::make_unique<TumWriter>(options.out / "truth" / "ball.tum");
  spdlog::info("scenario {}: {} robots ({} run by the stack), {:.0f} s, {}", scenario_.name, world_.robots().size(),
               stack_.size(), duration_s_, ctx.lockstep() ? "lockstep" : "real time");
}

void Simulation::add_stack_robot(std::size_t index) {
  const auto& r = world_.robots()[index].config;
  StackRobot s;
  s.index = index;
  s.motion = std::make_unique<shm::Reader<motion::Board>>(ctx_.board<motion::Board>(r.team, r.player));
  cameras_.add_robot(index, ctx_.board<shm::CameraBoard>(r.team, r.player));
  s.recorder = std::make_unique<RobotRecorder>(options_.out, r, ctx_.board<perception::Board>(r.team, r.player),
                                               ctx_.board<behavior::Board>(r.team, r.player));
  stack_.push_back(std::move(s));
  for (const auto& kind : options_.expect) lockstep_.expect(kind, ctx_.board(board_of(kind), r.team, r.player));
}

void Simulation::run() {
  wall_start_ = core::monotonic_ns();
  if (ctx_.lockstep()) {
    run_lockstep();
  } else {
    run_real_time();
  }
  finish();
}

/// Real time: the world advances by the time that really passed, so it
/// keeps pace with the processes even when a tick overruns.
void Simulation::run_real_time() {
  core::Nanoseconds last = core::monotonic_ns();
  ctx_.run_fixed_rate(kTickHz, [&] {
    if (world_.time_s() >= duration_s_) {
      ctx_.request_stop();
      return;
    }
    const core::Nanoseconds now = core::monotonic_ns();
    const double dt = std::clamp(core::to_seconds(now - last), kTick_s / 2, 5 * kTick_s);
    last = now;
    tick(now, dt);
    publish_clock(runtime::Phase::world);
  });
}

void Simulation::run_lockstep() {
  lockstep_.open_boards();
  const runtime::Phase phases[] = {runtime::Phase::motion, runtime::Phase::perception, runtime::Phase::behavior,
                                   runtime::Phase::net, runtime::Phase::team_delivery};
  while (!ctx_.stop_requested() && world_.time_s() + 1e-9 < duration_s_) {
    tick(static_cast<core::Nanoseconds>(tick_ + 1) * kTickNs, kTick_s);
    for (const auto phase : phases) {
      if (!lockstep_.anyone_in(phase)) continue;
      publish_clock(phase);
      lockstep_.wait_for_acks(tick_, phase);
    }
    ctx_.publish_if_due();
  }
}

void Simulation::tick(core::Nanoseconds sim_now, double dt_s) {
  sim_now_ = sim_now;
  ++tick_;
  for (auto& s : stack_) {
    const auto state = s.motion->read<"state">();  // none while the robot's motion has not written
    s.latest = state ? std::optional(state->value) : std::nullopt;
  }
  world_.step(dt_s, [&](const SimRobot& robot) -> std::optional<motion::MotionState> {
    for (auto& s : stack_) {
      if (&world_.robots()[s.index] == &robot) return s.latest;
    }
    return std::nullopt;
  });
  game_controller_.tick(world_.time_s());
  write_truth(dt_s);
  for (auto& view : cameras_.render_due(world_)) {
    events_.observe(view.observation);
    visibility_ << view.visibility.dump() << '\n';
  }
}

void Simulation::write_truth(double dt_s) {
  WorldTruth truth;
  truth.sim_time_ns = sim_now_;
  truth.tick = tick_;
  const double t = world_.time_s();
  for (const auto& r : world_.robots()) {
    if (truth.robot_count == kMaxRobots) break;
    auto& out = truth.robots[truth.robot_count++];
    out.team = static_cast<std::uint8_t>(r.config.team);
    out.player = static_cast<std::uint8_t>(r.config.player);
    out.stack = r.config.stack ? 1 : 0;
    out.pose = r.pose;
    out.vx_mm_s = r.velocity.vx_mm_s;
    out.vy_mm_s = r.velocity.vy_mm_s;
    out.omega_rad_s = r.velocity.omega_rad_s;
    out.head_yaw = r.body.head_yaw;
    out.head_pitch = r.body.head_pitch;
    truth_tum_.at(robot_id(r.config.team, r.config.player))->write(t, r.pose);
  }
  truth.ball = world_.ball().position;
  truth.ball_velocity_mm_s = {world_.ball().velocity_mm_s.x(), world_.ball().velocity_mm_s.y()};
  truth_board_.write<"world">(truth, sim_now_);
  ball_tum_->write(t, core::RobotPose(world_.ball().position, 0.0));
  for (auto& s : stack_) s.recorder->record(world_.robots()[s.index], s.latest, t, dt_s, sim_now_);
}

void Simulation::publish_clock(runtime::Phase phase, bool running) {
  runtime::SimClock c;
  c.sim_time_ns = sim_now_;
  c.tick = tick_;
  c.phase = static_cast<std::uint32_t>(phase);
  c.lockstep = ctx_.lockstep() ? 1 : 0;
  c.running = running ? 1 : 0;
  c.tick_period_s = kTick_s;
  clock_board_.write<"clock">(c, sim_now_);
}

/// A stack robot's line of sim-summary.json, with what its slat-net sent.
nlohmann::json Simulation::stack_robot_summary(const StackRobot& s) {
  const auto& r = world_.robots()[s.index];
  nlohmann::json robot{{"team", r.config.team},
                       {"player", r.config.player},
                       {"path_m", s.recorder->path_m()},
                       {"odometry_position_rmse_mm", s.recorder->odometry_rmse_mm()},
                       {"final_pose_mm", {r.pose.x(), r.pose.y(), r.pose.theta()}}};
  try {
    shm::Reader<net::TeamBoard> team(ctx_.board<net::TeamBoard>(r.config.team, r.config.player));
    if (const auto status = team.read<"teammates">()) {
      robot["team_sent"] = {{"messages", status->value.published},
                            {"bytes", status->value.published_bytes},
                            {"delivery_timeouts", status->value.delivery_timeouts}};
    }
  } catch (const shm::BoardError& e) {
    spdlog::warn("team board of robot {}.{}: {}", r.config.team, r.config.player, e.what());
  }
  return robot;
}

void Simulation::finish() {
  publish_clock(runtime::Phase::world, false);
  const double wall_s = core::to_seconds(core::monotonic_ns() - wall_start_);
  std::ofstream(options_.out / "events.json") << events_.events().dump(1) << '\n';
  nlohmann::json robots = nlohmann::json::array();
  for (const auto& s : stack_) robots.push_back(stack_robot_summary(s));
  nlohmann::json placements = nlohmann::json::array();
  for (const auto& p : world_.ball_placements()) {
    placements.push_back({{"t", std::round(p.t_s * 1000) / 1000}, {"from", {p.from.x, p.from.y}}, {"to", {p.to.x, p.to.y}}});
  }
  const nlohmann::json summary{{"scenario", scenario_.name},
                               {"lockstep", ctx_.lockstep()},
                               {"sim_time_s", world_.time_s()},
                               {"wall_time_s", wall_s},
                               {"speed_sim_s_per_s", wall_s > 0 ? world_.time_s() / wall_s : 0.0},
                               {"frames_rendered", cameras_.rendered()},
                               {"render_ms_mean", cameras_.render_ms_mean()},
                               {"events", events_.events().size()},
                               {"ball_placements", placements},
                               {"stack_robots", robots}};
  std::ofstream(options_.out / "sim-summary.json") << summary.dump(2) << '\n';
  spdlog::info("done: {:.1f} s simulated in {:.1f} s ({:.2f}x), {} frames at {:.2f} ms", world_.time_s(), wall_s,
               summary["speed_sim_s_per_s"].get<double>(), cameras_.rendered(), cameras_.render_ms_mean());
}

}  // namespace slat::sim
