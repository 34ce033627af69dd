#include "report.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <string_view>
#include <stdexcept>

#include "eval_plots.hpp"
#include "slat/eval/run_eval.hpp"

namespace slat::tools::eval {

namespace fs = std::filesystem;
using slat::eval::RobotEval;

namespace {

// The rows of Table 5.2, in order, with what each setting is.
const std::vector<std::pair<std::string, std::string>> kSettings{
    {"all", "all frames (every frame a keyframe)"},
    {"tau0.6", "entropy gate, tau = 0.6"},
    {"adaptive", "entropy gate, adaptive tau_a"},
    {"tau0.7", "entropy gate, tau = 0.7"},
    {"tau0.8", "entropy gate, tau = 0.8"},
    {"tau0.8cap", "entropy gate, tau = 0.8, at most 15 frames (0.5 s) apart (our addition)"},
    {"tau0.7walk", "entropy gate, tau = 0.7, at the latest after 60 mm or 0.1 rad of odometry (our addition)"},
    {"tau0.6gap", "entropy gate, tau = 0.6, at least 6 frames (0.2 s) apart (our addition)"},
    {"fixed", "fixed rate at the share of tau = 0.6"},
    {"alone", "tau = 0.6, self-localization alone (no slat-net)"}};
constexpr double kShareTarget = 0.25;

/// The gate's settings that the suite pairs with a fixed rate at their share.
const std::vector<std::string> kGateSettings{"tau0.6", "adaptive", "tau0.7", "tau0.8", "tau0.8cap", "tau0.7walk"};
/// A fixed-rate baseline at another gate setting's share: "fixed-N", every N-th frame.
constexpr std::string_view kFixedEveryPrefix = "fixed-";
bool is_fixed_every(const std::string& setting) {
  if (setting.rfind(kFixedEveryPrefix, 0) != 0 || setting.size() == kFixedEveryPrefix.size()) return false;
  return std::all_of(setting.begin() + static_cast<std::ptrdiff_t>(kFixedEveryPrefix.size()), setting.end(),
                     [](char c) { return c >= '0' && c <= '9'; });
}

/// Any fixed-rate baseline: at tau 0.6's share ("fixed") or every N-th frame ("fixed-N").
bool is_fixed_rate(const std::string& setting) { return setting == "fixed" || is_fixed_every(setting); }

struct Spread {
  double mean = 0, min = 0, max = 0;
  std::size_t n = 0;
};
Spread spread(const std::vector<double>& v) {
  Spread s;
  s.n = v.size();
  if (v.empty()) return s;
  s.min = *std::min_element(v.begin(), v.end());
  s.max = *std::max_element(v.begin(), v.end());
  for (const double x : v) s.mean += x;
  s.mean /= static_cast<double>(v.size());
  return s;
}

std::string fmt(double v, int digits = 0) {
  std::ostringstream o;
  o.setf(std::ios::fixed);
  o.precision(digits);
  o << v;
  return o.str();
}
std::string fmt_spread(const Spread& s, int digits = 0, double scale = 1.0) {
  if (s.n == 0) return "–";
  if (s.n == 1) return fmt(s.mean * scale, digits);
  return fmt(s.mean * scale, digits) + " (" + fmt(s.min * scale, digits) + "–" + fmt(s.max * scale, digits) + ")";
}


/// evaluations[setting][robot] over seeds.
using Table = std::map<std::string, std::map<std::string, std::vector<RobotEval>>>;

std::vector<double> values(const std::vector<RobotEval>& runs, double (*of)(const RobotEval&)) {
  std::vector<double> out;
  for (const auto& r : runs) out.push_back(of(r));
  return out;
}
double ate_of(const RobotEval& r) { return r.estimate.position_mm.rmse; }
double odometry_of(const RobotEval& r) { return r.odometry.position_mm.rmse; }
double share_of(const RobotEval& r) { return r.keyframe_share; }
double heading_of(const RobotEval& r) { return r.estimate.heading_rad.rmse * 180.0 / M_PI; }

/// The thesis's claims (abstract, §5.3) and the gate-against-fixed-rate
/// target, each said plainly with the numbers of the best setting within the
/// 25 % share.
void thesis_claims(std::ostream& md, Table& table, const std::set<std::string>& robots, const std::string& best) {
  const auto mean = [&](const std::string& setting, const std::string& robot, double (*of)(const RobotEval&)) {
    return spread(values(table[setting][robot], of)).mean;
  };
  double worst_gain = 1e9, worst_share_of_all = 1e9, all_frames_worst = 0;
  std::string gains, shares;
  for (const auto& r : robots) {
    const double gain = mean("all", r, odometry_of) / mean(best, r, ate_of);
    const double of_all = mean("all", r, ate_of) / mean(best, r, ate_of);
    worst_gain = std::min(worst_gain, gain);
    all_frames_worst = std::max(all_frames_worst, mean("all", r, ate_of));
    worst_share_of_all = std::min(worst_share_of_all, of_all);
    gains += (gains.empty() ? "" : ", ") + r + " " + fmt(gain, 1) + "x";
    shares += (shares.empty() ? "" : ", ") + r + " " + fmt(100 * of_all, 0) + " %";
  }
  md << "\n## The thesis's claims on our system\n\n"
     << "- *With keyframes only, the trajectory is up to 3x better than odometry, using about 25 % of the image "
        "data*: **" << (worst_gain >= 3 ? "reproduced, and beaten" : "not reproduced") << "**. " << best
     << " is better than odometry by " << gains << ". The thesis measured 1.08x-1.67x.\n"
     << "- *The best keyframe run reaches about 85 % of the performance of all frames* (performance: all-frames "
        "ATE / keyframe ATE): **" << (worst_share_of_all >= 0.85 ? "reproduced" : "not reproduced") << "**: "
     << shares << ".";
  if (worst_share_of_all < 0.85) {
    md << " All frames localize every robot within " << fmt(all_frames_worst)
       << " mm here, so that a few millimetres more with keyframes are a large share.";
  }
  md << "\n";
  if (table.count("fixed") && table.count("tau0.6") && table.count("all") && !robots.empty()) {
    bool beats = true;
    double fixed_lo = 1e9, fixed_hi = 0, fixed_share = 0;
    for (const auto& r : robots) {
      beats = beats && mean("tau0.6", r, ate_of) < mean("fixed", r, ate_of);
      const double all = mean("all", r, ate_of);
      const double ratio = all > 0.0 ? mean("fixed", r, ate_of) / all : 0.0;
      fixed_lo = std::min(fixed_lo, ratio);
      fixed_hi = std::max(fixed_hi, ratio);
      fixed_share += mean("fixed", r, share_of) / static_cast<double>(robots.size());
    }
    md << "- *The gate beats a fixed rate at the same share* (issue 9's target), in ATE at tau 0.6's share: **"
       << (beats ? "yes" : "no") << "** (for every robot; the table below has the other settings too; on events, "
       << "see the keyframe event experiments).";
    // Why the 1.2x target is hard for any choice of frames: a filter whose
    // error comes from averaging white measurement noise loses about
    // sqrt(1 / share) when it updates on that share of the frames.
    md << " Evenly spaced keyframes at a " << fmt(100 * fixed_share, 0) << " % share are themselves "
       << fmt(fixed_lo, 2) << "-" << fmt(fixed_hi, 2) << "x the all-frames ATE";
    if (fixed_hi > 1.2) {
      md << "; with white measurement noise a filter that updates on that share of the frames would lose about "
         << fmt(std::sqrt(1.0 / std::max(fixed_share, 1e-9)), 1) << "x.\n";
    } else {
      // Measured (session 17): without the odometry's systematic error, and
      // with it learnt in the state, tau 0.6 is as good as all frames.
      md << ": once the odometry's systematic error is learnt, the frames between keyframes add little (the "
         << "next frames of a scene repeat its detections' errors, which do not average as white noise would), "
         << "so any sparse choice of frames does about as well.\n";
    }
  }
}

/// Event recall of the gate and of a fixed rate at its share (slat-keyframe
/// experiments: one frame in round(1 / share), the mean over its phases),
/// with the thesis's 2 s window and with 0.5 s.
void gate_against_fixed_rate_on_events(std::ostream& md, const nlohmann::json& results, const fs::path& file) {
  md << "The gate against a fixed rate at the same share (one frame in N, N = 1 / the gate's share rounded, the "
        "mean over the N phases of the fixed rate), event recall with the thesis's window (a keyframe up to 2 s "
        "after the event) and with 0.5 s (both also count the 10 frames before it), the mean delay from the event "
        "to its first keyframe (negative: before the truth's event, as the object comes into view) and "
        "precision:\n\n"
     << "| scenario | gate | share | N | recall, 2 s: gate / fixed | within 0.5 s: gate / fixed | delay (frames): "
        "gate / fixed | precision: gate / fixed |\n|---|---|---|---|---|---|---|---|\n";
  int prompt_better = 0, prompt_worse = 0, rows = 0;
  for (const auto& [scenario, s] : results.items()) {
    if (!s.contains("methods")) continue;
    for (const std::string setting : {"tau_0.6", "adaptive"}) {
      if (!s["methods"].contains(setting)) continue;
      const auto& m = s["methods"][setting];
      if (!m.contains("gate") || !m.contains("fixed_rate_at_same_share") || !m.contains("gate_within_0.5s")) continue;
      // A number of the record, none where it is missing or null; anything else is an error naming it.
      const auto number = [&](const char* part, const char* key) -> std::optional<double> {
        const auto& j = m[part];
        if (!j.contains(key) || j[key].is_null()) return std::nullopt;
        if (!j[key].is_number()) {
          throw std::runtime_error(file.string() + ": " + scenario + ".methods." + setting + "." + part + "." + key +
                                   ": not a number");
        }
        return j[key].get<double>();
      };
      const auto shown = [](std::optional<double> v, double scale, int digits, const char* unit) {
        return v ? fmt(scale * *v, digits) + unit : std::string("–");
      };
      const auto pct = [&](const char* part, const char* key) { return shown(number(part, key), 100, 0, " %"); };
      const auto gate_delay = number("gate", "detected").value_or(0) > 0 ? number("gate", "mean_delay_frames")
                                                                           : std::nullopt;
      const auto gate_prompt = number("gate_within_0.5s", "recall");
      const auto fixed_prompt = number("fixed_rate_at_same_share", "recall_within_0.5s");
      ++rows;
      if (gate_prompt && fixed_prompt) {
        prompt_better += *gate_prompt > *fixed_prompt + 0.005;
        prompt_worse += *gate_prompt + 0.005 < *fixed_prompt;
      }
      md << "| " << scenario << " | " << (setting == "adaptive" ? "adaptive tau_a" : "tau 0.6") << " | "
         << shown(number("gate", "keyframe_ratio"), 100, 1, " %") << " | "
         << shown(number("fixed_rate_at_same_share", "every"), 1, 0, "") << " | " << pct("gate", "recall") << " / "
         << pct("fixed_rate_at_same_share", "recall") << " | " << pct("gate_within_0.5s", "recall") << " / "
         << pct("fixed_rate_at_same_share", "recall_within_0.5s") << " | " << shown(gate_delay, 1, 1, "") << " / "
         << shown(number("fixed_rate_at_same_share", "mean_delay_frames"), 1, 1, "") << " | "
         << pct("gate", "precision") << " / " << pct("fixed_rate_at_same_share", "precision") << " |\n";
    }
  }
  if (rows == 0) {
    md << "\n(results.json has no fixed rate at the gate's share: rerun scripts/keyframe-experiments.)\n\n";
    return;
  }
  md << "\nWithin 0.5 s the gate detects more events than the fixed rate in " << prompt_better << " of " << rows
     << " cases and fewer in " << prompt_worse
     << ". With the thesis's 2 s window a fixed rate of one frame in 60 or more often cannot miss an event that "
        "is 2 s from the next, so that recall hardly separates the two; the shorter window and the delay do.\n\n";
}

void keyframe_section(std::ostream& md, const fs::path& results) {
  md << "## The keyframe event experiments (issue 5)\n\n";
  if (results.empty() || !fs::exists(results)) {
    md << "Not run in this suite (no results.json given).\n\n";
    return;
  }
  std::ifstream in(results);
  const auto r = nlohmann::json::parse(in);
  md << "Rerun by `scripts/keyframe-experiments` from the same suite; figures in `" << results.parent_path().string()
     << "/`. The gate at each tau:\n\n"
     << "| scenario | tau | keyframe ratio | event recall | precision |\n|---|---|---|---|---|\n";
  for (const auto& [scenario, s] : r.items()) {
    if (!s.contains("methods") || !s["methods"].contains("entropy")) continue;
    for (const auto& row : s["methods"]["entropy"]) {
      const auto setting = row.value("setting", std::string());
      if (setting != "tau=0.60" && setting != "tau=0.80") continue;
      const auto& score = row["score"];
      md << "| " << scenario << " | " << setting.substr(4) << " | " << fmt(100 * score.value("keyframe_ratio", 0.0), 1)
         << " % | " << fmt(100 * score.value("recall", 0.0), 0) << " % | " << fmt(100 * score.value("precision", 0.0), 0)
         << " % |\n";
    }
  }
  md << "\n";
  gate_against_fixed_rate_on_events(md, r, results);
}

double mean_of(Table& table, const std::string& setting, const std::string& robot, double (*of)(const RobotEval&)) {
  return spread(values(table[setting][robot], of)).mean;
}

/// The keyframe share of a setting, mean over robots and seeds.
double mean_share(Table& table, const std::set<std::string>& robots, const std::string& setting) {
  double s = 0;
  for (const auto& r : robots) s += mean_of(table, setting, r, share_of) / static_cast<double>(robots.size());
  return s;
}

/// The fixed-rate setting ("fixed", "fixed-N") whose share is nearest the
/// gate setting's; none without one.
std::optional<std::string> nearest_fixed_rate(Table& table, const std::set<std::string>& robots,
                                              const std::string& gate) {
  std::vector<std::string> fixed_rates;
  for (const auto& [setting, runs] : table) {
    if (is_fixed_rate(setting)) fixed_rates.push_back(setting);
  }
  if (fixed_rates.empty() || robots.empty()) return std::nullopt;
  const double share = mean_share(table, robots, gate);
  return *std::min_element(fixed_rates.begin(), fixed_rates.end(), [&](const auto& a, const auto& b) {
    return std::abs(mean_share(table, robots, a) - share) < std::abs(mean_share(table, robots, b) - share);
  });
}

/// Each gate setting against the fixed-rate run ("fixed", "fixed-N") whose
/// share is nearest its own, robot by robot, mean over seeds.
void gate_against_fixed_rates(std::ostream& md, Table& table, const std::set<std::string>& robots,
                              const std::vector<std::string>& gates, const std::string& heading) {
  const auto mean = [&](const std::string& setting, const std::string& robot, double (*of)(const RobotEval&)) {
    return mean_of(table, setting, robot, of);
  };
  const bool any_fixed_rate =
      std::any_of(table.begin(), table.end(), [](const auto& setting_runs) { return is_fixed_rate(setting_runs.first); });
  if (!any_fixed_rate || robots.empty()) return;
  md << "\n" << heading << "\n\nEach setting of the gate against the fixed-rate "
        "run whose share is nearest its own (every N-th frame, N = 1 / the gate's mean share, rounded), ATE RMSE "
        "in mm, mean over seeds:\n\n| setting | robot | gate ATE | fixed-rate ATE | gate share | fixed share |\n"
        "|---|---|---|---|---|---|\n";
  std::string verdicts;
  for (const auto& gate : gates) {
    if (!table.count(gate)) continue;
    const double share = mean_share(table, robots, gate);
    const auto fixed = *nearest_fixed_rate(table, robots, gate);
    int better = 0;
    for (const auto& r : robots) {
      const double g = mean(gate, r, ate_of), f = mean(fixed, r, ate_of);
      better += g < f ? 1 : 0;
      md << "| " << gate << " | " << r << " | " << fmt(g) << " | " << fmt(f) << " | "
         << fmt(100 * mean(gate, r, share_of), 1) << " % | " << fmt(100 * mean(fixed, r, share_of), 1) << " % |\n";
    }
    verdicts += (verdicts.empty() ? "" : "; ") + gate + " (" + fmt(100 * share, 1) + " %): better for " +
                std::to_string(better) + " of " + std::to_string(robots.size()) + " robots";
  }
  md << "\nThe gate's ATE below the fixed rate's: " << verdicts << ".\n";
}

/// evaluations[setting][robot] over seeds, and the robots, of a set of runs.
Table evaluate_runs(const std::vector<ReportRun>& runs, std::set<std::string>& robots) {
  Table table;
  for (const auto& run : runs) {
    std::cerr << "evaluating " << run.setting << " seed " << run.seed << " (" << run.folder.string() << ")\n";
    for (const auto& robot : slat::eval::run_robots(run.folder)) {
      table[run.setting][robot].push_back(slat::eval::evaluate_robot(run.folder, robot));
      robots.insert(robot);
    }
  }
  return table;
}

double rest_share_of(const RobotEval& r) { return r.at_rest.keyframe_share(); }
double rest_ate_of(const RobotEval& r) { return r.at_rest.position_mm.rmse; }
double moving_share_of(const RobotEval& r) { return r.moving.keyframe_share(); }
double moving_ate_of(const RobotEval& r) { return r.moving.position_mm.rmse; }
double rest_frames_of(const RobotEval& r) {
  const auto all = r.at_rest.frames + r.moving.frames;
  return all ? static_cast<double>(r.at_rest.frames) / static_cast<double>(all) : 0.0;
}
double burst_of(const RobotEval& r) {
  return r.keyframes ? static_cast<double>(r.keyframes_after_keyframe) / static_cast<double>(r.keyframes) : 0.0;
}
double nees_of(const RobotEval& r) { return r.nees_mean; }
/// "a / b / c": f of each robot, in the robots' order.
template <class F>
std::string per_robot_list(const std::set<std::string>& robots, F f) {
  std::string list;
  for (const auto& r : robots) list += (list.empty() ? "" : " / ") + f(r);
  return list;
}

/// A table's settings in the page's order: Table 5.2's, then "fixed-N" by N.
std::vector<std::string> in_page_order(const Table& table) {
  std::vector<std::string> order;
  for (const auto& [setting, label] : kSettings) {
    if (table.count(setting)) order.push_back(setting);
  }
  std::vector<std::string> fixed;
  for (const auto& [setting, runs] : table) {
    if (is_fixed_every(setting)) fixed.push_back(setting);
  }
  const auto every = [](const std::string& s) { return std::stoi(s.substr(kFixedEveryPrefix.size())); };
  std::sort(fixed.begin(), fixed.end(), [&](const auto& a, const auto& b) { return every(a) < every(b); });
  order.insert(order.end(), fixed.begin(), fixed.end());
  return order;
}

/// The stand-and-go runs (config/scenarios/stand-and-go.yaml): the gate and
/// fixed rates where the robots stand still between short walks.
void uneven_section(std::ostream& md, const std::vector<ReportRun>& runs) {
  if (runs.empty()) return;
  std::set<std::string> robots;
  auto table = evaluate_runs(runs, robots);
  const auto mean = [&](const std::string& setting, const std::string& robot, double (*of)(const RobotEval&)) {
    return mean_of(table, setting, robot, of);
  };
  const auto per_robot = [&](const std::string& setting, double (*of)(const RobotEval&), double scale, int digits) {
    return per_robot_list(robots, [&](const std::string& r) { return fmt(scale * mean(setting, r, of), digits); });
  };
  const auto order = in_page_order(table);
  md << "\n## Uneven information: robots that stop and go\n\nLockstep runs of `config/scenarios/stand-and-go.yaml`: "
        "the three robots walk short legs and stand still between them, 5-7 s each time, heads scanning; they steer "
        "by dead reckoning, so every setting walks the same paths. The robots stand still in "
     << per_robot(order.front(), rest_frames_of, 100, 0)
     << " % of the frames (robots " << per_robot_list(robots, [](const std::string& r) { return r; })
     << "), and a fixed rate spends the same part of its frames there. At rest and moving are the frames in which "
        "the robot's truth stood still or not (slat-eval run, without alignment); ATE RMSE in mm and keyframe share, "
        "mean over seeds:\n\n"
     << "| setting | robot | ATE | share | at rest: ATE | share | moving: ATE | share | keyframes right after "
        "another | own-pose NEES mean |\n|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& setting : order) {
    for (const auto& r : robots) {
      md << "| " << setting << " | " << r << " | " << fmt(mean(setting, r, ate_of)) << " | "
         << fmt(100 * mean(setting, r, share_of), 1) << " % | " << fmt(mean(setting, r, rest_ate_of)) << " | "
         << fmt(100 * mean(setting, r, rest_share_of), 1) << " % | " << fmt(mean(setting, r, moving_ate_of)) << " | "
         << fmt(100 * mean(setting, r, moving_share_of), 1) << " % | " << fmt(100 * mean(setting, r, burst_of), 0)
         << " % | " << fmt(mean(setting, r, nees_of), 2) << " |\n";
    }
  }
  gate_against_fixed_rates(md, table, robots, {"tau0.6", "tau0.6gap"},
                           "### Stop and go: the gate against a fixed rate at the same share");
  // Where the difference comes from, with this suite's numbers.
  const auto all_robots = [&](const std::string& a, const std::string& b, double (*of)(const RobotEval&)) {
    return std::all_of(robots.begin(), robots.end(), [&](const auto& r) { return mean(a, r, of) > mean(b, r, of); });
  };
  if (!table.count("tau0.6")) return;
  const auto fixed = nearest_fixed_rate(table, robots, "tau0.6");
  if (!fixed) return;
  md << "\nAt rest tau 0.6 takes " << per_robot("tau0.6", rest_share_of, 100, 1)
     << " % of the frames (only what moves in view makes a keyframe there), " << *fixed << " "
     << per_robot(*fixed, rest_share_of, 100, 1) << " %; the error at rest is " << per_robot("tau0.6", rest_ate_of, 1, 0)
     << " mm against " << per_robot(*fixed, rest_ate_of, 1, 0) << " mm.";
  if (all_robots("tau0.6", *fixed, rest_ate_of)) {
    md << " A standing robot's camera does not sway, so its frames at rest are the best measured of the run: the "
          "fixed rate corrects there what the walk left, the gate hardly looks.";
  }
  md << " Of tau 0.6's keyframes " << per_robot("tau0.6", burst_of, 100, 0)
     << " % come right after another (frames whose camera error, while walking, is nearly the same), and its "
        "own-pose NEES mean is "
     << per_robot("tau0.6", nees_of, 1, 2) << " against " << per_robot(*fixed, nees_of, 1, 2) << " for " << *fixed;
  md << (all_robots("tau0.6", *fixed, nees_of) ? ", higher for every robot: the filter is surer of itself with them."
                                                : ".");
  if (const auto gap_fixed = table.count("tau0.6gap") ? nearest_fixed_rate(table, robots, "tau0.6gap") : std::nullopt) {
    md << " At least 6 frames apart (tau0.6gap): " << per_robot("tau0.6gap", burst_of, 100, 0)
       << " % right after another, NEES " << per_robot("tau0.6gap", nees_of, 1, 2) << ", ATE "
       << per_robot("tau0.6gap", ate_of, 1, 0) << " mm against " << per_robot(*gap_fixed, ate_of, 1, 0) << " mm for "
       << *gap_fixed << ".";
  }
  md << "\n";
}

}  // namespace

