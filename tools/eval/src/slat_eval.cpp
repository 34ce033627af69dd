// slat-eval: metrics and plots of sim runs.
//   slat-eval ate --truth T --estimate E [--align none|se2|se3]   absolute trajectory error (TUM files)
//   slat-eval rpe --truth T --estimate E [--delta S]              relative pose error
//   slat-eval run RUN                  per robot: ATE of the estimate and of odometry, keyframe share
//                                      (at rest and moving, keyframes right after another),
//                                      teammates, tracks and ball against the truth
//   slat-eval keyframes RUN            keyframe ratio, event recall and precision, entropy timeline
//   slat-eval plot RUN... --out DIR    trajectories on the field, entropy over time, ATE against
//                                      keyframe ratio (PNG)
//   slat-eval report --run SETTING/SEED=RUN ... [--stand-and-go-run SETTING/SEED=RUN ...] --out PAGE.md
//                                      the results page of make experiments (Table 5.2 and more)
// Text on the terminal, JSON with --json. Exit status 2 for bad input or usage.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <cstdio>
#include <iostream>

#include "eval_plots.hpp"
#include "report.hpp"
#include "run_log.hpp"
#include "slat/eval/run_eval.hpp"
#include "slat/eval/trajectory.hpp"

using namespace slat;
using nlohmann::json;

