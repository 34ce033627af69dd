#pragma once
// Parameters of localization and tracking (MR-SLAT, §2.1 of the thesis) and
// of the ball tracker, read from config/localization.yaml. Every key is
// optional (the defaults are the shipped values); a present key is checked
// and unknown keys are an error. mm, rad, s.
#include "slat/core/config.hpp"
#include "slat/core/pose2d.hpp"

#include <array>
#include <cstddef>
#include <filesystem>
#include <vector>

namespace slat::perception::localization {

/// The own odometry's calibration (AugmentedEkf's OdometryCalibration): a
/// walk's systematic error, estimated in the filter's state from the
/// keyframes. Between two keyframes the odometry is corrected by what the
/// ones before taught, instead of drifting by the same per cent each time.
/// In the sim's three-robot run this error (6 % forward, 10 % sideways, 4 %
/// turn, 0.05 rad per metre) was all of the gap between keyframes and all
/// frames: without it, tau 0.6 localized as well as all frames.
struct OdometryCalibrationParams {
  bool enabled = true;
  double scale_sigma = 0.1;            // prior sigma of the forward, lateral and turn scales
  double drift_sigma_rad_per_m = 0.1;  // prior sigma of the heading drift
  // Random walk per sqrt(s) of the scales (and of the drift, in rad/m): the
  // error changes with the walk's speed and direction, the joints and the carpet.
  double change_per_sqrt_s = 0.002;
};

/// Noise of the odometry motion model (eq. 2.2-2.3), per step, in the
/// robot frame of the step's start. The variances grow with the distance
/// walked, the angle turned and the time, not with the number of steps: a
/// sigma in proportion to each step shrinks when the same walk is predicted
/// in more steps (a half turn in 100 frames had a tenth of one step's sigma,
/// and the filter was sure of a heading 0.11 rad off). The thesis's model
/// (eq. 2.2-2.3) gives the noise per step only; this is its form that holds
/// at any prediction rate.
///   sigma_x,y^2   = translation_per_sqrt_mm^2 |d| + translation_per_second_mm^2 dt
///   sigma_theta^2 = rotation_per_sqrt_rad^2 |dtheta| + rotation_per_sqrt_mm^2 |d| + rotation_per_second_rad^2 dt
struct OdometryNoise {
  // The random part of the odometry's error: its systematic part is the
  // calibration's. 4 % of each 50 mm step, independent from step to step,
  // is 0.28 sqrt(mm). (1.4 and 0.0012 served while the systematic part was
  // noise too: the filter was 3-5x less sure than its error on the sim.)
  double translation_per_sqrt_mm = 0.35;   // 11 mm after 1 m
  double rotation_per_sqrt_rad = 0.03;     // 0.053 rad after a half turn
  double rotation_per_sqrt_mm = 0.0003;    // 0.0095 rad after 1 m
  // Per sqrt(s), walking or not: small, since a standing robot's odometry
  // is exact and a pushed one relocalizes. 5 mm and 0.005 rad made a
  // goalkeeper that stood still 2 mm from the truth claim a sigma of 25 mm
  // (its NEES below the two-sided 99 % bounds in 21 % of the frames).
  double translation_per_second_mm = 1.0;
  double rotation_per_second_rad = 0.001;
  OdometryCalibrationParams calibration;
};

/// The odometry noise of one step of `delta` over dt_s.
struct OdometrySigma {
  double translation_mm = 0;  // of x and of y
  double rotation_rad = 0;
};
OdometrySigma odometry_sigma(const OdometryNoise& noise, const core::OdometryDelta& delta, double dt_s);

/// Noise of a range/bearing measurement at range r when the detection does
/// not carry one (the end points of a detected line):
///   sigma_range = range_base_mm + range_per_mm2 * r^2, sigma_bearing = bearing_rad.
struct PointNoise {
  double range_base_mm = 40.0;
  double range_per_mm2 = 8e-6;
  double bearing_rad = 0.025;
};

/// The camera's orientation error (torso sway, joint play while walking) is
/// one error shared by all of a frame's measurements and slowly changing, not
/// white noise: measurements taken soon after the observer's previous keyframe
/// carry much of the same error. The filter counts the camera's part of a
/// landmark's, line's or robot's noise (1 + rho) / (1 - rho) times (at most
/// max_scale), rho = exp(-dt / correlation_s), dt since the observer's
/// previous keyframe or message: so many frames of an AR(1) error tell as
/// much as one independent one. The error shared within one frame is not
/// modelled. correlation_s = 0: off.
struct CameraErrorParams {
  double correlation_s = 0.3;
  double yaw_sigma_rad = 0.005;   ///< the camera part of a bearing
  double tilt_sigma_rad = 0.002;  ///< of a range: tilt * (r^2 + h^2) / h
  double height_mm = 460.0;
  double max_scale = 30.0;

