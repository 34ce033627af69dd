// slat-team: runs a scenario as a team on this host. It starts the sim and,
// for every robot run by the stack, the robot's processes; restarts any that
// die (with backoff, logged); and at the end of the scenario or on
// SIGINT/SIGTERM stops everything and leaves no segment and no process behind.
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <thread>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <spdlog/sinks/basic_file_sink.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include "slat/core/config.hpp"
#include "slat/core/field.hpp"
#include "slat/net/udp.hpp"
#include "slat/shm/board.hpp"
#include "slat/shm/naming.hpp"
#include "slat/sim/scenario.hpp"
#include "supervisor.hpp"

using namespace slat;
namespace fs = std::filesystem;

namespace {

std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop = true; }

// The robot processes in the order data flows; those that are built here run.
const std::vector<std::string> kRobotProcesses = {"motion", "perception", "behavior", "net"};

struct Options {
  fs::path scenario;
  std::string ns{shm::kDefaultNamespace};
  fs::path out;
  fs::path config_dir = core::kDefaultConfigDir;
  bool lockstep = false;
  double duration_s = 0;
  std::string log_level = "info";
  bool record_frames = false;
  std::vector<std::string> without;  // robot processes not to start (net: self-localization alone)
  int gc_port = 0;  // the scenario's GameController (sim to net); 0: a free port of this host
};

/// A UDP port nothing on this host is bound to now, so that parallel runs
/// (tests) do not hear each other's GameController.
int free_udp_port() {
  net::UdpSocket probe("0.0.0.0", 0);
  return probe.port();
}

fs::path own_bin_dir() { return fs::canonical("/proc/self/exe").parent_path(); }

std::string timestamp() {
  const std::time_t now = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y%m%d-%H%M%S", std::localtime(&now));
  return buf;
}

/// Removes the namespace's boards; refuses when a live process still writes one.
void clear_namespace(const std::string& ns, bool refuse_live) {
  for (const auto& name : shm::list_boards(ns)) {
    if (refuse_live) {
      try {
        const auto status = shm::BoardReader::open_any(name).writer_status();
        if (status.alive) {
          throw std::runtime_error("namespace '" + ns + "' is in use: " + name.segment() +
                                   " is written by live pid " + std::to_string(status.pid) +
                                   " (use another --ns)");
        }
      } catch (const shm::LayoutMismatch&) {
        // Left by another build: ours to remove.
      }
    }
    shm::remove_board(name);
  }
}

std::vector<std::string> common_args(const fs::path& program, const Options& o) {
  std::vector<std::string> args{program.string(), "--ns", o.ns, "--config-dir",
                                o.config_dir.string(), "--log-level", o.log_level};
  if (o.lockstep) args.emplace_back("--lockstep");
  return args;
}

struct Team {
  std::vector<team::ChildSpec> children;
  std::vector<std::string> robot_processes;  // kinds that exist here
};

core::RobotPose own_team_frame(int team, const core::RobotPose& field_pose) {
  if (team != 2) return field_pose;
  return core::RobotPose(-field_pose.x(), -field_pose.y(), core::normalize_angle(field_pose.theta() + core::kPi));
}

Team plan(const sim::Scenario& scenario, const Options& o, const fs::path& bin) {
  Team t;
  for (const auto& kind : kRobotProcesses) {
    const bool left_out = std::find(o.without.begin(), o.without.end(), kind) != o.without.end();
    if (!left_out && fs::exists(bin / ("slat-" + kind))) t.robot_processes.push_back(kind);
  }
  const bool game = scenario.game.enabled();
  const int gc_port = !game ? 0 : (o.gc_port > 0 ? o.gc_port : free_udp_port());
  auto sim_args = common_args(bin / "slat-sim", o);
  sim_args.insert(sim_args.end(), {"--scenario", o.scenario.string(), "--out", o.out.string()});
  if (game) sim_args.insert(sim_args.end(), {"--gc-port", std::to_string(gc_port)});
  if (o.duration_s > 0) sim_args.insert(sim_args.end(), {"--duration", std::to_string(o.duration_s)});
  if (o.record_frames) sim_args.emplace_back("--record-frames");
  std::string expect;
  for (const auto& k : t.robot_processes) expect += (expect.empty() ? "" : ",") + k;
  if (o.lockstep && !expect.empty()) sim_args.insert(sim_args.end(), {"--expect", expect});
  t.children.push_back({"sim", sim_args, false});
  for (const auto* robot : scenario.stack_robots()) {
    for (const auto& kind : t.robot_processes) {
      auto args = common_args(bin / ("slat-" + kind), o);
      args.insert(args.end(), {"--team", std::to_string(robot->team), "--player",
                               std::to_string(robot->player)});
      if (kind == "behavior") args.insert(args.end(), {"--scenario", o.scenario.string()});
      if (kind == "net" && game) args.insert(args.end(), {"--gc-port", std::to_string(gc_port)});
      if (kind == "perception") {
        // Localization starts from the scenario's known start pose, as the
        // thesis's experiments did, in the robot's own team's field frame
        // (team 2 plays the other way: the pose turned by pi about the centre).
        const auto start = own_team_frame(robot->team, robot->start);
        args.insert(args.end(), {"--start-pose", fmt::format("{:.1f}", start.x()), fmt::format("{:.1f}", start.y()),
                                 fmt::format("{:.3f}", core::rad_to_deg(start.theta()))});
      }
      t.children.push_back(
          {kind + "-" + std::to_string(robot->team) + "-" + std::to_string(robot->player), args, true});
    }
  }
  return t;
}

