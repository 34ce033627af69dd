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
#include "slat/core/field.hpp"
#include "slat/core/pose2d.hpp"
#include "slat/core/time.hpp"
#include "slat/net/team_measurement.hpp"
#include "slat/perception/localization/augmented_ekf.hpp"
#include "slat/perception/localization/ball_tracker.hpp"
#include "slat/perception/localization/initial_poses.hpp"
#include "slat/perception/localization/object_models.hpp"
#include "slat/perception/localization/params.hpp"
#include "slat/perception/localization/view_cone.hpp"
#include "slat/perception/representations.hpp"
#include "slat/perception/world_model.hpp"

#include <array>
#include <cstdint>
#include <deque>
#include <memory>
#include <optional>
#include <utility>
#include <variant>
#include <vector>

namespace slat::perception::localization {

/// A moving-object track of a hypothesis: an IMM of two models, the moving
/// one's estimate in the EKF, the standing one's here.
struct Track {
  std::uint32_t id = 0;
  std::uint8_t team = 0;  // jersey team, 0 unknown
  double log_odds = 0.0;
  double below_zero_s = 0.0;
  double moving_probability = 0.5;  // of the constant-velocity model
  // The standing model's estimate (the moving model's is in the EKF).
  StandingEstimate standing;
  double since_hit_s = 0.0;
  core::Nanoseconds first_seen = 0;
  core::Nanoseconds last_seen = 0;
  bool seen = false;  // in the keyframe being processed
};

/// What one update did in a hypothesis (own keyframes feed the statistics).
struct UpdateTally {
  double nis_sum = 0.0;
  int dof_sum = 0;
  std::uint32_t associated = 0;
  std::uint32_t unassociated = 0;
  std::uint32_t within_95 = 0;
  std::uint32_t map_measurements = 0;
  std::uint32_t map_associated = 0;
};

struct Hypothesis {
  AugmentedEkf ekf;
  std::vector<int> players;  // player number of each robot slot; slot 0 is the own robot
  std::vector<Track> tracks;  // one per object slot
  double log_weight = 0.0;
  std::size_t lost_streak = 0;               // own keyframes in a row whose field measurements mostly failed
  std::size_t lost_streak_measurements = 0;  // their field measurements
  UpdateTally tally;  // of the latest update

  int slot_of(int player) const;
};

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
  static PolarMeasurement polar(const RangeBearing& m);

 private:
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
  struct Snapshot {
    EventKey before;  // the hypotheses before this event
    std::vector<Hypothesis> hypotheses;
  };
  struct MateBook {
    bool seen = false;
    std::uint32_t sequence = 0;
    core::Nanoseconds stamp = 0;
    std::uint32_t pending_lost = 0;
  };

  // Everything a keyframe or message is turned into before association.
  struct Observation;
  struct Candidate;
  struct PointFeature {
    Eigen::Vector2d position;
    bool has_direction = false;
    double direction = 0.0;
    double direction_period = 0.0;  // 2 pi, or pi/2 for an X
  };
  struct LineFeature {
    Eigen::Vector2d a, direction, normal;
    double length;
  };

