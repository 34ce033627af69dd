// slat-sim: the simulated world of a scenario. It moves the robots (stack
// robots by what their motion executed, through the error model; scripted
// robots by their script), renders every stack robot's camera, writes the
// ground truth, and in lockstep drives the whole team's clock.
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>

#include "slat/behavior/board.hpp"
#include "slat/core/nao_kinematics.hpp"
#include "slat/motion/board.hpp"
#include "slat/net/board.hpp"
#include "slat/net/gamecontroller.hpp"
#include "slat/net/udp.hpp"
#include "slat/perception/board.hpp"
#include "slat/runtime/process.hpp"
#include "slat/shm/camera_image.hpp"
#include "slat/sim/render/renderer.hpp"
#include "slat/sim/run_output.hpp"
#include "slat/sim/scenario.hpp"
#include "slat/sim/truth_board.hpp"
#include "slat/sim/world.hpp"

using namespace slat;
namespace fs = std::filesystem;
namespace render = slat::sim::render;

namespace {

constexpr double kTickHz = 100;
constexpr double kTick_s = 1.0 / kTickHz;
constexpr auto kTickNs = static_cast<core::Nanoseconds>(1e9 / kTickHz);

struct Options {
  fs::path scenario;
  std::string gc_address = "127.255.255.255";  // the sim's GameController broadcasts here
  int gc_port = 3838;
  fs::path out;
  double duration_s = 0;  // 0: the scenario's
  std::vector<std::string> expect;  // process kinds of each stack robot (lockstep)
  double ack_timeout_s = 60;
  bool record_frames = false;  // the upper cameras' grey images to frames/ (gate baselines)
};

std::string robot_id(int team, int player) {
  return std::to_string(team) + "_" + std::to_string(player);
}

/// The board each robot process writes (net's is the team board).
std::string board_of(const std::string& process) {
  return process == "net" ? std::string(net::TeamBoard::kind) : process;
}

/// The lockstep phases a robot process steps in (slat-net sends, then delivers).
std::vector<runtime::Phase> phases_of(const std::string& kind) {
  if (kind == "motion") return {runtime::Phase::motion};
  if (kind == "perception") return {runtime::Phase::perception};
  if (kind == "behavior") return {runtime::Phase::behavior};
  if (kind == "net") return {runtime::Phase::net, runtime::Phase::team_delivery};
  throw std::invalid_argument("--expect: unknown process kind '" + kind + "'");
}

/// What one stack robot has in the sim: its motion input, its camera output.
struct StackRobot {
  std::size_t index = 0;  // into World::robots()
  std::unique_ptr<shm::Reader<motion::Board>> motion;
  std::unique_ptr<shm::Writer<shm::CameraBoard>> camera;
  std::optional<core::Pose2D<core::OdometryFrame, core::RobotFrame>> first_odometry;
  std::unique_ptr<sim::TumWriter> odometry_tum;
  double odometry_sq_error_sum = 0;
  std::size_t odometry_samples = 0;
  double path_mm = 0;
  std::optional<motion::MotionState> latest;
  double next_frame_s = 0;  // staggered per robot: one render per tick at most
  double last_head_yaw = 0;
  // What the robot itself perceives and believes, recorded for the run folder.
  std::unique_ptr<sim::TumWriter> estimate_tum;
  std::ofstream world_log;
  std::unique_ptr<shm::Reader<perception::Board>> perception;
  std::uint64_t perception_seen = 0;
  std::ofstream keyframes;
  // What its behavior does: behavior/robot_T_P.jsonl.
  std::unique_ptr<shm::Reader<behavior::Board>> behavior;
  std::ofstream behavior_log;
  std::string last_behavior;  // game/role/state of the latest line
  double next_behavior_s = 0;
};

/// The sim's GameController on the wire: the scenario's game as the packets
/// a real one broadcasts, twice a second of sim time and at once when the
/// state changes.
class GameControllerSender {
 public:
  GameControllerSender(const sim::GameScript& script, std::string address, int port)
      : script_(script), address_(std::move(address)), port_(port) {
    if (script_.enabled()) socket_ = std::make_unique<net::UdpSocket>("0.0.0.0", 0);
  }

