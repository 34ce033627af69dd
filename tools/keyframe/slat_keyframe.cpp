// slat-keyframe: the keyframe gate of slat-perception from outside the
// process.
//   slat-keyframe score --json FILE   one comparison (FILE, or - for stdin) -> every value as JSON
//   slat-keyframe score FILE          the same as text
//   slat-keyframe replay RUN          the gate again over a recorded sim run, with other parameters
//   slat-keyframe experiments --run NAME=RUN ... --out DIR
//                                     the thesis's keyframe experiments (PNG figures, results.json)
// Exit status 2 for bad input or usage.
#include <CLI/CLI.hpp>

#include <fstream>
#include <iostream>

#include "experiments.hpp"
#include "run_log.hpp"
#include "score_input.hpp"
#include "slat/core/config.hpp"
#include "slat/perception/keyframe/params.hpp"

using namespace slat;
using nlohmann::json;

namespace {

constexpr int kBadInput = 2;

json read_json(const std::string& file) {
  if (file == "-") return json::parse(std::cin);
  std::ifstream in(file);
  if (!in) throw tools::keyframe::InputError("cannot read " + file);
  return json::parse(in);
}

void print_text(const perception::keyframe::GateScore& s) {
  std::cout << "e_t " << s.utility << " = (1 - " << s.lambda << ") * H_MO " << s.h_mo << " + " << s.lambda
            << " * H_SO " << s.h_so << "\n"
            << "threshold " << s.threshold << ": " << (s.keyframe ? "keyframe" : "not a keyframe") << "\n"
            << "moving objects: " << s.moving.matches.size() << " matched, |X'| = " << s.moving.outcomes
            << ", background p = " << s.moving.background << "\n";
  for (const auto& m : s.moving.matches) {
    std::cout << "  current " << m.current << " ~ keyframe " << m.keyframe << ": similarity " << m.similarity << "\n";
  }
  for (std::size_t i = 0; i < s.moving.candidate_probability.size(); ++i) {
    std::cout << "  candidate " << i << ": p = " << s.moving.candidate_probability[i]
              << (s.moving.merged[i] ? " (merged into the background)" : "") << "\n";
  }
  std::cout << "stationary objects: similarity " << s.stationary.similarity << ", ICP error ";
  if (s.stationary.icp_error_mm) {
    std::cout << *s.stationary.icp_error_mm << " mm";
    if (s.stationary.keyframe_to_current_mm) {
      std::cout << " (current to keyframe " << *s.stationary.current_to_keyframe_mm << " mm, keyframe to current "
                << *s.stationary.keyframe_to_current_mm << " mm)";
    }
    std::cout << "\n";
  } else {
    std::cout << "none (no line points on a side)\n";
  }
}

int score(const std::string& file, bool as_json, const std::string& config_dir) {
  try {
    const auto defaults = perception::keyframe::load_gate_params(config_dir).entropy;
    const auto input = tools::keyframe::parse_score_input(read_json(file), defaults);
    const perception::keyframe::GateFrame current{input.current.moving, input.current.lines, input.current.odometry,
                                                  input.self_velocity, {}};
    const auto s = perception::keyframe::entropy_score(input.keyframe, current, input.params);
    if (as_json) {
      std::cout << tools::keyframe::score_json(s).dump(2) << "\n";
    } else {
      print_text(s);
    }
    return 0;
  } catch (const json::exception& e) {
    std::cerr << "slat-keyframe: " << file << ": not valid JSON: " << e.what() << "\n";
  } catch (const tools::keyframe::InputError& e) {
    std::cerr << "slat-keyframe: " << file << ": " << e.what() << "\n";
  } catch (const core::ConfigError& e) {
    std::cerr << "slat-keyframe: " << e.what() << "\n";
  }
  return kBadInput;
}

struct ReplayOptions {
  std::string run, robot = "1_1", method, tau;
  double pr_mm = 0;
  bool json = false;
};

int replay_run(const ReplayOptions& o, const std::string& config_dir) {
  auto params = perception::keyframe::load_gate_params(config_dir);
  if (!o.method.empty()) {
    for (auto m : {perception::keyframe::GateMethod::entropy, perception::keyframe::GateMethod::histogram,
                   perception::keyframe::GateMethod::orb, perception::keyframe::GateMethod::fixed_rate}) {
      if (perception::keyframe::method_name(m) == o.method) params.method = m;
    }
  }
  if (o.tau == "adaptive") {
    params.entropy.threshold.adaptive = true;
  } else if (!o.tau.empty()) {
    params.entropy.threshold.adaptive = false;
    params.entropy.threshold.tau = std::stod(o.tau);
  }
  if (o.pr_mm > 0) params.entropy.moving.predicted_range_mm = o.pr_mm;
  const auto frames = tools::keyframe::read_gate_log(o.run, o.robot);
  const auto images = params.method == perception::keyframe::GateMethod::histogram ||
                              params.method == perception::keyframe::GateMethod::orb
                          ? tools::keyframe::read_frames(o.run, o.robot, frames)
                          : std::map<std::uint64_t, cv::Mat>{};
  const auto scores = tools::keyframe::replay(frames, params, images);
  json keyframes = json::array();
  std::vector<bool> decided;
  int agree = 0;
  for (std::size_t i = 0; i < scores.size(); ++i) {
    decided.push_back(scores[i].keyframe);
    agree += scores[i].keyframe == frames[i].keyframe;
    if (scores[i].keyframe) keyframes.push_back({{"frame", frames[i].frame}, {"t", frames[i].t_s}, {"e", scores[i].utility}});
  }
  const auto events = tools::keyframe::read_events(o.run, o.robot, {"robot_enters", "robot_leaves", "robot_count_rises", "landmarks_change"});
  const auto s = tools::keyframe::score_events(frames, decided, events, 60, 10);
  if (o.json) {
    std::cout << json{{"method", perception::keyframe::method_name(params.method)}, {"frames", s.frames},
                      {"keyframes", s.keyframes}, {"keyframe_ratio", s.keyframe_ratio}, {"events", s.events},
                      {"event_recall", s.recall}, {"keyframe_precision", s.precision},
                      {"same_as_recorded", agree}, {"keyframe_frames", keyframes}}
                     .dump(2)
              << "\n";
  } else {
    std::cout << perception::keyframe::method_name(params.method) << ": " << s.keyframes << " keyframes of " << s.frames
              << " frames (ratio " << s.keyframe_ratio << "); events " << s.detected << "/" << s.events
              << " detected (recall " << s.recall << "), precision " << s.precision << "; " << agree
              << " decisions as recorded\n";
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"The keyframe gate of slat-perception, from outside the process"};
  app.require_subcommand(1);
  std::string config_dir = core::kDefaultConfigDir, ns;
  app.add_option("--config-dir", config_dir, "folder with keyframe.yaml (the defaults)")->capture_default_str();
  app.add_option("--ns", ns, "board namespace (score reads no board; accepted like every slat tool)");
  auto* score_cmd = app.add_subcommand("score", "score one comparison given as JSON");
  std::string json_file, text_file;
  score_cmd->add_option("--json", json_file, "the comparison (JSON file, - for stdin); prints JSON");
  score_cmd->add_option("file", text_file, "the comparison; prints text");
  auto* replay_cmd = app.add_subcommand("replay", "the gate again over a recorded sim run (keyframes/, events.json)");
  ReplayOptions replay;
  replay_cmd->add_option("run", replay.run, "the run folder")->required()->check(CLI::ExistingDirectory);
  replay_cmd->add_option("--robot", replay.robot, "T_P of the robot")->capture_default_str();
  replay_cmd->add_option("--method", replay.method, "entropy, histogram, orb, fixed_rate (default: the config's)")
      ->check(CLI::IsMember({"entropy", "histogram", "orb", "fixed_rate"}));
  replay_cmd->add_option("--tau", replay.tau, "threshold, or adaptive");
  replay_cmd->add_option("--pr", replay.pr_mm, "predicted range (mm)")->check(CLI::PositiveNumber);
  replay_cmd->add_flag("--json", replay.json, "print JSON");
  auto* experiments_cmd = app.add_subcommand("experiments", "the keyframe experiments on recorded runs");
  std::vector<std::string> experiment_runs;
  std::string experiments_out = "build/keyframe-experiments";
  experiments_cmd->add_option("--run", experiment_runs, "NAME=FOLDER (NAME: the scenario's, e.g. fig51a-still-watcher)")
      ->required();
  experiments_cmd->add_option("--out", experiments_out, "folder for the PNGs and results.json")->capture_default_str();
  try {
    app.parse(argc, argv);
    if (score_cmd->parsed() && json_file.empty() == text_file.empty()) {
      throw CLI::ValidationError("score", "give the comparison either as --json FILE or as FILE");
    }
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : kBadInput;
  }
  if (score_cmd->parsed()) return score(json_file.empty() ? text_file : json_file, !json_file.empty(), config_dir);
  try {
    if (replay_cmd->parsed()) return replay_run(replay, config_dir);
    std::vector<tools::keyframe::ExperimentRun> runs;
    for (const auto& r : experiment_runs) {
      const auto eq = r.find('=');
      if (eq == std::string::npos) {
        std::cerr << "slat-keyframe: --run " << r << ": expected NAME=FOLDER\n";
        return kBadInput;
      }
      runs.push_back({r.substr(0, eq), r.substr(eq + 1)});
    }
    const auto results =
        tools::keyframe::run_experiments(runs, perception::keyframe::load_gate_params(config_dir), experiments_out);
    std::ofstream(std::filesystem::path(experiments_out) / "results.json") << results.dump(2) << "\n";
    std::cout << "wrote " << experiments_out << "/results.json and its figures\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "slat-keyframe: " << e.what() << "\n";
    return 1;
  }
}