namespace {

constexpr int kBadInput = 2;

struct Common {
  bool json = false;
  std::string align = "none";
  double max_dt = 0.02;
};

void print_stats(const char* name, const eval::ErrorStats& s, double scale = 1.0, const char* unit = "mm") {
  std::printf("  %-22s rmse %8.1f  mean %8.1f  median %8.1f  max %8.1f %s  (%zu)\n", name, s.rmse * scale,
              s.mean * scale, s.median * scale, s.max * scale, unit, s.count);
}

int ate_command(const std::string& truth, const std::string& estimate, const Common& c) {
  const auto a = eval::ate(eval::read_tum(truth), eval::read_tum(estimate), eval::parse_alignment(c.align), c.max_dt);
  if (c.json) {
    auto out = eval::to_json(a);
    out["alignment"] = c.align;
    std::cout << out.dump(2) << "\n";
  } else {
    std::printf("ATE (%s alignment), %zu pose pairs:\n", c.align.c_str(), a.position_mm.count);
    print_stats("position", a.position_mm);
    print_stats("heading", a.heading_rad, 180.0 / M_PI, "deg");
  }
  return 0;
}

int rpe_command(const std::string& truth, const std::string& estimate, double delta, const Common& c) {
  const auto r = eval::rpe(eval::read_tum(truth), eval::read_tum(estimate), delta, c.max_dt);
  if (c.json) {
    std::cout << json{{"delta_s", delta},
                      {"translation_mm", eval::to_json(r.translation_mm)},
                      {"rotation_deg", eval::to_json(eval::ErrorStats{r.rotation_rad.count,
                                                                     r.rotation_rad.rmse * 180 / M_PI,
                                                                     r.rotation_rad.mean * 180 / M_PI,
                                                                     r.rotation_rad.median * 180 / M_PI,
                                                                     r.rotation_rad.max * 180 / M_PI})}}
                     .dump(2)
              << "\n";
  } else {
    std::printf("RPE over %.2f s, %zu pairs:\n", delta, r.translation_mm.count);
    print_stats("translation", r.translation_mm);
    print_stats("rotation", r.rotation_rad, 180.0 / M_PI, "deg");
  }
  return 0;
}

int run_command(const std::string& run, const Common& c) {
  json robots = json::array();
  for (const auto& robot : eval::run_robots(run)) {
    const auto r = eval::evaluate_robot(run, robot, eval::parse_alignment(c.align));
    robots.push_back(eval::to_json(r));
    if (c.json) continue;
    std::printf("robot %s: %zu frames, %zu keyframes (%.1f %%), %zu of them right after another\n", robot.c_str(),
                r.frames, r.keyframes, 100 * r.keyframe_share, r.keyframes_after_keyframe);
    print_stats("own pose (estimate)", r.estimate.position_mm);
    print_stats("own pose (odometry)", r.odometry.position_mm);
    for (const auto& [name, phase] : {std::pair{"at rest", &r.at_rest}, std::pair{"moving", &r.moving}}) {
      std::printf("  %-22s %zu frames, %zu keyframes (%.1f %%), own pose rmse %.1f mm\n", name, phase->frames,
                  phase->keyframes, 100 * phase->keyframe_share(),
                  phase->position_mm.rmse);
    }
    std::printf("  %-22s estimate %.2f deg, odometry %.2f deg\n", "heading rmse",
                r.estimate.heading_rad.rmse * 180 / M_PI, r.odometry.heading_rad.rmse * 180 / M_PI);
    std::printf("  %-22s %.2fx better than odometry\n", "localization", r.odometry_over_estimate);
    print_stats("teammates", r.teammates_mm);
    print_stats("tracks", r.tracks_mm);
    print_stats("opponents' tracks", r.opponent_tracks_mm);
    print_stats("ball (seen < 1 s)", r.ball_mm);
    std::printf("  %-22s %.2f mean, %zu track samples with no robot within 1 m\n", "hypotheses", r.hypotheses_mean,
                r.tracks_unmatched);
    std::printf("  %-22s mean %.2f (3 if consistent), of %zu frames %.1f %% below the 99 %% bound, %.1f %% within "
                "the two-sided 99 %% bounds\n",
                "own pose NEES (3 dof)", r.nees_mean, r.nees_frames, 100 * r.nees_within_99, 100 * r.nees_within_bounds);
    std::printf("  %-22s %.1f ms per second, %.0f keyframes (team messages) per minute\n", "perception",
                r.perception_ms_per_s, r.keyframes_per_minute);
    if (r.team_bytes_per_minute) {
      std::printf("  %-22s %.0f messages and %.0f bytes per minute sent\n", "team", *r.team_messages_per_minute,
                  *r.team_bytes_per_minute);
    }
  }
  if (c.json) std::cout << json{{"run", run}, {"alignment", c.align}, {"robots", robots}}.dump(2) << "\n";
  return 0;
}

int keyframes_command(const std::string& run, bool as_json) {
  json robots = json::array();
  for (const auto& robot : eval::run_robots(run)) {
    const auto frames = tools::keyframe::read_gate_log(run, robot);
    std::vector<bool> decided;
    for (const auto& f : frames) decided.push_back(f.keyframe);
    auto types = tools::keyframe::kMovingObjectEvents;
    types.insert(types.end(), tools::keyframe::kStationaryObjectEvents.begin(),
                 tools::keyframe::kStationaryObjectEvents.end());
    const auto events = tools::keyframe::read_events(run, robot, types);
    const auto s = tools::keyframe::score_events(frames, decided, events, tools::keyframe::kEventWindowFrames,
                                                 tools::keyframe::kEventLeadFrames);
    json timeline = json::array();  // [t, e, H_MO, H_SO, threshold, keyframe]
    for (const auto& g : eval::read_gate_timeline(run, robot)) {
      timeline.push_back({g.t_s, g.e, g.h_mo, g.h_so, g.threshold, g.keyframe ? 1 : 0});
    }
    robots.push_back({{"robot", robot},
                      {"frames", s.frames},
                      {"keyframes", s.keyframes},
                      {"keyframe_ratio", s.keyframe_ratio},
                      {"events", s.events},
                      {"detected", s.detected},
                      {"recall", s.recall},
                      {"precision", s.precision},
                      {"mean_delay_frames", s.mean_delay_frames},
                      {"timeline", timeline}});
    if (!as_json) {
      std::printf("robot %s: %d of %d frames are keyframes (%.1f %%); %d of %d events detected (recall %.2f), "
                  "precision %.2f, mean delay %.1f frames\n",
                  robot.c_str(), s.keyframes, s.frames, 100 * s.keyframe_ratio, s.detected, s.events, s.recall,
                  s.precision, s.mean_delay_frames);
    }
  }
  if (as_json) std::cout << json{{"run", run}, {"robots", robots}}.dump(2) << "\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Metrics and plots of slat sim runs (trajectories in TUM format)", "slat-eval"};
  app.require_subcommand(1);
  std::string ns, config_dir = "config";
  app.add_option("--ns", ns, "board namespace (slat-eval reads no board; accepted like every slat tool)");
  app.add_option("--config-dir", config_dir, "folder with field.yaml (plot)")->capture_default_str();
  Common c;
  const auto common = [&](CLI::App* cmd) {
    cmd->add_flag("--json", c.json, "print JSON");
  };
  const auto trajectory_options = [&](CLI::App* cmd, std::string& truth, std::string& estimate) {
    cmd->add_option("--truth", truth, "ground truth (TUM file)")->required()->check(CLI::ExistingFile);
    cmd->add_option("--estimate", estimate, "estimated trajectory (TUM file)")->required()->check(CLI::ExistingFile);
    cmd->add_option("--max-dt", c.max_dt, "association tolerance (s)")->capture_default_str()->check(CLI::PositiveNumber);
    common(cmd);
  };
  const auto alignment_option = [&](CLI::App* cmd) {
    cmd->add_option("--align", c.align, "none (default: the field frame is absolute), se2 or se3")
        ->check(CLI::IsMember({"none", "se2", "se3"}));
  };
  std::string truth, estimate;
  auto* ate_cmd = app.add_subcommand("ate", "absolute trajectory error");
  trajectory_options(ate_cmd, truth, estimate);
  alignment_option(ate_cmd);
  auto* rpe_cmd = app.add_subcommand("rpe", "relative pose error");
  trajectory_options(rpe_cmd, truth, estimate);
  double delta = 1.0;
  rpe_cmd->add_option("--delta", delta, "time between the poses compared (s)")->capture_default_str()->check(CLI::PositiveNumber);
  std::string run;
  auto* run_cmd = app.add_subcommand("run", "localization against the truth, per robot of a run folder");
  run_cmd->add_option("run", run, "run folder (slat-team)")->required()->check(CLI::ExistingDirectory);
  alignment_option(run_cmd);
  common(run_cmd);
  auto* keyframes_cmd = app.add_subcommand("keyframes", "keyframe ratio, event recall and precision, entropy");
  keyframes_cmd->add_option("run", run, "run folder")->required()->check(CLI::ExistingDirectory);
  common(keyframes_cmd);
  std::vector<std::string> plot_runs;
  std::string plot_out;
  auto* plot_cmd = app.add_subcommand("plot", "PNG figures of runs");
  plot_cmd->add_option("runs", plot_runs, "run folders")->required()->check(CLI::ExistingDirectory);
  plot_cmd->add_option("--out", plot_out, "folder for the PNG files")->required();
  std::vector<std::string> report_runs, uneven_runs;
  std::string report_out, keyframe_results;
  auto* report_cmd = app.add_subcommand("report", "the results page of make experiments");
  report_cmd->add_option("--run", report_runs, "SETTING/SEED=FOLDER (SETTING: all, tau0.6, adaptive, tau0.7, "
                                               "tau0.8, tau0.8cap, tau0.7walk, tau0.6gap, fixed, fixed-N, alone)")
      ->required();
  report_cmd->add_option("--stand-and-go-run", uneven_runs, "SETTING/SEED=FOLDER of the stand-and-go scenario");
  report_cmd->add_option("--out", report_out, "the Markdown page (figures go to a folder of its name)")->required();
  report_cmd->add_option("--keyframe-results", keyframe_results, "slat-keyframe experiments' results.json");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : kBadInput;
  }
  try {
    if (ate_cmd->parsed()) return ate_command(truth, estimate, c);
    if (rpe_cmd->parsed()) return rpe_command(truth, estimate, delta, c);
    if (run_cmd->parsed()) return run_command(run, c);
    if (keyframes_cmd->parsed()) return keyframes_command(run, c.json);
    if (report_cmd->parsed()) {
      std::vector<tools::eval::ReportRun> runs, stand_and_go;
      for (const auto& r : report_runs) runs.push_back(tools::eval::parse_report_run(r));
      for (const auto& r : uneven_runs) stand_and_go.push_back(tools::eval::parse_report_run(r));
      tools::eval::write_report(runs, stand_and_go, report_out, keyframe_results, config_dir);
      std::cout << "wrote " << report_out << "\n";
      return 0;
    }
    const auto written = tools::eval::plot_runs(plot_runs, plot_out, config_dir);
    for (const auto& f : written) std::cout << "wrote " << f << "\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "slat-eval: " << e.what() << "\n";
    return kBadInput;
  }
}
