#include "experiments.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>

#include "plot.hpp"
#include "run_log.hpp"

namespace slat::tools::keyframe {
namespace {

using nlohmann::json;
using perception::keyframe::GateMethod;
using perception::keyframe::GateParams;

const std::vector<double> kPredictedRanges{300, 600, 900, 1200, 1500, 1800};
const std::vector<double> kTaus{0.5, 0.6, 0.7, 0.8, 0.9};
bool is_moving_scenario(const std::string& name) { return name.rfind("fig51", 0) == 0; }

std::vector<std::string> event_types(const std::string& name) {
  if (is_moving_scenario(name)) return kMovingObjectEvents;
  return kStationaryObjectEvents;
}

std::vector<bool> decisions(const std::vector<perception::keyframe::GateScore>& scores) {
  std::vector<bool> k;
  k.reserve(scores.size());
  for (const auto& s : scores) k.push_back(s.keyframe);
  return k;
}

json to_json(const EventScore& s) {
  return {{"frames", s.frames}, {"keyframes", s.keyframes}, {"keyframe_ratio", s.keyframe_ratio},
          {"events", s.events}, {"detected", s.detected},   {"recall", s.recall},
          {"precision", s.precision},  {"mean_delay_frames", s.mean_delay_frames}};
}

/// Recall of a method's sweep at a keyframe ratio, linearly between the two
/// settings around it (the nearest end outside the swept range).
double recall_at_ratio(std::vector<std::pair<double, double>> ratio_recall, double ratio) {
  std::sort(ratio_recall.begin(), ratio_recall.end());
  if (ratio <= ratio_recall.front().first) return ratio_recall.front().second;
  for (std::size_t i = 1; i < ratio_recall.size(); ++i) {
    const auto& [r0, v0] = ratio_recall[i - 1];
    const auto& [r1, v1] = ratio_recall[i];
    if (ratio <= r1) return r1 == r0 ? std::max(v0, v1) : v0 + (v1 - v0) * (ratio - r0) / (r1 - r0);
  }
  return ratio_recall.back().second;
}

/// The fixed rate nearest a share (one frame in round(1 / share), at most
/// one in all the frames), averaged over its phases, with the thesis's
/// window and with 0.5 s.
json fixed_rate_at_share(const std::vector<RecordedFrame>& frames, const std::vector<Event>& events, double share) {
  const double most = static_cast<double>(frames.size());
  const int every = static_cast<int>(std::clamp(std::round(1.0 / std::max(share, 1.0 / most)), 1.0, most));
  const auto thesis = fixed_rate_over_phases(frames, events, every, kEventWindowFrames, kEventLeadFrames);
  const auto prompt = fixed_rate_over_phases(frames, events, every, kPromptWindowFrames, kEventLeadFrames);
  return {{"every", every},
          {"keyframe_ratio", thesis.keyframe_ratio},
          {"recall", thesis.recall},
          {"precision", thesis.precision},
          {"mean_delay_frames", thesis.detected_in_a_phase ? json(thesis.mean_delay_frames) : json(nullptr)},
          {"recall_within_0.5s", prompt.recall}};
}

struct Setting {
  std::string label;
  GateParams params;
};

std::vector<std::pair<std::string, std::vector<Setting>>> method_sweeps(const GateParams& base) {
  std::vector<Setting> gate, histogram, orb, fixed;
  for (const double tau : {0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 0.95}) {
    auto p = base;
    p.method = GateMethod::entropy;
    p.entropy.threshold.adaptive = false;
    p.entropy.threshold.tau = tau;
    gate.push_back({"tau=" + std::to_string(tau).substr(0, 4), p});
  }
  for (const double bits : {0.002, 0.005, 0.01, 0.02, 0.04, 0.08, 0.16}) {
    auto p = base;
    p.method = GateMethod::histogram;
    p.histogram.threshold_bits = bits;
    histogram.push_back({"bits=" + std::to_string(bits).substr(0, 5), p});
  }
  for (const double share : {0.2, 0.4, 0.6, 0.75, 0.9}) {
    auto p = base;
    p.method = GateMethod::orb;
    p.orb.min_tracked_share = share;
    orb.push_back({"share=" + std::to_string(share).substr(0, 4), p});
  }
  for (const int n : {1, 2, 3, 4, 6, 8, 12, 20, 30}) {
    auto p = base;
    p.method = GateMethod::fixed_rate;
    p.fixed_rate.every = n;
    fixed.push_back({"n=" + std::to_string(n), p});
  }
  return {{"entropy", gate}, {"histogram", histogram}, {"orb", orb}, {"fixed_rate", fixed}};
}

void progress(const std::string& what) { std::cerr << "  " << what << "\n" << std::flush; }

/// Figures 5.2/5.3 (timeline) and 5.4 (counts) for one run.
json pr_tau_sweep(const ExperimentRun& run, const std::vector<RecordedFrame>& frames, const std::vector<Event>& events,
                  const GateParams& base, const std::filesystem::path& out) {
  const double t0 = frames.front().t_s, t1 = frames.back().t_s;
  Chart timeline(run.name + ": keyframes per predicted range (rows) and tau (colours)", "time (s)", "PR (mm)", t0, t1,
                 -0.5, static_cast<double>(kPredictedRanges.size()) - 0.5, {1300, 560});
  Chart counts(run.name + ": keyframes selected", "predicted range PR (mm)", "keyframes", 300, 1800, 0,
               static_cast<double>(frames.size()) * 0.6);
  for (const auto& e : events) timeline.vline(e.t_s, {200, 200, 255}, 2);
  json result = json::array();
  std::vector<std::pair<double, std::string>> rows;
  for (std::size_t ti = 0; ti < kTaus.size(); ++ti) {
    std::vector<double> pr_axis, count_axis;
    for (std::size_t pi = 0; pi < kPredictedRanges.size(); ++pi) {
      auto p = base;
      p.method = GateMethod::entropy;
      p.entropy.threshold.adaptive = false;
      p.entropy.threshold.tau = kTaus[ti];
      p.entropy.moving.predicted_range_mm = kPredictedRanges[pi];
      const auto k = decisions(replay(frames, p, {}));
      std::vector<double> x, y;
      const double row = static_cast<double>(pi) + (static_cast<double>(ti) - 2.0) * 0.15;
      for (std::size_t i = 0; i < k.size(); ++i) {
        if (!k[i]) continue;
        x.push_back(frames[i].t_s);
        y.push_back(row);
      }
      timeline.dots(x, y, Chart::palette(ti), 2);
      const auto count = static_cast<double>(std::count(k.begin(), k.end(), true));
      pr_axis.push_back(kPredictedRanges[pi]);
      count_axis.push_back(count);
      result.push_back({{"tau", kTaus[ti]}, {"pr_mm", kPredictedRanges[pi]}, {"keyframes", count},
                        {"frames", frames.size()}, {"score", to_json(score_events(frames, k, events, kEventWindowFrames, kEventLeadFrames))}});
    }
    counts.line(pr_axis, count_axis, Chart::palette(ti));
    counts.dots(pr_axis, count_axis, Chart::palette(ti), 4);
    const std::string label = "tau " + std::to_string(kTaus[ti]).substr(0, 3);
    timeline.legend(label, Chart::palette(ti));
    counts.legend(label, Chart::palette(ti));
  }
  for (std::size_t pi = 0; pi < kPredictedRanges.size(); ++pi) {
    rows.emplace_back(static_cast<double>(pi), std::to_string(static_cast<int>(kPredictedRanges[pi])));
  }
  timeline.y_tick_labels(rows);
  timeline.legend("event (truth)", {200, 200, 255});
  timeline.save((out / (run.name + "-timeline.png")).string());
  counts.save((out / (run.name + "-counts.png")).string());
  return result;
}

/// Figures 5.6b/5.8b: e_t and its terms over time, keyframes marked.
void entropy_plot(const ExperimentRun& run, const std::vector<RecordedFrame>& frames, const std::vector<Event>& events,
                  const GateParams& base, double tau, const std::filesystem::path& out) {
  auto p = base;
  p.method = GateMethod::entropy;
  p.entropy.threshold.adaptive = false;
  p.entropy.threshold.tau = tau;
  const auto scores = replay(frames, p, {});
  std::vector<double> t, e, mo, so, kt, ky;
  for (std::size_t i = 0; i < scores.size(); ++i) {
    t.push_back(frames[i].t_s);
    e.push_back(scores[i].utility);
    mo.push_back(scores[i].h_mo);
    so.push_back(scores[i].h_so);
    if (scores[i].keyframe) {
      kt.push_back(frames[i].t_s);
      ky.push_back(-0.04);
    }
  }
  Chart chart(run.name + ": entropy over time, tau " + std::to_string(tau).substr(0, 3) + ", PR " +
                  std::to_string(static_cast<int>(p.entropy.moving.predicted_range_mm)) + " mm",
              "time (s)", "entropy", t.front(), t.back(), -0.08, 1.05, {1300, 520});
  for (const auto& ev : events) chart.vline(ev.t_s, {200, 200, 255}, 2);
  chart.line(t, mo, {180, 180, 180}, 1);
  chart.line(t, so, {150, 210, 150}, 1);
  chart.line(t, e, Chart::palette(0), 2);
  chart.hline(tau, {60, 60, 220}, 1);
  chart.dots(kt, ky, {0, 0, 0}, 2);
  chart.legend("e_t", Chart::palette(0));
  chart.legend("H_MO", {180, 180, 180});
  chart.legend("H_SO", {150, 210, 150});
  chart.legend("tau", {60, 60, 220});
  chart.legend("keyframe", {0, 0, 0});
  chart.legend("event (truth)", {200, 200, 255});
  chart.save((out / (run.name + "-entropy.png")).string());
}

/// Figures 5.5/5.7 and the baselines: recall against keyframe ratio.
json method_comparison(const ExperimentRun& run, const std::vector<RecordedFrame>& frames,
                       const std::vector<Event>& events, const std::map<std::uint64_t, cv::Mat>& images,
                       const GateParams& base, const std::filesystem::path& out) {
  json result;
  Chart chart(run.name + ": event recall against keyframe ratio", "keyframe ratio", "event recall", 0, 1, 0, 1.02);
  std::map<std::string, std::vector<std::pair<double, double>>> curves;
  std::size_t colour = 0;
  for (const auto& [method, settings] : method_sweeps(base)) {
    const bool needs_images = method == "histogram" || method == "orb";
    if (needs_images && images.size() < frames.size()) {
      result[method] = "not run: the run has no recorded frames (slat-team --record-frames)";
      ++colour;
      continue;
    }
    std::vector<double> x, y;
    for (const auto& setting : settings) {
      progress(run.name + ": " + method + " " + setting.label);
      const auto s = score_events(frames, decisions(replay(frames, setting.params, images)), events, kEventWindowFrames, kEventLeadFrames);
      result[method].push_back({{"setting", setting.label}, {"score", to_json(s)}});
      x.push_back(s.keyframe_ratio);
      y.push_back(s.recall);
      curves[method].emplace_back(s.keyframe_ratio, s.recall);
    }
    std::vector<std::size_t> order(x.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return x[a] < x[b]; });
    std::vector<double> xs, ys;
    for (const auto i : order) {
      xs.push_back(x[i]);
      ys.push_back(y[i]);
    }
    chart.line(xs, ys, Chart::palette(colour));
    chart.dots(xs, ys, Chart::palette(colour), 4);
    chart.legend(method, Chart::palette(colour));
    ++colour;
  }
  // The gate at tau = 0.6 (and adaptive), the baselines at the same ratio.
  for (const bool adaptive : {false, true}) {
    auto p = base;
    p.method = GateMethod::entropy;
    p.entropy.threshold.adaptive = adaptive;
    p.entropy.threshold.tau = 0.6;
    const auto k = decisions(replay(frames, p, {}));
    const auto s = score_events(frames, k, events, kEventWindowFrames, kEventLeadFrames);
    json matched{{"gate", to_json(s)},
                 {"gate_within_0.5s", to_json(score_events(frames, k, events, kPromptWindowFrames, kEventLeadFrames))},
                 {"fixed_rate_at_same_share", fixed_rate_at_share(frames, events, s.keyframe_ratio)}};
    for (const auto& [method, curve] : curves) {
      if (method != "entropy" && method != "fixed_rate") {
        matched[method + "_recall_at_same_ratio"] = recall_at_ratio(curve, s.keyframe_ratio);
      }
    }
    result[adaptive ? "adaptive" : "tau_0.6"] = matched;
    if (!adaptive) chart.vline(s.keyframe_ratio, {60, 60, 220}, 1);
  }
  chart.legend("gate at tau 0.6", {60, 60, 220});
  chart.save((out / (run.name + "-recall.png")).string());
  return result;
}

}  // namespace

json run_experiments(const std::vector<ExperimentRun>& runs, const GateParams& base, const std::filesystem::path& out) {
  std::filesystem::create_directories(out);
  json results;
  for (const auto& run : runs) {
    std::cerr << run.name << " (" << run.folder.string() << ")\n";
    const auto frames = read_gate_log(run.folder, run.robot);
    if (frames.size() < 2) throw std::runtime_error(run.folder.string() + ": fewer than 2 scored frames");
    const auto events = read_events(run.folder, run.robot, event_types(run.name));
    progress(std::to_string(frames.size()) + " frames, " + std::to_string(events.size()) + " events; loading frames");
    const auto images = read_frames(run.folder, run.robot, frames);
    json r{{"frames", frames.size()}, {"events", events.size()}, {"images", images.size()}};
    if (is_moving_scenario(run.name)) {
      progress("PR x tau sweep");
      r["pr_tau"] = pr_tau_sweep(run, frames, events, base, out);
    }
    entropy_plot(run, frames, events, base, 0.6, out);
    r["methods"] = method_comparison(run, frames, events, images, base, out);
    results[run.name] = r;
  }
  return results;
}

}  // namespace slat::tools::keyframe
