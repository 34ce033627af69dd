// slat-inspect hz BOARD/ENTRY: the rate at which new versions appear.
//
// Like ros2 topic hz, over a window of the last --window samples, reported
// every --period seconds. It uses the writer's commit times (written_ns), not
// the time this process saw a version, so a slow terminal does not skew it;
// versions it missed still count (rate = versions / time between samples).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <deque>
#include <iostream>

#include "commands.hpp"
#include "target.hpp"

namespace slat::inspect {

namespace {

struct Stamp {
  std::uint64_t version;
  core::Nanoseconds written_ns;
};

struct Stats {
  double rate_hz = 0;
  double min_s = 0;
  double max_s = 0;
  double std_dev_s = 0;
};

// Seconds per version between consecutive samples.
std::vector<double> intervals(const std::deque<Stamp>& window) {
  std::vector<double> out;
  for (std::size_t i = 1; i < window.size(); ++i) {
    const auto versions = static_cast<double>(window[i].version - window[i - 1].version);
    out.push_back(core::to_seconds(window[i].written_ns - window[i - 1].written_ns) / versions);
  }
  return out;
}

std::optional<Stats> statistics(const std::deque<Stamp>& window) {
  if (window.size() < 2) return std::nullopt;
  const double span = core::to_seconds(window.back().written_ns - window.front().written_ns);
  if (span <= 0) return std::nullopt;
  const auto dts = intervals(window);
  Stats s;
  s.rate_hz = static_cast<double>(window.back().version - window.front().version) / span;
  s.min_s = *std::min_element(dts.begin(), dts.end());
  s.max_s = *std::max_element(dts.begin(), dts.end());
  double mean = 0;
  for (double dt : dts) mean += dt;
  mean /= static_cast<double>(dts.size());
  double var = 0;
  for (double dt : dts) var += (dt - mean) * (dt - mean);
  s.std_dev_s = std::sqrt(var / static_cast<double>(dts.size()));
  return s;
}

void report_json(const std::string& board, const std::string& entry,
                 const std::deque<Stamp>& window) {
  const auto s = statistics(window);
  Json j{{"board", board}, {"entry", entry}};
  const auto or_null = [&](double v) { return s ? Json(v) : Json(nullptr); };
  j["rate_hz"] = or_null(s ? s->rate_hz : 0);
  j["min_s"] = or_null(s ? s->min_s : 0);
  j["max_s"] = or_null(s ? s->max_s : 0);
  j["std_dev_s"] = or_null(s ? s->std_dev_s : 0);
  j["window"] = window.size();
  std::cout << j.dump() << '\n';
}

void report_text(const std::string& name, const std::deque<Stamp>& window) {
  const auto s = statistics(window);
  if (!s) {
    std::cout << "no new versions of " << name << " yet\n";
    return;
  }
  char line[160];
  std::snprintf(line, sizeof line, "average rate: %.3f\n\tmin: %.3fs max: %.3fs std dev: %.5fs window: %zu\n",
                s->rate_hz, s->min_s, s->max_s, s->std_dev_s, window.size());
  std::cout << line;
}

class Hz {
 public:
  Hz(const CommonOptions& common, const HzOptions& options)
      : common_(common),
        options_(options),
        target_(parse_target(options.target, common.ns, EntryPart::required)),
        reader_(open_board(target_.board)),
        entry_(find_entry(reader_, target_.entry).name),
        slots_(reader_.raw_slots(entry_)),
        last_(slots_.latest_version()) {
    if (!target_.path.empty()) throw UsageError("hz measures an entry, not a field: drop ." + target_.field);
    if (options.window < 2) throw UsageError("--window needs at least 2 samples");
    if (options.period_s <= 0) throw UsageError("--period must be positive");
  }

  int run() {
    const core::Nanoseconds start = core::monotonic_ns();
    const core::Nanoseconds period = core::from_seconds(options_.period_s);
    core::Nanoseconds next_report = start + period;
    while (!stop_requested() && !finished(start)) {
      if (slots_.wait_newer(last_, std::min(kWaitSlice, next_report - core::monotonic_ns()))) {
        take_sample();
      }
      if (core::monotonic_ns() >= next_report) {
        report();
        next_report += period;
      }
    }
    if (unreported_ || reports_ == 0) report();
    return 0;
  }

 private:
  bool finished(core::Nanoseconds start) const {
    return options_.duration_s &&
           core::monotonic_ns() - start >= core::from_seconds(*options_.duration_s);
  }

  void take_sample() {
    const auto view = slots_.view_latest();
    if (!view || !view->valid() || view->info.version <= last_) return;
    last_ = view->info.version;
    window_.push_back({view->info.version, view->info.written_ns});
    unreported_ = true;
    while (window_.size() > options_.window) window_.pop_front();
  }

  void report() {
    unreported_ = false;
    ++reports_;
    const std::string board = reader_.name().segment();
    if (common_.json) {
      report_json(board, entry_, window_);
    } else {
      report_text(board + "/" + entry_, window_);
    }
    std::cout.flush();
  }

  const CommonOptions& common_;
  const HzOptions& options_;
  Target target_;
  shm::BoardReader reader_;
  std::string entry_;
  shm::EntrySlots slots_;
  std::uint64_t last_;
  std::deque<Stamp> window_;
  bool unreported_ = false;
  std::size_t reports_ = 0;
};

}  // namespace

int run_hz(const CommonOptions& common, const HzOptions& options) {
  install_stop_handlers();
  Hz hz(common, options);
  return hz.run();
}

}  // namespace slat::inspect
