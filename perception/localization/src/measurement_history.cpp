#include "slat/perception/localization/measurement_history.hpp"

#include <algorithm>
#include <cstddef>
#include <utility>

namespace slat::perception::localization {

void MeasurementHistory::append(Event e, std::vector<Hypothesis>& hypotheses, core::Nanoseconds now,
                                const Apply& apply) {
  take_snapshot_if_due(e.key, hypotheses);
  apply(e);
  log_.push_back(std::move(e));
  forget_old(now);
}

bool MeasurementHistory::is_late(const EventKey& key) const { return !log_.empty() && key < log_.back().key; }

bool MeasurementHistory::too_old(const EventKey& key, core::Nanoseconds now) const {
  return key.stamp < now - core::from_seconds(params_.duration_s) ||
         (is_late(key) && (snapshots_.empty() || key < snapshots_.front().before));
}

void MeasurementHistory::insert_late(Event e, std::vector<Hypothesis>& hypotheses, const Apply& apply) {
  const EventKey key = e.key;
  split_odometry_at(key.stamp);
  const auto pos = std::upper_bound(log_.begin(), log_.end(), key,
                                    [](const EventKey& k, const Event& ev) { return k < ev.key; });
  log_.insert(pos, std::move(e));
  replay_from(key, hypotheses, apply);
}

void MeasurementHistory::clear() {
  log_.clear();
  snapshots_.clear();
}

void MeasurementHistory::take_snapshot_if_due(const EventKey& next, const std::vector<Hypothesis>& hypotheses) {
  if (snapshots_.empty() ||
      next.stamp - snapshots_.back().before.stamp >= core::from_seconds(params_.snapshot_period_s)) {
    snapshots_.push_back({next, hypotheses});
  }
}

void MeasurementHistory::forget_old(core::Nanoseconds now) {
  const core::Nanoseconds horizon = now - core::from_seconds(params_.duration_s);
  while (snapshots_.size() >= 2 && snapshots_[1].before.stamp <= horizon) snapshots_.pop_front();
  while (!log_.empty() && !snapshots_.empty() && log_.front().key < snapshots_.front().before) log_.pop_front();
}

void MeasurementHistory::split_odometry_at(core::Nanoseconds stamp) {
  for (std::size_t i = 0; i < log_.size(); ++i) {
    auto* odo = std::get_if<OdometryEvent>(&log_[i].payload);
    if (!odo || !(odo->from < stamp && stamp < log_[i].key.stamp)) continue;
    const double s = static_cast<double>(stamp - odo->from) / static_cast<double>(log_[i].key.stamp - odo->from);
    const core::OdometryDelta first = core::interpolate(core::OdometryDelta(), odo->delta, s);
    const core::OdometryDelta rest = first.inverse() * odo->delta;
    Event head{{stamp, 0, log_[i].key.order}, OdometryEvent{odo->from, first}};
    odo->from = stamp;
    odo->delta = rest;
    log_.insert(log_.begin() + static_cast<std::ptrdiff_t>(i), std::move(head));
    return;
  }
}

void MeasurementHistory::replay_from(const EventKey& key, std::vector<Hypothesis>& hypotheses, const Apply& apply) {
  std::size_t s = 0;
  while (s + 1 < snapshots_.size() && snapshots_[s + 1].before <= key) ++s;
  snapshots_.resize(s + 1);
  hypotheses = snapshots_.back().hypotheses;
  const EventKey start = snapshots_.back().before;
  replaying_ = true;
  bool first = true;
  for (const Event& e : log_) {
    if (e.key < start) continue;
    if (!first) take_snapshot_if_due(e.key, hypotheses);
    first = false;
    apply(e);
  }
  replaying_ = false;
}

}  // namespace slat::perception::localization
