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
  std::uint8_t valid = 0;
  core::RobotPose pose;
  std::array<double, 9> covariance{};  // x, y, theta (mm^2, mm rad, rad^2)
  SLAT_REPRESENTATION(PoseEstimate, 1, valid, pose, covariance)
};

struct TeammateEstimate {
  std::uint8_t valid = 0;
  std::uint8_t player = 0;
  std::int64_t last_message_ns = 0;  // stamp of its latest applied message
  core::RobotPose pose;
  std::array<double, 9> covariance{};
  SLAT_REPRESENTATION(TeammateEstimate, 1, valid, player, last_message_ns, pose, covariance)
};

/// An opponent or a robot of unknown team.
struct TrackEstimate {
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
  SLAT_REPRESENTATION(TrackEstimate, 1, id, team, position, vx, vy, position_covariance, velocity_covariance,
                      log_odds, moving_probability, first_seen_ns, last_seen_ns)
};

struct BallEstimate {
  std::uint8_t valid = 0;  // 0: never seen (or forgotten)
  FieldPoint position;
  double vx = 0;
  double vy = 0;
  std::array<double, 4> position_covariance{};
  std::int64_t last_seen_ns = 0;  // stamp of the latest measurement (own or a teammate's)
  SLAT_REPRESENTATION(BallEstimate, 1, valid, position, vx, vy, position_covariance, last_seen_ns)
};

/// One hypothesis of the multiple hypothesis tracker (own pose and weight).
struct HypothesisSummary {
  core::RobotPose pose;
  float weight = 0;  // normalised, the hypotheses sum to 1
  std::uint32_t track_count = 0;
  SLAT_REPRESENTATION(HypothesisSummary, 1, pose, weight, track_count)
};

/// Filter statistics: the normalised innovation squared (NIS) of the own
/// keyframes' associated measurements, and what happened to the inputs.
struct FilterStatistics {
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
  SLAT_REPRESENTATION(FilterStatistics, 1, last_keyframe_nis_per_dof, last_keyframe_measurements,
                      last_keyframe_unassociated, nis_per_dof_mean, keyframes, measurements, within_gate_95,
                      teammate_messages, late_messages, dropped_duplicates, dropped_too_old, relocalizations,
                      tracks_created, tracks_removed)
};

/// The own odometry's systematic error as localization has learnt it
/// (true motion = odometry x (1 + scale); heading drift per metre walked),
/// with each one's sigma.
struct OdometryCalibrationEstimate {
  std::uint8_t valid = 0;  // 0: calibration off
  float forward_scale = 0;
  float lateral_scale = 0;
  float turn_scale = 0;
  float drift_rad_per_m = 0;
  std::array<float, 4> sigma{};  // in the same order
  SLAT_REPRESENTATION(OdometryCalibrationEstimate, 1, valid, forward_scale, lateral_scale, turn_scale,
                      drift_rad_per_m, sigma)
};

/// Everything localization knows at stamp_ns, from its best hypothesis.
struct WorldModel {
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
  // schema version 2: odometry_calibration
  SLAT_REPRESENTATION(WorldModel, 2, stamp_ns, own, teammates, track_count, tracks, ball, hypothesis_count,
                      hypotheses, statistics, odometry_calibration)
};

}  // namespace slat::perception

SLAT_SHM_SCHEMA_ELSEWHERE(slat::perception::WorldModel);