ReportRun parse_report_run(const std::string& text) {
  const auto eq = text.find('=');
  const auto slash = text.find('/');
  if (eq == std::string::npos || slash == std::string::npos || slash > eq) {
    throw std::invalid_argument("--run " + text + ": expected SETTING/SEED=FOLDER");
  }
  ReportRun r{text.substr(0, slash), text.substr(slash + 1, eq - slash - 1), text.substr(eq + 1)};
  if (!is_fixed_every(r.setting) &&
      std::none_of(kSettings.begin(), kSettings.end(), [&](const auto& s) { return s.first == r.setting; })) {
    throw std::invalid_argument("--run " + text + ": unknown setting " + r.setting);
  }
  return r;
}

void write_report(const std::vector<ReportRun>& runs, const std::vector<ReportRun>& uneven_runs, const fs::path& page,
                  const fs::path& keyframe_results, const fs::path& config_dir) {
  std::set<std::string> robots;
  auto table = evaluate_runs(runs, robots);
  // The trade-off's points in the order of the runs (the figure's series are coloured in that order).
  std::vector<TradeOffPoint> points;
  std::set<std::string> pointed;
  for (const auto& run : runs) {
    if (!pointed.insert(run.setting).second) continue;
    for (const auto& [robot, evals] : table[run.setting]) {
      for (const auto& e : evals) points.push_back({run.setting, e.keyframe_share, e.estimate.position_mm.rmse});
    }
  }
  const auto figures = page.parent_path() / page.stem();
  fs::create_directories(figures);
  const auto field = core::FieldModel::load(config_dir);
  std::vector<std::pair<std::string, std::string>> figure_files;  // caption, file
  // One trajectory figure per robot for all frames and tau 0.6: their first seed.
  for (const std::string setting : {"all", "tau0.6"}) {
    const auto first = std::find_if(runs.begin(), runs.end(), [&](const ReportRun& r) { return r.setting == setting; });
    if (first == runs.end()) continue;
    for (const auto& robot : robots) {
      if (table[setting][robot].empty()) continue;
      const auto caption = setting + ", seed " + first->seed + ", robot " + robot;
      figure_files.emplace_back(caption + ": trajectories",
                                trajectory_plot(first->folder, robot, field, figures, table[setting][robot].front()));
      if (setting == "tau0.6") figure_files.emplace_back(caption + ": entropy", entropy_plot(first->folder, robot, figures));
    }
  }

  std::ofstream md(page);
  if (!md) throw std::runtime_error("cannot write " + page.string());
  md << "# Results: keyframes against all frames (thesis Table 5.2, Figures 5.10-5.15)\n\n"
     << "Written by `make experiments` (`scripts/experiments`, `slat-eval report`) from lockstep runs of "
        "`config/scenarios/three-robot-localization.yaml`: three robots of one team walk their loops, every "
        "process of each robot runs, and localization (MR-SLAT) estimates each own pose from that robot's "
        "keyframes and its teammates' messages. The walkers steer by dead reckoning, so every setting walks the "
        "same paths and only the estimate differs. ATE is the RMSE of the own position against the sim's truth, "
        "without alignment (the field frame is absolute); each cell is the mean over seeds (min–max).\n\n";

  md << "## Table 5.2: ATE RMSE (mm) and keyframe share per robot\n\n| setting |";
  for (const auto& r : robots) md << " robot " << r << " ATE | share |";
  md << "\n|---|";
  for (std::size_t i = 0; i < robots.size(); ++i) md << "---|---|";
  md << "\n| odometry only |";
  for (const auto& r : robots) md << " " << fmt_spread(spread(values(table["all"][r], odometry_of))) << " | – |";
  md << "\n";
  for (const auto& [setting, label] : kSettings) {
    if (!table.count(setting)) continue;
    md << "| " << label << " |";
    for (const auto& r : robots) {
      md << " " << fmt_spread(spread(values(table[setting][r], ate_of))) << " | "
         << fmt_spread(spread(values(table[setting][r], share_of)), 1, 100.0) << " % |";
    }
    md << "\n";
  }
  md << "\nHeading RMSE (degrees) of the estimate:\n\n| setting |";
  for (const auto& r : robots) md << " robot " << r << " |";
  md << "\n|---|";
  for (std::size_t i = 0; i < robots.size(); ++i) md << "---|";
  md << "\n";
  for (const auto& [setting, label] : kSettings) {
    if (!table.count(setting)) continue;
    md << "| " << label << " |";
    for (const auto& r : robots) md << " " << fmt_spread(spread(values(table[setting][r], heading_of)), 2) << " |";
    md << "\n";
  }

  // The targets of issue 9, setting by setting.
  md << "\n## Against the targets\n\n"
     << "Target: at a keyframe share of at most 25 %, ATE at least 3x better than odometry for every robot and "
        "within 1.2x of all frames. Thesis (Table 5.2): 1.57x and 1.67x better than odometry for two robots; the "
        "third, at 1.08x, was worse.\n\n"
     << "| setting | robot | share | odometry / estimate | estimate / all frames | verdict |\n|---|---|---|---|---|---|\n";
  const TradeOffPoint* best = nullptr;
  std::vector<TradeOffPoint> means;
  for (const auto& [setting, label] : kSettings) {
    if (setting == "all" || !table.count(setting)) continue;
    double worst_ate = 0, share_sum = 0;
    for (const auto& r : robots) {
      const double share = spread(values(table[setting][r], share_of)).mean;
      const double ate = spread(values(table[setting][r], ate_of)).mean;
      const double odometry = spread(values(table["all"][r], odometry_of)).mean;
      const double all = spread(values(table["all"][r], ate_of)).mean;
      const bool met = share <= kShareTarget && odometry >= 3 * ate && ate <= 1.2 * all;
      md << "| " << setting << " | " << r << " | " << fmt(100 * share, 1) << " % | " << fmt(odometry / ate, 2)
         << "x | " << fmt(all > 0 ? ate / all : 0, 2) << "x | " << (met ? "met" : "not met") << " |\n";
      worst_ate = std::max(worst_ate, ate);
      share_sum += share;
    }
    means.push_back({setting, share_sum / static_cast<double>(robots.size()), worst_ate});
  }
  // The best trade-off: the least worst-robot ATE among the gate's settings within the share
  // target (the fixed rate is the baseline it is measured against, not one of them).
  for (const auto& m : means) {
    if (m.keyframe_share <= kShareTarget && m.series != "alone" && m.series != "fixed" && (!best || m.ate_mm < best->ate_mm)) {
      best = &m;
    }
  }
  if (best) {
    md << "\nBest trade-off within a 25 % share: **" << best->series << "** (mean share "
       << fmt(100 * best->keyframe_share, 1) << " %, worst robot ATE " << fmt(best->ate_mm) << " mm).\n";
  } else {
    md << "\nNo gate setting stays within a 25 % keyframe share on this scenario.\n";
  }
  trade_off_plot(points, figures / "ate_vs_keyframe_share.png", best);
  if (best) thesis_claims(md, table, robots, best->series);

  gate_against_fixed_rates(md, table, robots, kGateSettings, "## The gate against a fixed rate at the same share");
  uneven_section(md, uneven_runs);

  md << "\n## What the gate saves\n\nPerception's CPU time per second of sim time (all stages, on this host, in the build that ran "
        "the suite, lockstep), team messages per robot and minute (one per keyframe) and the bytes of their payload on "
        "the wire as slat-net counted them (\"–\" without slat-net), mean over robots and seeds:\n\n"
     << "| setting | perception ms/s | messages per minute | bytes per minute |\n|---|---|---|---|\n";
  for (const auto& [setting, label] : kSettings) {
    if (!table.count(setting)) continue;
    std::vector<double> ms, messages, bytes;
    for (const auto& r : robots) {
      for (const auto& e : table[setting][r]) {
        ms.push_back(e.perception_ms_per_s);
        messages.push_back(e.keyframes_per_minute);
        if (e.team_bytes_per_minute) bytes.push_back(*e.team_bytes_per_minute);
      }
    }
    md << "| " << label << " | " << fmt(spread(ms).mean, 1) << " | " << fmt(spread(messages).mean) << " | "
       << (bytes.empty() ? std::string("–") : fmt(spread(bytes).mean)) << " |\n";
  }

  md << "\n## Teammates, tracks, the ball and consistency (tau = 0.6, first seed)\n\n| robot | teammates RMSE | "
        "tracks RMSE (matched) | track samples without a robot within 1 m | ball RMSE (seen < 1 s) | own-pose NEES "
        "mean | NEES below the 99 % bound | NEES within the two-sided 99 % bounds |\n|---|---|---|---|---|---|---|---|\n";
  for (const auto& r : robots) {
    if (!table.count("tau0.6") || table["tau0.6"][r].empty()) break;
    const auto& e = table["tau0.6"][r].front();
    md << "| " << r << " | " << fmt(e.teammates_mm.rmse) << " mm | " << fmt(e.tracks_mm.rmse) << " mm | "
       << e.tracks_unmatched << " | " << fmt(e.ball_mm.rmse) << " mm | " << fmt(e.nees_mean, 2) << " | "
       << fmt(100 * e.nees_within_99, 1) << " % | " << fmt(100 * e.nees_within_bounds, 1) << " % |\n";
  }
  md << "\n";
  keyframe_section(md, keyframe_results);
  md << "## Figures\n\n![ATE against keyframe share](" << page.stem().string() << "/ate_vs_keyframe_share.png)\n\n";
  for (const auto& [caption, file] : figure_files) {
    md << "![" << caption << "](" << page.stem().string() << "/" << fs::path(file).filename().string() << ")\n\n";
  }
}

}  // namespace slat::tools::eval