  /// How far a tilt of the camera moves a ground point at range r along the
  /// ray: tilt (r^2 + h^2) / h.
  double range_shift_mm(double tilt_rad, double range_mm) const {
    return tilt_rad * (range_mm * range_mm + height_mm * height_mm) / height_mm;
  }
};

struct TeammateParams {
  /// Teammates move between their messages without us knowing how: a random
  /// walk of this strength until their odometry arrives.
  double walk_sigma_mm_per_sqrt_s = 60.0;
  double turn_sigma_rad_per_sqrt_s = 0.05;
  /// A teammate enters the filter (and is re-anchored) from the pose it
  /// reports once that pose's standard deviation is below this.
  double max_reported_sigma_mm = 1000.0;
  /// Re-anchor a teammate when its reported pose is this far (squared
  /// Mahalanobis, 3 dof) from our estimate of it: it was moved or we lost messages.
  double reanchor_mahalanobis = 30.0;
  /// Extra random walk per lost message (a sequence gap).
  double lost_message_sigma_mm = 150.0;
};

/// Opponents and robots of unknown team: multiple models, constant velocity
/// and stationary, mixed by their probabilities.
struct MovingObjectParams {
  double accel_sigma_mm_s2 = 80.0;              ///< constant velocity: continuous white acceleration
  double stationary_sigma_mm_per_sqrt_s = 15.0; ///< stationary: small position jitter
  double switch_rate_per_s = 0.5;               ///< model transitions per second
  double initial_moving_probability = 0.5;
  double initial_velocity_sigma_mm_s = 250.0;
  double min_model_probability = 0.02;
};

/// Where a goal stands (its posts, the frame and net behind its line) and
/// beyond the field's lines: detection finds things there (the net looks
/// like a robot, the frame on the ground like lines) that the field model
/// does not have.
struct GoalClutterZone {
  double post_radius_mm = 400.0;     ///< around each post
  double behind_goal_line_mm = 0.0;  ///< inside the goal, this far behind its line
  double beyond_field_mm = 400.0;    ///< beyond the outer lines
};

/// Log-odds track management.
struct TrackParams {
  double log_odds_initial = 0.6;
  double log_odds_hit = 0.8;
  double log_odds_miss = 0.5;
  double log_odds_max = 4.0;
  double removal_time_s = 1.0;        ///< below zero this long: marginalised out
  /// Observed by no one this long: marginalised out. Misses lower the
  /// log-odds only in a view (the own one, and those teammates send), so a
  /// track where no one looks would otherwise stay for good.
  double forget_after_s = 4.0;
  /// Not hit this long and within the association gate of a track hit since:
  /// a duplicate of that one, marginalised out.
  double duplicate_after_s = 1.0;
  /// Tracks with less are kept (they may be seen again) but not reported:
  /// at 0, a track less likely to exist than not (missed since it was
  /// born of a false detection, or a robot that left).
  double report_min_log_odds = 0.0;
  double max_position_sigma_mm = 1500.0;  ///< lost track: marginalised out
  std::size_t max_tracks = 10;
  double new_track_min_distance_mm = 500.0;  ///< no new track this close to an existing one
  /// Robot detections there are the goal or the world beyond the field:
  /// they neither update a track nor start one.
  GoalClutterZone clutter{400.0, 0.0, 400.0};
  /// A robot hides a track behind it from the own robot: the track's
  /// bearing is within both robots' half widths of it and it is this much
  /// farther. A hidden track is not taken for a duplicate of the robot in
  /// front (two opponents crossing a robot's view).
  double occluder_half_width_mm = 200.0;
  double occlusion_min_depth_mm = 200.0;
  double view_half_angle_rad = 0.5;   ///< default view cone (a NAO camera is ~61 deg wide)
  double view_max_range_mm = 4500.0;  ///< farther a robot need not be seen
};

/// Data association and multiple hypothesis tracking.
struct AssociationParams {
  double gate = 9.21;  ///< T: squared Mahalanobis distance (chi-square 2 dof, 99%)
  double line_gate = 9.21;  ///< for a line's two end points
  double corner_direction_tolerance_rad = 0.6;
  double line_angle_tolerance_rad = 0.35;
  double line_end_margin_mm = 300.0;
  double min_range_mm = 150.0;
  double min_line_length_mm = 300.0;  ///< shorter lines give only their closest point
  PointNoise line_point_noise;
  CameraErrorParams camera_error;
  /// A measurement is ambiguous (the hypothesis branches) when the second
  /// best association's likelihood is at least this share of the best's.
  double branch_likelihood_ratio = 0.25;
  std::size_t max_branches_per_update = 2;
  std::size_t max_hypotheses = 8;
  double prune_log_weight = -10.0;  ///< relative to the best hypothesis
  double merge_distance_mm = 150.0;
  double merge_angle_rad = 0.1;
  double unassociated_log_penalty = 4.0;
  /// The own pose is lost after this many keyframes in a row whose field
  /// measurements associate less than the ratio (keyframes without any do
  /// not break the row), with at least min_measurements of them in the row:
  /// more than one per keyframe, so that a false line now and then does not
  /// widen a pose that is right.
  std::size_t lost_keyframes = 4;
  std::size_t lost_min_measurements = 6;
  double lost_association_ratio = 0.34;
  /// Lines and corners there (the goal's frame on the ground) are not on
  /// the map: they neither update nor count towards being lost. Goal
  /// posts themselves are measured.
  GoalClutterZone map_clutter{200.0, 150.0, 300.0};
  double relocalize_sigma_mm = 800.0;
  double relocalize_sigma_rad = 0.6;
};

struct HistoryParams {
  double duration_s = 1.5;         ///< teammates' messages older than this are dropped
  double snapshot_period_s = 0.1;  ///< filter copies kept for re-applying late messages
};

struct BallParams {
  double friction_deceleration_mm_s2 = 350.0;  ///< rolling friction
  double accel_sigma_mm_s2 = 146.0;  ///< continuous white acceleration
  double initial_velocity_sigma_mm_s = 1000.0;
  double gate = 13.8;  ///< chi-square 2 dof, 99.9%
  std::size_t reset_after_misses = 3;  ///< measurements outside the gate in a row: restart there
  double max_speed_mm_s = 8000.0;
  double history_s = 1.5;
  /// The resting model: a ball that lies still, nudged by a random walk.
  double rest_sigma_mm_per_sqrt_s = 5.0;
  /// The ball rolls while the rolling model's speed is at least this and
  /// its velocity's squared Mahalanobis distance from zero exceeds
  /// rolling_chi2 (chi-square 2 dof, 99 %).
  double min_rolling_speed_mm_s = 100.0;
  double rolling_chi2 = 9.21;
  /// The carpet's edge (the boards around the sim's field) sends the ball
  /// back with this share of its speed; 0: it stops there. The sim's boards
  /// give back half.
  double edge_restitution = 0.5;
  /// The own robot's kick, a control input as the odometry is for the
  /// robot: when the kick motion reaches the ball (its contact_s, on the
  /// motion board) with
  /// the ball in front of the kicking foot, the ball leaves along the
  /// robot's heading at about speed_mm_s. Without it, a ball kicked while
  /// nobody looked is next seen far from where it lay, and the tracker has
  /// to explain the whole way by a velocity that grew from zero.
  struct OwnKick {
    double speed_mm_s = 1800.0;
    double speed_sigma_mm_s = 450.0;
    double direction_sigma_deg = 8.0;
    /// The ball within reach: this far ahead of the robot's centre, and
    /// within across_mm of the kicking foot's line (foot_offset_mm beside the centre).
    double ahead_min_mm = 50.0;
    double ahead_max_mm = 350.0;
    double across_mm = 150.0;
    double foot_offset_mm = 50.0;
  } own_kick;
};

/// Initial poses from the game state (own team's field frame).
struct InitialPoseParams {
  /// READY: robots walk in from the sidelines of their own half.
  std::vector<double> sideline_x_mm{-3500.0, -2500.0, -1500.0, -500.0};
  double sideline_sigma_x_mm = 600.0;
  double sideline_sigma_y_mm = 200.0;
  double sideline_sigma_rad = 0.2;
  /// SET (manual placement): the kick-off position of player p at [p - 1], {x, y, heading_rad}.
  std::vector<std::array<double, 3>> kickoff{{-4300.0, 0.0, 0.0},  {-3000.0, 1000.0, 0.0},
                                             {-3000.0, -1000.0, 0.0}, {-1500.0, 600.0, 0.0},
                                             {-1000.0, -600.0, 0.0},  {-2000.0, 0.0, 0.0},
                                             {-2500.0, 2000.0, 0.0}};
  double kickoff_sigma_mm = 150.0;
  double kickoff_sigma_rad = 0.1;
  /// A robot returning from a penalty stands on a sideline at this x, facing into the field.
  double penalty_return_x_mm = -3200.0;
  double penalty_return_sigma_mm = 300.0;
  double penalty_return_sigma_rad = 0.2;
  /// A start pose the caller knows (a scenario's, as in the thesis's experiments).
  double known_start_sigma_mm = 100.0;
  double known_start_sigma_rad = 0.05;
};

struct LocalizationParams {
  OdometryNoise odometry;
  TeammateParams teammates;
  MovingObjectParams moving_objects;
  TrackParams tracks;
  AssociationParams association;
  HistoryParams history;
  BallParams ball;
  InitialPoseParams initial_poses;

  /// Reads the layout of config/localization.yaml; unknown keys are an error.
  static LocalizationParams from_config(const core::ConfigNode& root);
  /// config_dir/localization.yaml.
  static LocalizationParams load(const std::filesystem::path& config_dir);
};

}  // namespace slat::perception::localization