  void tick(double t_s) {
    if (!socket_) return;
    const auto game = sim::game_at(script_, t_s, packet_number_);
    if (game.state == last_state_ && t_s < next_send_s_) return;
    if (!socket_->send_to(net::encode_game_control(game), address_, port_)) {
      spdlog::warn("GameController packet to {}:{} not sent", address_, port_);
    }
    ++packet_number_;
    last_state_ = game.state;
    next_send_s_ = t_s + 0.5;
  }

 private:
  const sim::GameScript& script_;
  std::string address_;
  int port_;
  std::unique_ptr<net::UdpSocket> socket_;
  std::uint8_t packet_number_ = 0;
  std::optional<net::GameState> last_state_;
  double next_send_s_ = 0;
};

struct AckWait {
  runtime::Phase phase;
  std::string process;
  std::unique_ptr<shm::Reader<runtime::ProcessPart>> board;
};

class Simulation {
 public:
  Simulation(runtime::Context& ctx, const Options& options)
      : ctx_(ctx),
        options_(options),
        field_(core::FieldModel::load(ctx.config_dir())),
        cameras_(core::load_camera_config(ctx.config_dir())),
        scenario_(sim::load_scenario(options.scenario, field_)),
        world_(scenario_, field_),
        renderer_(field_, render_options()),
        clock_board_(ctx.board<runtime::ClockBoard>(0, 0)),
        truth_board_(ctx.board<sim::TruthBoard>(0, 0)),
        game_controller_(scenario_.game, options.gc_address, options.gc_port) {
    ctx.attach(clock_board_);
    duration_s_ = options.duration_s > 0 ? options.duration_s : scenario_.duration_s;
    open_run_folder();
    for (std::size_t i = 0; i < world_.robots().size(); ++i) {
      const auto& r = world_.robots()[i];
      truth_tum_.emplace(robot_id(r.config.team, r.config.player),
                         std::make_unique<sim::TumWriter>(options.out / "truth" /
                                                          ("robot_" + robot_id(r.config.team, r.config.player) + ".tum")));
      if (r.config.stack) add_stack_robot(i);
    }
    ball_tum_ = std::make_unique<sim::TumWriter>(options.out / "truth" / "ball.tum");
    spdlog::info("scenario {}: {} robots ({} run by the stack), {:.0f} s, {}", scenario_.name,
                 world_.robots().size(), stack_.size(), duration_s_,
                 ctx.lockstep() ? "lockstep" : "real time");
  }

