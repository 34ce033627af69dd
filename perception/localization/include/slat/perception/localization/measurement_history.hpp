#pragma once
// The localizer's inputs of the last history.duration_s seconds and copies
// of the whole hypothesis set every history.snapshot_period_s, so that a
// late measurement (a teammate's message, stamped at its keyframe) is
// applied at its stamp: the last copy before it is restored and the inputs
// from there re-applied with the message in its place (the odometry step
// that spans its stamp is split there).
#include "slat/core/pose2d.hpp"
#include "slat/core/time.hpp"
#include "slat/net/team_measurement.hpp"
#include "slat/perception/localization/hypotheses.hpp"
#include "slat/perception/localization/params.hpp"
#include "slat/perception/localization/view_cone.hpp"
#include "slat/perception/representations.hpp"

#include <compare>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <optional>
#include <variant>
#include <vector>

namespace slat::perception::localization {

struct OdometryEvent {
  core::Nanoseconds from;
  core::OdometryDelta delta;
};
// The large inputs sit behind shared pointers: the log holds ~45 events,
// mostly odometry, and copies of it must stay cheap.
struct KeyframeEvent {
  std::shared_ptr<const Detections> detections;
  ViewCone view;
  std::optional<double> since_previous_s;  // since the previous own keyframe (none: the first)
};
struct TeamEvent {
  std::shared_ptr<const net::TeamMeasurement> message;
  double since_previous_s;  // the teammate's time since its previous message (0: the first)
  std::uint32_t lost;       // messages lost before this one
};
struct EventKey {
  core::Nanoseconds stamp = 0;
  int rank = 0;  // at one stamp: odometry, then the keyframe, then teammates
  std::uint64_t order = 0;
  auto operator<=>(const EventKey&) const = default;
};
struct Event {
  EventKey key;
  std::variant<OdometryEvent, KeyframeEvent, TeamEvent> payload;
};

class MeasurementHistory {
 public:
  /// Applies one event to the hypotheses (the localizer's step for its kind).
  using Apply = std::function<void(const Event&)>;

  explicit MeasurementHistory(const HistoryParams& params) : params_(params) {}

  /// An event after all that are held: applied to `hypotheses` now, and
  /// kept; `now` is the latest stamp, to forget what lies too far before it.
  void append(Event e, std::vector<Hypothesis>& hypotheses, core::Nanoseconds now, const Apply& apply);
  /// Whether an event of this key comes before the latest one held.
  bool is_late(const EventKey& key) const;
  /// Whether it comes before what the history can re-apply.
  bool too_old(const EventKey& key, core::Nanoseconds now) const;
  /// A late event: put in its place, and `hypotheses` replayed from the last
  /// copy before it.
  void insert_late(Event e, std::vector<Hypothesis>& hypotheses, const Apply& apply);
  /// Whether the events being applied are a replay (the statistics count
  /// each input once).
  bool replaying() const { return replaying_; }
  /// A new start: nothing before it can be re-applied.
  void clear();

 private:
  struct Snapshot {
    EventKey before;  // the hypotheses before this event
    std::vector<Hypothesis> hypotheses;
  };

  void take_snapshot_if_due(const EventKey& next, const std::vector<Hypothesis>& hypotheses);
  void forget_old(core::Nanoseconds now);
  /// Splits the odometry step that spans `stamp` there.
  void split_odometry_at(core::Nanoseconds stamp);
  void replay_from(const EventKey& key, std::vector<Hypothesis>& hypotheses, const Apply& apply);

  HistoryParams params_;
  std::deque<Event> log_;
  std::deque<Snapshot> snapshots_;
  bool replaying_ = false;
};

}  // namespace slat::perception::localization
