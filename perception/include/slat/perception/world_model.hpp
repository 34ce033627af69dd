#pragma once
// What localization and tracking (MR-SLAT, perception/localization) hands
// on: the own pose with its covariance, the teammates, the moving-object
// tracks, the ball, the hypotheses and the filter's statistics. Trivially
// copyable and of fixed size, for the perception board. Field frame of the
// own team (x towards the opponent goal), mm, rad, mm/s; stamps in ns
// (monotonic clock); covariances row major.
#include <array>
#include <cstdint>
#include <string_view>
#include <tuple>

#include "slat/core/point.hpp"
#include "slat/core/pose2d.hpp"
#include "slat/shm/core_types.hpp"
#include "slat/shm/schema.hpp"

namespace slat::perception {

using FieldPoint = core::Point2<core::FieldFrame>;

struct PoseEstimate {
  static constexpr std::string_view kTypeName = "PoseEstimate";
  static constexpr std::uint32_t kSchemaVersion = 1;
  std::uint8_t valid = 0;
  core::RobotPose pose;
  std::array<double, 9> covariance{};  // x, y, theta (mm^2, mm rad, rad^2)
  static constexpr auto fields() {
    using S = PoseEstimate;
    return std::tuple{shm::field("valid", &S::valid), shm::field("pose", &S::pose),
                      shm::field("covariance", &S::covariance)};
  }
};

struct TeammateEstimate {
  static constexpr std::string_view kTypeName = "TeammateEstimate";
  static constexpr std::uint32_t kSchemaVersion = 1;
  std::uint8_t valid = 0;
  std::uint8_t player = 0;
  std::int64_t last_message_ns = 0;  // stamp of its latest applied message
  core::RobotPose pose;
  std::array<double, 9> covariance{};
  static constexpr auto fields() {
    using S = TeammateEstimate;
    return std::tuple{shm::field("valid", &S::valid), shm::field("player", &S::player),
                      shm::field("last_message_ns", &S::last_message_ns), shm::field("pose", &S::pose),
                      shm::field("covariance", &S::covariance)};
  }
};

/// An opponent or a robot of unknown team.
struct TrackEstimate {
  static constexpr std::string_view kTypeName = "TrackEstimate";
  static constexpr std::uint32_t kSchemaVersion = 1;
  std::uint32_t id = 0;   // stable while the track lives, never reused
  std::uint8_t team = 0;  // jersey team, 0 unknown
  FieldPoint position;
  double vx = 0;
  double vy = 0;
  std::array<double, 4> position_covariance{};  // mm^2
  std::array<double, 4> velocity_covariance{};  // (mm/s)^2
  float log_odds = 0;
  float moving_probability = 0;  // of the constant-velocity model
  std::int64_t first_seen_ns = 0;
  std::int64_t last_seen_ns = 0;
  static constexpr auto fields() {
    using S = TrackEstimate;
    return std::tuple{shm::field("id", &S::id),
                      shm::field("team", &S::team),
                      shm::field("position", &S::position),
                      shm::field("vx", &S::vx),
                      shm::field("vy", &S::vy),
                      shm::field("position_covariance", &S::position_covariance),
                      shm::field("velocity_covariance", &S::velocity_covariance),
                      shm::field("log_odds", &S::log_odds),
                      shm::field("moving_probability", &S::moving_probability),
                      shm::field("first_seen_ns", &S::first_seen_ns),
                      shm::field("last_seen_ns", &S::last_seen_ns)};
  }
};

struct BallEstimate {
  static constexpr std::string_view kTypeName = "BallEstimate";
  static constexpr std::uint32_t kSchemaVersion = 1;
  std::uint8_t valid = 0;  // 0: never seen (or forgotten)
  FieldPoint position;
  double vx = 0;
  double vy = 0;
  std::array<double, 4> position_covariance{};
  std::int64_t last_seen_ns = 0;  // stamp of the latest measurement (own or a teammate's)
  static constexpr auto fields() {
    using S = BallEstimate;
    return std::tuple{shm::field("valid", &S::valid),         shm::field("position", &S::position),
                      shm::field("vx", &S::vx),               shm::field("vy", &S::vy),
                      shm::field("position_covariance", &S::position_covariance),
                      shm::field("last_seen_ns", &S::last_seen_ns)};
  }
};

/// One hypothesis of the multiple hypothesis tracker (own pose and weight).
struct HypothesisSummary {
  static constexpr std::string_view kTypeName = "HypothesisSummary";
  static constexpr std::uint32_t kSchemaVersion = 1;
  core::RobotPose pose;
  float weight = 0;  // normalised, the hypotheses sum to 1
  std::uint32_t track_count = 0;
  static constexpr auto fields() {
    using S = HypothesisSummary;
    return std::tuple{shm::field("pose", &S::pose), shm::field("weight", &S::weight),
                      shm::field("track_count", &S::track_count)};
  }
};

/// Filter statistics: the normalised innovation squared (NIS) of the own
/// keyframes' associated measurements, and what happened to the inputs.
struct FilterStatistics {
  static constexpr std::string_view kTypeName = "FilterStatistics";
  static constexpr std::uint32_t kSchemaVersion = 1;
  float last_keyframe_nis_per_dof = 0;  // mean NIS / dof of the latest keyframe (about 1 if consistent)
  std::uint32_t last_keyframe_measurements = 0;  // associated in the best hypothesis
  std::uint32_t last_keyframe_unassociated = 0;
  double nis_per_dof_mean = 0;     // over all keyframes
  std::uint64_t keyframes = 0;
  std::uint64_t measurements = 0;  // associated measurements over all keyframes
  std::uint64_t within_gate_95 = 0;  // of those, NIS below the chi-square 95% point
  std::uint64_t teammate_messages = 0;  // applied
  std::uint64_t late_messages = 0;      // applied at their stamp by re-applying the history
  std::uint64_t dropped_duplicates = 0; // duplicated or out-of-order messages ignored
  std::uint64_t dropped_too_old = 0;    // older than the history
  std::uint64_t relocalizations = 0;
  std::uint64_t tracks_created = 0;
  std::uint64_t tracks_removed = 0;
  static constexpr auto fields() {
    using S = FilterStatistics;
    return std::tuple{shm::field("last_keyframe_nis_per_dof", &S::last_keyframe_nis_per_dof),
                      shm::field("last_keyframe_measurements", &S::last_keyframe_measurements),
                      shm::field("last_keyframe_unassociated", &S::last_keyframe_unassociated),
                      shm::field("nis_per_dof_mean", &S::nis_per_dof_mean),
                      shm::field("keyframes", &S::keyframes),
                      shm::field("measurements", &S::measurements),
                      shm::field("within_gate_95", &S::within_gate_95),
                      shm::field("teammate_messages", &S::teammate_messages),
                      shm::field("late_messages", &S::late_messages),
                      shm::field("dropped_duplicates", &S::dropped_duplicates),
                      shm::field("dropped_too_old", &S::dropped_too_old),
                      shm::field("relocalizations", &S::relocalizations),
                      shm::field("tracks_created", &S::tracks_created),
                      shm::field("tracks_removed", &S::tracks_removed)};
  }
};

/// The own odometry's systematic error as localization has learnt it
/// (true motion = odometry x (1 + scale); heading drift per metre walked),
/// with each one's sigma.
struct OdometryCalibrationEstimate {
  static constexpr std::string_view kTypeName = "OdometryCalibrationEstimate";
  static constexpr std::uint32_t kSchemaVersion = 1;
  std::uint8_t valid = 0;  // 0: calibration off
  float forward_scale = 0;
  float lateral_scale = 0;
  float turn_scale = 0;
  float drift_rad_per_m = 0;
  std::array<float, 4> sigma{};  // in the same order
  static constexpr auto fields() {
    using S = OdometryCalibrationEstimate;
    return std::tuple{shm::field("valid", &S::valid), shm::field("forward_scale", &S::forward_scale),
                      shm::field("lateral_scale", &S::lateral_scale), shm::field("turn_scale", &S::turn_scale),
                      shm::field("drift_rad_per_m", &S::drift_rad_per_m), shm::field("sigma", &S::sigma)};
  }
};

/// Everything localization knows at stamp_ns, from its best hypothesis.
struct WorldModel {
  static constexpr std::string_view kTypeName = "WorldModel";
  static constexpr std::uint32_t kSchemaVersion = 2;  // 2: odometry_calibration
  static constexpr std::size_t kMaxTeammates = 7;  // index: player - 1 (the own slot stays empty)
  static constexpr std::size_t kMaxTracks = 16;
  static constexpr std::size_t kMaxHypotheses = 16;
  std::int64_t stamp_ns = 0;
  PoseEstimate own;
  std::array<TeammateEstimate, kMaxTeammates> teammates{};
  // The tracks more likely to exist than not (log-odds at least the
  // tracks' report_min_log_odds); doubtful ones are kept, not reported.
  std::uint32_t track_count = 0;
  std::array<TrackEstimate, kMaxTracks> tracks{};
  BallEstimate ball;
  std::uint32_t hypothesis_count = 0;
  std::array<HypothesisSummary, kMaxHypotheses> hypotheses{};  // best first
  FilterStatistics statistics;
  OdometryCalibrationEstimate odometry_calibration;
  static constexpr auto fields() {
    using S = WorldModel;
    return std::tuple{shm::field("stamp_ns", &S::stamp_ns),
                      shm::field("own", &S::own),
                      shm::field("teammates", &S::teammates),
                      shm::field("track_count", &S::track_count),
                      shm::field("tracks", &S::tracks),
                      shm::field("ball", &S::ball),
                      shm::field("hypothesis_count", &S::hypothesis_count),
                      shm::field("hypotheses", &S::hypotheses),
                      shm::field("statistics", &S::statistics),
                      shm::field("odometry_calibration", &S::odometry_calibration)};
  }
};

}  // namespace slat::perception

SLAT_SHM_SCHEMA_ELSEWHERE(slat::perception::WorldModel);