  void run() {
    wall_start_ = core::monotonic_ns();
    if (ctx_.lockstep()) {
      run_lockstep();
    } else {
      // Real time: the world advances by the time that really passed, so it
      // keeps pace with the processes even when a tick overruns.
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
    finish();
  }

 private:
  static render::RenderOptions render_options() { return {}; }

  void open_run_folder() {
    fs::create_directories(options_.out / "truth");
    fs::create_directories(options_.out / "odometry");
    fs::create_directories(options_.out / "estimate");
    fs::create_directories(options_.out / "keyframes");
    fs::create_directories(options_.out / "behavior");
    visibility_.open(options_.out / "truth" / "visibility.jsonl");
    if (!visibility_) throw std::runtime_error("cannot write to " + options_.out.string());
  }

  void add_stack_robot(std::size_t index) {
    const auto& r = world_.robots()[index];
    StackRobot s;
    s.index = index;
    const int team = r.config.team, player = r.config.player;
    s.motion = std::make_unique<shm::Reader<motion::Board>>(ctx_.board<motion::Board>(team, player));
    s.camera = std::make_unique<shm::Writer<shm::CameraBoard>>(ctx_.board<shm::CameraBoard>(team, player));
    s.perception = std::make_unique<shm::Reader<perception::Board>>(ctx_.board<perception::Board>(team, player));
    s.behavior = std::make_unique<shm::Reader<behavior::Board>>(ctx_.board<behavior::Board>(team, player));
    s.next_frame_s = static_cast<double>(stack_.size()) * kTick_s;
    const std::string id = robot_id(r.config.team, r.config.player);
    s.odometry_tum = std::make_unique<sim::TumWriter>(options_.out / "odometry" / ("robot_" + id + ".tum"));
    s.estimate_tum = std::make_unique<sim::TumWriter>(options_.out / "estimate" / ("robot_" + id + ".tum"));
    s.keyframes.open(options_.out / "keyframes" / ("robot_" + id + ".jsonl"));
    s.world_log.open(options_.out / "estimate" / ("world_" + id + ".jsonl"));
    s.behavior_log.open(options_.out / "behavior" / ("robot_" + id + ".jsonl"));
    stack_.push_back(std::move(s));
    for (const auto& kind : options_.expect) {
      for (const auto phase : phases_of(kind)) {
        waits_.push_back(AckWait{phase, kind, nullptr});
        wait_robot_.push_back(index);
      }
    }
  }

  /// The latest motion state of a stack robot (its board may not exist yet).
  std::optional<motion::MotionState> motion_of(StackRobot& s) {
    const auto state = s.motion->read<"state">();
    if (!state) return std::nullopt;
    return state->value;
  }

  void tick(core::Nanoseconds sim_now, double dt_s) {
    sim_now_ = sim_now;
    ++tick_;
    for (auto& s : stack_) s.latest = motion_of(s);
    world_.step(dt_s, [&](const sim::SimRobot& robot) -> std::optional<motion::MotionState> {
      for (auto& s : stack_) {
        if (&world_.robots()[s.index] == &robot) return s.latest;
      }
      return std::nullopt;
    });
    game_controller_.tick(world_.time_s());
    write_truth(dt_s);
    render_cameras();
  }

  void write_truth(double dt_s) {
    sim::WorldTruth truth;
    truth.sim_time_ns = sim_now_;
    truth.tick = tick_;
    const double t = world_.time_s();
    for (const auto& r : world_.robots()) {
      if (truth.robot_count == sim::kMaxRobots) break;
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
    for (auto& s : stack_) {
      write_odometry(s, t, dt_s);
      record_robot(s, t);
    }
  }

  /// Per perception frame: the gate's decision and localization's world
  /// model (the own pose also as TUM, for the trajectory tools).
  void record_robot(StackRobot& s, double t) {
    if (s.perception->open()) {
      if (s.perception->entry<"frame">().version() > s.perception_seen) {
        if (const auto frame = s.perception->read<"frame">()) {
          s.perception_seen = frame->info.version;
          s.keyframes << gate_record(s, t, frame->value).dump() << '\n';
          record_world(s, t, frame->value);
        }
      }
    }
    record_behavior(s, t);
  }

  /// One line of behavior/robot_T_P.jsonl whenever the game state, the role
  /// or the role's state changes, and twice a second anyway.
  void record_behavior(StackRobot& s, double t) {
    const auto status = s.behavior->read<"status">();
    if (!status) return;
    const auto& b = status->value;
    const std::string what = fmt::format("{}/{}/{}", b.game.view(), b.role.view(), b.state.view());
    if (what == s.last_behavior && t < s.next_behavior_s) return;
    s.last_behavior = what;
    s.next_behavior_s = t + 0.5;
    const auto pose = [](const core::RobotPose& p) {
      return nlohmann::json{std::round(p.x()), std::round(p.y()), std::round(core::rad_to_deg(p.theta()) * 10) / 10};
    };
    s.behavior_log << nlohmann::json{{"t", std::round(t * 1000) / 1000}, {"game", b.game}, {"role", b.role},
                                     {"state", b.state}, {"target", pose(b.target)},
                                     {"believed", pose(b.believed_pose)}}.dump()
                   << '\n';
  }

  /// One line of keyframes/robot_T_P.jsonl: the gate's decision with every
  /// value it computed and its inputs (the candidates' ground points and the
  /// odometry), so that slat-keyframe can replay the run with other
  /// parameters. Candidates are the frame's only if written for it.
  nlohmann::json gate_record(StackRobot& s, double t, const perception::FrameInfo& frame) {
    nlohmann::json record{{"t", std::round(t * 1000) / 1000},
                          {"frame", frame.frame_number},
                          {"camera", frame.camera},
                          {"keyframe", frame.keyframe}};
    const auto status = s.perception->read<"keyframe">();
    if (!status || status->value.frame_number != frame.frame_number) return record;
    record["gate"] = shm::to_json_value(status->value);
    const auto same_frame = [&](const auto& entry) { return entry && entry->info.stamp_ns == frame.stamp_ns; };
    if (const auto timing = s.perception->read<"timing">(); same_frame(timing)) {
      record["ms"] = shm::to_json_value(timing->value);  // perception's cost of the frame, per stage
    }
    const auto round_mm = [](const auto& p) { return nlohmann::json{std::round(p.x), std::round(p.y)}; };
    if (const auto moving = s.perception->read<"moving">(); same_frame(moving)) {
      auto& out = record["moving"] = nlohmann::json::array();
      for (std::size_t i = 0; i < std::min<std::size_t>(moving->value.count, moving->value.candidates.size()); ++i) {
        const auto& c = moving->value.candidates[i];
        if (c.ground_valid) out.push_back(round_mm(c.ground));
      }
    }
    if (const auto lines = s.perception->read<"lines">(); same_frame(lines)) {
      auto& out = record["lines"] = nlohmann::json::array();
      for (std::size_t i = 0; i < std::min<std::size_t>(lines->value.count, lines->value.points.size()); ++i) {
        out.push_back(round_mm(lines->value.points[i].ground));
      }
    }
    if (const auto found = s.perception->read<"detections">(); frame.keyframe && same_frame(found)) {
      record["detections"] = detections_record(found->value);
    }
    return record;
  }

  /// A keyframe's detections, robot-relative mm, for tracing what the
  /// filter was given: lines [ax, ay, bx, by], landmarks [kind, x, y],
  /// robots [x, y, team], the ball [x, y].
  static nlohmann::json detections_record(const perception::Detections& d) {
    const auto mm = [](double v) { return std::round(v); };
    nlohmann::json out{{"lines", nlohmann::json::array()},
                       {"landmarks", nlohmann::json::array()},
                       {"robots", nlohmann::json::array()}};
    for (std::size_t i = 0; i < std::min<std::size_t>(d.line_count, d.lines.size()); ++i) {
      const auto& l = d.lines[i];
      out["lines"].push_back({mm(l.a.x), mm(l.a.y), mm(l.b.x), mm(l.b.y)});
    }
    for (std::size_t i = 0; i < std::min<std::size_t>(d.landmark_count, d.landmarks.size()); ++i) {
      const auto& l = d.landmarks[i];
      out["landmarks"].push_back({static_cast<int>(l.kind), mm(l.position.x), mm(l.position.y)});
    }
    for (std::size_t i = 0; i < std::min<std::size_t>(d.robot_count, d.robots.size()); ++i) {
      const auto& r = d.robots[i];
      out["robots"].push_back({mm(r.position.x), mm(r.position.y), r.team});
    }
    if (d.ball.valid) out["ball"] = {mm(d.ball.position.x), mm(d.ball.position.y)};
    return out;
  }

  /// The own pose's covariance (x, y, theta; row major) in the sim's field
  /// frame: turning by pi flips the signs of x and y, so of their
  /// correlations with theta.
  static nlohmann::json own_covariance(const std::array<double, 9>& c, double flip) {
    nlohmann::json out = nlohmann::json::array();
    for (std::size_t i = 0; i < 9; ++i) {
      const bool mixed = (i / 3 == 2) != (i % 3 == 2);  // x or y with theta
      out.push_back(mixed ? flip * c[i] : c[i]);
    }
    return out;
  }

  /// estimate/world_T_P.jsonl: localization's world model of the frame
  /// (own pose, teammates, tracks, ball, hypotheses), and the own pose in
  /// estimate/robot_T_P.tum.
  void record_world(StackRobot& s, double t, const perception::FrameInfo& frame) {  // t: this tick's sim time
    const auto world = s.perception->read<"world">();
    if (!world || world->info.stamp_ns != frame.stamp_ns) return;
    const auto& w = world->value;
    t -= core::to_seconds(sim_now_ - frame.stamp_ns);  // the frame's own time, not this tick's
    // A robot localizes in its own team's field frame; team 2 plays the
    // other way, so its poses turn by pi about the centre into the sim's.
    const double flip = world_.robots()[s.index].config.team == 2 ? -1.0 : 1.0;
    const auto to_field = [&](const core::RobotPose& p) {
      return core::RobotPose(flip * p.x(), flip * p.y(), p.theta() + (flip < 0 ? core::kPi : 0.0));
    };
    const auto point = [&](const perception::FieldPoint& p) {
      return nlohmann::json{std::round(flip * p.x), std::round(flip * p.y)};
    };
    if (w.own.valid) s.estimate_tum->write(t, to_field(w.own.pose));  // unknown while penalised
    const auto pose = [&](const core::RobotPose& field_pose) {
      const auto p = to_field(field_pose);
      return nlohmann::json{std::round(p.x()), std::round(p.y()), std::round(p.theta() * 1e4) / 1e4};
    };
    nlohmann::json record{{"t", std::round(t * 1000) / 1000},
                          {"keyframe", frame.keyframe},
                          {"hypotheses", w.hypothesis_count},
                          {"nis_per_dof", w.statistics.last_keyframe_nis_per_dof}};
    if (w.own.valid) {
      record["own"] = pose(w.own.pose);
      record["own_sigma_mm"] = std::round(std::sqrt(w.own.covariance[0] + w.own.covariance[4]));
      record["own_covariance"] = own_covariance(w.own.covariance, flip);
    }
    if (const auto& c = w.odometry_calibration; c.valid) {
      const auto rounded = [](float v) { return std::round(static_cast<double>(v) * 1e4) / 1e4; };
      record["odometry_calibration"] = {{"forward_scale", rounded(c.forward_scale)},
                                        {"lateral_scale", rounded(c.lateral_scale)},
                                        {"turn_scale", rounded(c.turn_scale)},
                                        {"drift_rad_per_m", rounded(c.drift_rad_per_m)}};
    }
    auto& mates = record["teammates"] = nlohmann::json::array();
    for (const auto& m : w.teammates) {
      if (m.valid) mates.push_back({{"player", m.player}, {"pose", pose(m.pose)}});
    }
    auto& tracks = record["tracks"] = nlohmann::json::array();
    for (std::size_t i = 0; i < std::min<std::size_t>(w.track_count, w.tracks.size()); ++i) {
      const auto& k = w.tracks[i];
      tracks.push_back({{"id", k.id},
                        {"team", k.team},
                        {"position", point(k.position)},
                        {"velocity", {std::round(flip * k.vx), std::round(flip * k.vy)}},
                        {"moving_probability", std::round(static_cast<double>(k.moving_probability) * 100) / 100},
                        {"sigma_mm", std::round(std::sqrt(k.position_covariance[0] + k.position_covariance[3]))},
                        {"log_odds", std::round(static_cast<double>(k.log_odds) * 100) / 100},
                        {"age_s", std::round(core::to_seconds(w.stamp_ns - k.last_seen_ns) * 1000) / 1000}});
    }
    if (w.ball.valid) {
      record["ball"] = {{"position", point(w.ball.position)},
                        {"age_s", std::round(core::to_seconds(w.stamp_ns - w.ball.last_seen_ns) * 1000) / 1000}};
    }
    s.world_log << record.dump() << '\n';
  }

  void write_odometry(StackRobot& s, double t, double dt_s) {
    if (!s.latest) return;
    const auto& robot = world_.robots()[s.index];
    const auto& odo = s.latest->sample.odometry;
    if (!s.first_odometry) s.first_odometry = odo;
    const core::RobotPose estimate = robot.config.start * (s.first_odometry->inverse() * odo);
    s.odometry_tum->write(t, estimate);
    const double error = core::distance(estimate.position(), robot.pose.position());
    s.odometry_sq_error_sum += error * error;
    ++s.odometry_samples;
    s.path_mm += std::hypot(robot.velocity.vx_mm_s, robot.velocity.vy_mm_s) * dt_s;
  }

  /// Renders the cameras whose frame is due. Robots' frames are staggered
  /// over the ticks, so that no tick renders more than one robot's.
  void render_cameras() {
    const double t = world_.time_s();
    std::vector<render::RenderRobot> robots;
    for (auto& s : stack_) {
      if (t + 1e-9 < s.next_frame_s) continue;
      s.next_frame_s += 1.0 / scenario_.camera_rate_hz;
      if (world_.robots()[s.index].body.stamp_ns == 0) continue;  // no body yet: its motion has not started
      if (robots.empty()) {
        for (const auto& r : world_.robots()) robots.push_back({r.pose, r.config.team, r.config.player, true});
      }
      render_camera(s, core::CameraId::upper, s.camera->entry<"upper">(), robots);
      if (scenario_.lower_camera) render_camera(s, core::CameraId::lower, s.camera->entry<"lower">(), robots);
      s.last_head_yaw = world_.robots()[s.index].body.head_yaw;
      ++frame_;
    }
  }

  void render_camera(StackRobot& s, core::CameraId id, shm::RingWriter<shm::CameraImage>& ring,
                     std::vector<render::RenderRobot>& robots) {
    const auto& robot = world_.robots()[s.index];
    // The true camera: the body as reported, plus its orientation error
    // (perception computes its camera from the report on the motion board).
    const auto& error = robot.camera_error;
    const core::TorsoState torso{robot.body.torso_height_mm, robot.body.torso_roll + error.torso_roll,
                                 robot.body.torso_pitch + error.torso_pitch};
    const auto model = core::camera_model(cameras_, id, torso, robot.body.head_yaw + error.head_yaw,
                                          robot.body.head_pitch);
    for (std::size_t i = 0; i < robots.size(); ++i) robots[i].visible = i != s.index;
    // Blur follows how fast the camera turns: the body's turn plus the head's.
    const double head_rate = (robot.body.head_yaw - s.last_head_yaw) * scenario_.camera_rate_hz;
    render::RenderScene scene{robots, world_.ball().position, frame_,
                              robot.velocity.omega_rad_s + head_rate};
    const auto start = core::monotonic_ns();
    auto& image = ring.begin();
    image.stamp_ns = robot.body.stamp_ns;
    image.frame_number = frame_;
    image.camera = static_cast<std::uint8_t>(id);
    image.width = static_cast<std::uint16_t>(model.width());
    image.height = static_cast<std::uint16_t>(model.height());
    image.fx = model.intrinsics().fx;
    image.fy = model.intrinsics().fy;
    image.cx = model.intrinsics().cx;
    image.cy = model.intrinsics().cy;
    image.extrinsics = model.extrinsics();
    render::Visibility visibility;
    renderer_.render(scene, render::CameraView::of_robot(robot.pose, model), image.pixels(), &visibility);
    ring.commit(image.stamp_ns);
    render_ns_ += core::monotonic_ns() - start;
    if (options_.record_frames && id == core::CameraId::upper) record_frame(robot.config, image);
    ++rendered_;
    const auto observation = sim::observation_of(visibility, world_.time_s(), robot.config.team,
                                                 robot.config.player, std::string(core::to_string(id)), frame_);
    events_.observe(observation);
    visibility_ << sim::visibility_json(observation, visibility, robot.pose).dump() << '\n';
  }

  /// frames/robot_T_P/FRAME.png: the frame's Y channel, for the image
  /// baselines of the keyframe experiments.
  void record_frame(const sim::ScenarioRobot& robot, const shm::CameraImage& image) {
    const auto folder = options_.out / "frames" / ("robot_" + robot_id(robot.team, robot.player));
    fs::create_directories(folder);
    const cv::Mat yuyv(image.height, image.width, CV_8UC2, const_cast<std::uint8_t*>(image.pixels().data()));
    cv::Mat grey;
    cv::extractChannel(yuyv, grey, 0);
    cv::imwrite((folder / (std::to_string(image.frame_number) + ".png")).string(), grey);
  }

  void publish_clock(runtime::Phase phase, bool running = true) {
    runtime::SimClock c;
    c.sim_time_ns = sim_now_;
    c.tick = tick_;
    c.phase = static_cast<std::uint32_t>(phase);
    c.lockstep = ctx_.lockstep() ? 1 : 0;
    c.running = running ? 1 : 0;
    c.tick_period_s = kTick_s;
    clock_board_.write<"clock">(c, sim_now_);
  }

  void open_ack_boards() {
    for (std::size_t i = 0; i < waits_.size(); ++i) {
      const auto& robot = world_.robots()[wait_robot_[i]];
      auto& w = waits_[i];
      const auto name = ctx_.board(board_of(w.process), robot.config.team, robot.config.player);
      w.board = std::make_unique<shm::Reader<runtime::ProcessPart>>(name);
      if (!w.board->wait_open(core::from_seconds(options_.ack_timeout_s))) {
        throw std::runtime_error("lockstep: " + name.segment() + " did not appear");
      }
    }
  }

  void wait_for_acks(runtime::Phase phase) {
    for (auto& w : waits_) {
      if (w.phase != phase) continue;
      const auto start = core::monotonic_ns();
      bool warned = false;
      while (!ctx_.stop_requested()) {
        const auto ack = w.board->read<"step">();
        if (ack && ack->value.tick == tick_ && ack->value.phase == static_cast<std::uint32_t>(phase)) break;
        w.board->entry<"step">().wait_newer(ack ? ack->info.version : 0, 100 * core::kNanosPerMilli);
        const double waited = core::to_seconds(core::monotonic_ns() - start);
        if (!warned && waited > 5) {
          spdlog::warn("lockstep: waiting for {} at tick {}", w.board->name().segment(), tick_);
          warned = true;
        }
        if (waited > options_.ack_timeout_s) {
          throw std::runtime_error("lockstep: " + w.board->name().segment() +
                                   " did not step within " + std::to_string(options_.ack_timeout_s) + " s");
        }
        ctx_.publish_if_due();
      }
    }
  }

  void run_lockstep() {
    open_ack_boards();
    const runtime::Phase phases[] = {runtime::Phase::motion, runtime::Phase::perception, runtime::Phase::behavior,
                                     runtime::Phase::net, runtime::Phase::team_delivery};
    while (!ctx_.stop_requested() && world_.time_s() + 1e-9 < duration_s_) {
      tick(static_cast<core::Nanoseconds>(tick_ + 1) * kTickNs, kTick_s);
      for (const auto phase : phases) {
        const bool anyone = std::any_of(waits_.begin(), waits_.end(),
                                        [&](const AckWait& w) { return w.phase == phase; });
        if (!anyone) continue;
        publish_clock(phase);
        wait_for_acks(phase);
      }
      ctx_.publish_if_due();
    }
  }

  /// What the robot's slat-net has sent so far; none without one.
  std::optional<nlohmann::json> team_messages_sent(int team, int player) {
    try {
      shm::Reader<net::TeamBoard> team_board(ctx_.board<net::TeamBoard>(team, player));
      const auto status = team_board.read<"teammates">();
      if (!status) return std::nullopt;
      return nlohmann::json{{"messages", status->value.published},
                            {"bytes", status->value.published_bytes},
                            {"delivery_timeouts", status->value.delivery_timeouts}};
    } catch (const shm::BoardError& e) {
      spdlog::warn("team board of robot {}.{}: {}", team, player, e.what());
      return std::nullopt;
    }
  }

  void finish() {
    publish_clock(runtime::Phase::world, false);
    const double wall_s = core::to_seconds(core::monotonic_ns() - wall_start_);
    std::ofstream(options_.out / "events.json") << events_.events().dump(1) << '\n';
    nlohmann::json robots = nlohmann::json::array();
    for (const auto& s : stack_) {
      const auto& r = world_.robots()[s.index];
      const double rmse = s.odometry_samples ? std::sqrt(s.odometry_sq_error_sum / static_cast<double>(s.odometry_samples)) : 0.0;
      robots.push_back({{"team", r.config.team},
                        {"player", r.config.player},
                        {"path_m", s.path_mm * 1e-3},
                        {"odometry_position_rmse_mm", rmse},
                        {"final_pose_mm", {r.pose.x(), r.pose.y(), r.pose.theta()}}});
      if (const auto sent = team_messages_sent(r.config.team, r.config.player)) robots.back()["team_sent"] = *sent;
    }
    nlohmann::json placements = nlohmann::json::array();
    for (const auto& p : world_.ball_placements()) {
      placements.push_back({{"t", std::round(p.t_s * 1000) / 1000}, {"from", {p.from.x, p.from.y}}, {"to", {p.to.x, p.to.y}}});
    }
    const nlohmann::json summary{
        {"scenario", scenario_.name},
        {"lockstep", ctx_.lockstep()},
        {"sim_time_s", world_.time_s()},
        {"wall_time_s", wall_s},
        {"speed_sim_s_per_s", wall_s > 0 ? world_.time_s() / wall_s : 0.0},
        {"frames_rendered", rendered_},
        {"render_ms_mean", rendered_ ? core::to_seconds(render_ns_) * 1e3 / static_cast<double>(rendered_) : 0.0},
        {"events", events_.events().size()},
        {"ball_placements", placements},
        {"stack_robots", robots}};
    std::ofstream(options_.out / "sim-summary.json") << summary.dump(2) << '\n';
    spdlog::info("done: {:.1f} s simulated in {:.1f} s ({:.2f}x), {} frames at {:.2f} ms",
                 world_.time_s(), wall_s, summary["speed_sim_s_per_s"].get<double>(), rendered_,
                 summary["render_ms_mean"].get<double>());
  }

  runtime::Context& ctx_;
  Options options_;
  core::FieldModel field_;
  core::CameraConfig cameras_;
  sim::Scenario scenario_;
  sim::World world_;
  render::Renderer renderer_;
  shm::Writer<runtime::ClockBoard> clock_board_;
  shm::Writer<sim::TruthBoard> truth_board_;
  GameControllerSender game_controller_;
  std::vector<StackRobot> stack_;
  std::vector<AckWait> waits_;
  std::vector<std::size_t> wait_robot_;
  std::map<std::string, std::unique_ptr<sim::TumWriter>> truth_tum_;
  std::unique_ptr<sim::TumWriter> ball_tum_;
  std::ofstream visibility_;
  sim::EventDetector events_;
  double duration_s_ = 0;
  std::uint64_t tick_ = 0;
  std::uint64_t frame_ = 0;
  std::uint64_t rendered_ = 0;
  core::Nanoseconds render_ns_ = 0;
  core::Nanoseconds sim_now_ = 0;
  core::Nanoseconds wall_start_ = 0;
};

}  // namespace

int main(int argc, char** argv) {
  runtime::Process process("slat-sim", "Simulated world, cameras and ground truth of a scenario");
  Options o;
  auto& cli = process.cli();
  cli.add_option("--scenario", o.scenario, "scenario file")->required()->check(CLI::ExistingFile);
  cli.add_option("--out", o.out, "run folder")->required();
  cli.add_option("--duration", o.duration_s, "seconds to simulate (default: the scenario's)")
      ->check(CLI::Range(0.0, 3600.0));
  cli.add_option("--expect", o.expect, "lockstep: process kinds each stack robot runs")
      ->delimiter(',')
      ->check(CLI::IsMember({"motion", "perception", "behavior", "net"}));
  cli.add_option("--ack-timeout", o.ack_timeout_s, "lockstep: seconds to wait for a process");
  cli.add_flag("--record-frames", o.record_frames, "write the upper cameras' grey frames to RUN/frames/");
  cli.add_option("--gc-address", o.gc_address, "where the scenario's GameController packets go");
  cli.add_option("--gc-port", o.gc_port, "their UDP port")->check(CLI::Range(1, 65535));
  return process.run(argc, argv, [&](runtime::Context& ctx) {
    Simulation sim(ctx, o);
    sim.run();
  });
}
