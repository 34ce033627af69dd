#pragma once
// Multi-robot simultaneous localization and tracking (MR-SLAT, thesis §2.1)
// with multiple hypothesis tracking, as one plain library that knows no
// board: it takes odometry deltas, the own keyframes' Detections and the
// teammates' TeamMeasurements, and gives a WorldModel.
//
// Each hypothesis is one AugmentedEkf over [own robot, teammates, tracks]
// with its data associations and a log weight. Per frame:
//   predict(stamp, odometry since the last frame)        every frame
//   update_keyframe(stamp, detections[, view])           after predict, on keyframes
//   add_teammate_message(message)                        per new teammate message
//   world_model()                                        for the board
// and reset(...) / relocalize(...) when the game state or a fall says so.
//
// Late measurements (teammates' messages, stamped at their keyframe) are
// applied at their stamp by re-application: the localizer keeps the inputs
// of the last history.duration_s seconds and copies of the whole hypothesis
// set every history.snapshot_period_s; a message older than the latest input
// restores the last copy before its stamp and re-applies the inputs from
// there with the message in its place (the odometry step that spans its
// stamp is split there).
//
// The parts, each in its own file: the measurement history and its replay
// (measurement_history), what detections and messages become before
// association (observations), data association (association, on the map of
// landmark_map, with goal_clutter), tracks, the hypotheses' management
// (hypotheses), prediction, relocalization, the odometry's calibration
// (odometry_calibration), the teammates, kicks (ball_kicks) and the output
// (world_model_output). This class holds their state and runs them in order.
#include "slat/core/field.hpp"
#include "slat/core/pose2d.hpp"
#include "slat/core/time.hpp"
#include "slat/net/team_measurement.hpp"
#include "slat/perception/localization/association.hpp"
#include "slat/perception/localization/augmented_ekf.hpp"
#include "slat/perception/localization/ball_tracker.hpp"
#include "slat/perception/localization/hypotheses.hpp"
#include "slat/perception/localization/initial_poses.hpp"
#include "slat/perception/localization/measurement_history.hpp"
#include "slat/perception/localization/observations.hpp"
#include "slat/perception/localization/params.hpp"
#include "slat/perception/localization/teammates.hpp"
#include "slat/perception/localization/view_cone.hpp"
#include "slat/perception/representations.hpp"
#include "slat/perception/world_model.hpp"

#include <array>
#include <cstdint>
#include <optional>
#include <vector>

namespace slat::perception::localization {

enum class MessageResult { applied, applied_late, duplicate, too_old, ignored };

class Localizer {
 public:
  /// own_jersey: the jersey team number detection reports for our team.
  Localizer(const LocalizationParams& params, const core::FieldModel& field, int own_player,
            std::uint8_t own_jersey);

  /// Restarts from the game state's poses (READY, SET, the end of a penalty).
  void reset(StartSituation situation, core::Nanoseconds stamp);
  /// The same, unless the best estimate already stands where one of the
  /// situation's poses says (its error within their 99 % bound): then a
  /// restart would only throw a good estimate away, and for a frame or two
  /// report whichever of the sideline hypotheses the first keyframe favours.
  /// Returns whether it restarted.
  bool restart_unless_there(StartSituation situation, core::Nanoseconds stamp);
  /// Restarts from the given hypotheses (equal weights); with_mirror adds
  /// each one's mirror pose as a hypothesis too.
  void reset(const std::vector<PoseGuess>& guesses, core::Nanoseconds stamp, bool with_mirror = false);
  /// The robot fell or was moved: the best hypothesis widened, and (with_mirror)
  /// its mirror. Losing track while walking (the lost streak) only widens.
  void relocalize(bool with_mirror = true);

  /// Every frame: the odometry since the previous call (robot frame).
  void predict(core::Nanoseconds stamp, const core::OdometryDelta& odometry);
  /// Every keyframe, after predict() of the same stamp.
  void update_keyframe(core::Nanoseconds stamp, const Detections& detections, const ViewCone& view);
  void update_keyframe(core::Nanoseconds stamp, const Detections& detections);
  /// Per new message of a teammate (duplicates and out-of-order ones are
  /// ignored); the ball tracker takes its kick, if it tells of one and our
  /// ball lies within its reach.
  MessageResult add_teammate_message(const net::TeamMeasurement& message);

  /// The own kick reached the ball's place at `stamp` (the motion's
  /// contact time) with the left or the right foot. If the ball lies in
  /// front of that foot, the ball tracker takes the kick (see
  /// BallParams::OwnKick); returns the kick it took (for the teammates).
  std::optional<BallKick> own_kick(core::Nanoseconds stamp, bool left_foot);

  /// A referee carried the teammate off (a penalty): what we had of it says
  /// nothing, so it leaves the state until a message of its own anchors it
  /// again.
  void teammate_carried(int player);

  /// The odometry as the best hypothesis's calibration corrects it (as it
  /// is: calibration off): what the teammates predict this robot with.
  core::OdometryDelta corrected_odometry(const core::OdometryDelta& delta) const;

  WorldModel world_model() const;
  const Hypothesis& best() const { return hypotheses_.front(); }
  const std::vector<Hypothesis>& hypotheses() const { return hypotheses_; }
  const BallTracker& ball() const { return ball_; }
  const LocalizationParams& params() const { return params_; }
  const FilterStatistics& statistics() const { return stats_; }
  ViewCone default_view() const;
  core::Nanoseconds stamp() const { return now_; }

  /// One own field, robot or ball measurement as the filter takes it (for tests).
  static PolarMeasurement polar(const RangeBearing& m) { return localization::polar(m); }

 private:
  /// The step of the history's event, by its kind.
  void process(const Event& e);
  MeasurementHistory::Apply process_events();
  void process_odometry(core::Nanoseconds to, const OdometryEvent& e);
  void process_keyframe(core::Nanoseconds stamp, const KeyframeEvent& e);
  void process_team(core::Nanoseconds stamp, const TeamEvent& e);
  /// own_view: the own keyframe's (nullptr: a teammate's message).
  void run_update(core::Nanoseconds stamp, const std::vector<Observation>& observations,
                  const ViewCone* own_view);
  /// Lost at a keyframe: the widened estimate and the poses near it that
  /// explain the keyframe's detections, each a hypothesis.
  void relocalize_near(const Detections& d, const ViewCone& view);
  /// A new teammate message's kick and ball, for our ball tracker.
  void take_teammates_ball(const net::TeamMeasurement& m, core::Nanoseconds stamp);

  LocalizationParams params_;
  const core::FieldModel* field_;
  Association association_;
  core::FieldRect carpet_{};
  int own_player_;
  std::uint8_t own_jersey_;
  std::vector<Hypothesis> hypotheses_;
  BallTracker ball_;
  FilterStatistics stats_;
  std::array<TeammateBook, WorldModel::kMaxTeammates> mates_{};
  core::Nanoseconds now_ = 0;
  std::optional<core::Nanoseconds> last_own_keyframe_;
  bool started_ = false;
  std::uint64_t next_order_ = 0;  // of the events, in the order they came
  NewTrackIds new_tracks_;
  MeasurementHistory history_;
};

}  // namespace slat::perception::localization