void setup_logging(const fs::path& run, const std::string& level) {
  auto console = std::make_shared<spdlog::sinks::stderr_color_sink_mt>();
  auto file = std::make_shared<spdlog::sinks::basic_file_sink_mt>((run / "logs" / "supervisor.log").string());
  auto logger = std::make_shared<spdlog::logger>("slat-team", spdlog::sinks_init_list{console, file});
  logger->set_pattern("[%H:%M:%S.%e] [%n] [%^%l%$] %v");
  // The run folder's log keeps every start, exit and restart; the terminal
  // shows what --log-level asks for.
  console->set_level(spdlog::level::from_str(level));
  file->set_level(spdlog::level::info);
  logger->set_level(spdlog::level::info);
  logger->flush_on(spdlog::level::info);
  spdlog::set_default_logger(logger);
}

void print_summary(const fs::path& run, const std::vector<team::Supervisor::Stats>& stats) {
  nlohmann::json sim;
  if (std::ifstream in(run / "sim-summary.json"); in) in >> sim;
  nlohmann::json restarts = nlohmann::json::object();
  for (const auto& s : stats) restarts[s.name] = s.starts - 1;
  nlohmann::json summary{{"run", run.string()}, {"sim", sim}, {"restarts", restarts}};
  std::ofstream(run / "summary.json") << summary.dump(2) << '\n';

  std::printf("\nrun folder: %s\n", run.c_str());
  if (!sim.is_null()) {
    std::printf("scenario %s: %.1f s simulated in %.1f s (%.2fx real time), %llu frames rendered (%.2f ms each)\n",
                sim.value("scenario", "?").c_str(), sim.value("sim_time_s", 0.0),
                sim.value("wall_time_s", 0.0), sim.value("speed_sim_s_per_s", 0.0),
                static_cast<unsigned long long>(sim.value("frames_rendered", 0)),
                sim.value("render_ms_mean", 0.0));
    for (const auto& r : sim["stack_robots"]) {
      const std::string id = std::to_string(r["team"].get<int>()) + "." + std::to_string(r["player"].get<int>());
      std::printf("  robot %s: walked %.1f m, odometry-only position RMSE %.0f mm\n", id.c_str(),
                  r["path_m"].get<double>(), r["odometry_position_rmse_mm"].get<double>());
    }
  }
  for (const auto& s : stats) {
    if (s.starts > 1) std::printf("  %s was restarted %d times\n", s.name.c_str(), s.starts - 1);
  }
}

int run(const Options& o) {
  const auto field = core::FieldModel::load(o.config_dir);
  const auto scenario = sim::load_scenario(o.scenario, field);
  fs::create_directories(o.out / "logs");
  fs::copy_file(o.scenario, o.out / "scenario.yaml", fs::copy_options::overwrite_existing);
  setup_logging(o.out, o.log_level);
  clear_namespace(o.ns, true);

  const Team team = plan(scenario, o, own_bin_dir());
  spdlog::info("scenario {} ({} stack robots, processes: {}), {}, run folder {}", scenario.name,
               scenario.stack_robots().size(), fmt::join(team.robot_processes, ", "),
               o.lockstep ? "lockstep" : "real time", o.out.string());

  team::Supervisor supervisor(o.out / "logs");
  supervisor.on_event = [](const std::string& line) { spdlog::info("{}", line); };
  for (const auto& child : team.children) supervisor.start(child);
  while (!g_stop && supervisor.poll()) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  if (g_stop) spdlog::info("stopping on signal");
  supervisor.stop_all();
  clear_namespace(o.ns, false);
  print_summary(o.out, supervisor.stats());
  const int status = supervisor.final_status();
  return g_stop ? 0 : (status <= 0 ? 0 : 1);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app("Runs a scenario as a simulated team on this host", "slat-team");
  Options o;
  app.add_option("--scenario", o.scenario, "scenario file (config/scenarios/*.yaml)")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--ns", o.ns, "namespace of the blackboards")->capture_default_str();
  app.add_option("--out", o.out, "run folder (default runs/NAME-TIME)");
  app.add_option("--config-dir", o.config_dir, "folder of the YAML configuration")->capture_default_str();
  app.add_flag("--lockstep", o.lockstep, "step every process on the sim clock (deterministic)");
  app.add_flag("--record-frames", o.record_frames, "the sim writes the upper cameras' grey frames to RUN/frames/");
  app.add_option("--duration", o.duration_s, "seconds to simulate (default: the scenario's)")
      ->check(CLI::Range(0.1, 3600.0));
  app.add_option("--log-level", o.log_level, "trace, debug, info, warn, error")->capture_default_str();
  app.add_option("--without", o.without, "robot processes not to start (e.g. net: no team communication)")
      ->check(CLI::IsMember({"perception", "behavior", "net"}));
  app.add_option("--gc-port", o.gc_port, "UDP port of the scenario's GameController (default: a free one)")
      ->check(CLI::Range(1, 65535));
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  if (!shm::is_valid_name_part(o.ns)) {
    std::fprintf(stderr, "slat-team: --ns '%s': use letters, digits, '_' or '-'\n", o.ns.c_str());
    return 2;
  }
  if (o.out.empty()) o.out = fs::path("runs") / (o.scenario.stem().string() + "-" + timestamp());
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  try {
    return run(o);
  } catch (const core::ConfigError& e) {
    std::fprintf(stderr, "slat-team: %s\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "slat-team: %s\n", e.what());
    return 1;
  }
}