  void process(const Event& e);
  /// Whether our ball lay within reach of the robot in `slot` at a teammate's kick.
  bool kicked_by(const Hypothesis& h, int slot, core::Nanoseconds kick_stamp) const;
  void process_odometry(core::Nanoseconds to, const OdometryEvent& e);
  void process_keyframe(core::Nanoseconds stamp, const KeyframeEvent& e);
  void process_team(core::Nanoseconds stamp, const TeamEvent& e);
  void run_update(core::Nanoseconds stamp, const std::vector<Observation>& observations,
                  const ViewCone* own_view);
  void associate(Hypothesis& h, const std::vector<Observation>& obs, std::size_t start, core::Nanoseconds stamp,
                 std::vector<Hypothesis>& branches, std::size_t& branch_budget);
  void associate_robots(Hypothesis& h, const std::vector<Observation>& obs, std::size_t first, core::Nanoseconds stamp,
                        std::vector<Hypothesis>& branches, std::size_t& branch_budget,
                        std::optional<std::pair<std::size_t, std::size_t>> forced);
  std::vector<Candidate> candidates(Hypothesis& h, const Observation& o) const;
  void apply(Hypothesis& h, const Observation& o, const Candidate& c, core::Nanoseconds stamp);
  void unassociated(Hypothesis& h, const Observation& o, core::Nanoseconds stamp);
  bool in_clutter(const Eigen::Vector2d& at, const GoalClutterZone& zone) const;
  bool may_be_a_robot(const BallMeasurement& at) const;
  bool on_the_map(const Hypothesis& h, const Observation& o) const;
  /// Lost at a keyframe: the widened estimate and the poses near it that
  /// explain the keyframe's detections, each a hypothesis.
  void relocalize_near(const Detections& d, const ViewCone& view);
  void manage_tracks(Hypothesis& h, double dt);
  /// Track j has not been hit for duplicate_after_s and lies within the gate
  /// of a track hit since and more than once: the same robot, seen anew
  /// after j's prediction went astray (out of every view that would have
  /// counted j's misses, or it would have gone by its log-odds).
  bool stale_duplicate(const Hypothesis& h, const std::vector<MovingEstimate>& estimates, std::size_t j) const;
  /// A track's two models combined (what it tells: the output, its place).
  static MovingEstimate track_estimate(const Hypothesis& h, std::size_t track);
  /// Tracks in the view of robot `observer` (0: this one) that this update
  /// did not hit lose log-odds.
  void miss_unseen_tracks(Hypothesis& h, int observer, const ViewCone& view);
  /// Whether `behind` lies hidden behind `front`, seen from `observer`
  /// (TrackParams::occluder_half_width_mm, occlusion_min_depth_mm).
  bool hidden_behind(const Eigen::Vector2d& behind, const Eigen::Vector2d& front, const core::RobotPose& observer) const;
  void manage_hypotheses();
  void take_snapshot_if_due(const EventKey& next);
  void forget_old_history();
  void replay_from(const EventKey& key);
  void append(Event e);

  /// since_previous_s: since the observer's previous keyframe (none: the
  /// first), for its camera's error correlated in time.
  std::vector<Observation> own_observations(const Detections& d, std::optional<double> since_previous_s) const;
  std::vector<Observation> team_observations(const net::TeamMeasurement& m, int observer,
                                             std::optional<double> since_previous_s) const;
  void add_correlated_camera_error(std::vector<Observation>& observations,
                                   std::optional<double> since_previous_s) const;
  Eigen::Matrix3d odometry_noise(const core::OdometryDelta& delta, double dt) const;
  /// What a new start's filters begin with: the best hypothesis's
  /// calibration, or the prior (nullopt: calibration off).
  std::optional<OdometryCalibration> odometry_calibration_for_reset() const;

  LocalizationParams params_;
  const core::FieldModel* field_;
  std::array<std::vector<PointFeature>, 6> point_features_;  // by LandmarkKind
  std::vector<LineFeature> line_features_;
  core::FieldRect carpet_{};
  double gate_1dof_ = 6.63;  // the same tail probability as association.gate (2 dof)
  int own_player_;
  std::uint8_t own_jersey_;
  std::vector<Hypothesis> hypotheses_;
  BallTracker ball_;
  FilterStatistics stats_;
  std::array<MateBook, WorldModel::kMaxTeammates> mates_{};
  core::Nanoseconds now_ = 0;
  std::optional<core::Nanoseconds> last_own_keyframe_;
  bool started_ = false;
  std::uint64_t next_order_ = 0;
  std::uint32_t next_track_id_ = 1;
  std::vector<std::uint32_t> new_track_ids_;  // per observation of the update being processed
  bool replaying_ = false;
  std::deque<Event> log_;
  std::deque<Snapshot> snapshots_;
};

}  // namespace slat::perception::localization
