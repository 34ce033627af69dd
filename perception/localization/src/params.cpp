#include "slat/perception/localization/params.hpp"

#include "slat/core/angle.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace slat::perception::localization {
namespace {

using core::ConfigNode;

template <class T>
void positive(const ConfigNode& n, std::string_view key, T& value) {
  value = n.get<T>(key, value, core::positive<T>());
}
template <class T>
void non_negative(const ConfigNode& n, std::string_view key, T& value) {
  value = n.get<T>(key, value, core::at_least<T>(T{0}));
}
void probability(const ConfigNode& n, std::string_view key, double& value) {
  value = n.get<double>(key, value, core::in_closed(0.0, 1.0));
}

void read_odometry(const ConfigNode& n, OdometryNoise& p) {
  non_negative(n, "translation_per_sqrt_mm", p.translation_per_sqrt_mm);
  non_negative(n, "rotation_per_sqrt_rad", p.rotation_per_sqrt_rad);
  non_negative(n, "rotation_per_sqrt_mm", p.rotation_per_sqrt_mm);
  positive(n, "translation_per_second_mm", p.translation_per_second_mm);
  positive(n, "rotation_per_second_rad", p.rotation_per_second_rad);
  if (const auto c = n.optional_child("calibration")) {
    p.calibration.enabled = c->get<bool>("enabled", p.calibration.enabled);
    positive(*c, "scale_sigma", p.calibration.scale_sigma);
    positive(*c, "drift_sigma_rad_per_m", p.calibration.drift_sigma_rad_per_m);
    non_negative(*c, "change_per_sqrt_s", p.calibration.change_per_sqrt_s);
  }
}

void read_point_noise(const ConfigNode& n, PointNoise& p) {
  positive(n, "range_base_mm", p.range_base_mm);
  non_negative(n, "range_per_mm2", p.range_per_mm2);
  positive(n, "bearing_rad", p.bearing_rad);
}

void read_teammates(const ConfigNode& n, TeammateParams& p) {
  positive(n, "walk_sigma_mm_per_sqrt_s", p.walk_sigma_mm_per_sqrt_s);
  positive(n, "turn_sigma_rad_per_sqrt_s", p.turn_sigma_rad_per_sqrt_s);
  positive(n, "max_reported_sigma_mm", p.max_reported_sigma_mm);
  positive(n, "reanchor_mahalanobis", p.reanchor_mahalanobis);
  non_negative(n, "lost_message_sigma_mm", p.lost_message_sigma_mm);
}

void read_moving_objects(const ConfigNode& n, MovingObjectParams& p) {
  positive(n, "accel_sigma_mm_s2", p.accel_sigma_mm_s2);
  positive(n, "stationary_sigma_mm_per_sqrt_s", p.stationary_sigma_mm_per_sqrt_s);
  non_negative(n, "switch_rate_per_s", p.switch_rate_per_s);
  probability(n, "initial_moving_probability", p.initial_moving_probability);
  positive(n, "initial_velocity_sigma_mm_s", p.initial_velocity_sigma_mm_s);
  p.min_model_probability = n.get<double>("min_model_probability", p.min_model_probability,
                                          core::in_open(0.0, 0.5));
}

void read_clutter(const ConfigNode& n, GoalClutterZone& z) {
  non_negative(n, "post_radius_mm", z.post_radius_mm);
  non_negative(n, "behind_goal_line_mm", z.behind_goal_line_mm);
  non_negative(n, "beyond_field_mm", z.beyond_field_mm);
}

void read_tracks(const ConfigNode& n, TrackParams& p) {
  p.log_odds_initial = n.get<double>("log_odds_initial", p.log_odds_initial);
  positive(n, "log_odds_hit", p.log_odds_hit);
  positive(n, "log_odds_miss", p.log_odds_miss);
  positive(n, "log_odds_max", p.log_odds_max);
  positive(n, "removal_time_s", p.removal_time_s);
  positive(n, "forget_after_s", p.forget_after_s);
  positive(n, "duplicate_after_s", p.duplicate_after_s);
  p.report_min_log_odds = n.get<double>("report_min_log_odds", p.report_min_log_odds);
  positive(n, "max_position_sigma_mm", p.max_position_sigma_mm);
  positive(n, "max_tracks", p.max_tracks);
  non_negative(n, "new_track_min_distance_mm", p.new_track_min_distance_mm);
  if (const auto c = n.optional_child("clutter")) read_clutter(*c, p.clutter);
  positive(n, "occluder_half_width_mm", p.occluder_half_width_mm);
  non_negative(n, "occlusion_min_depth_mm", p.occlusion_min_depth_mm);
  p.view_half_angle_rad = n.get<double>("view_half_angle_rad", p.view_half_angle_rad,
                                        core::in_open(0.0, core::kPi));
  positive(n, "view_max_range_mm", p.view_max_range_mm);
}

void read_association(const ConfigNode& n, AssociationParams& p) {
  positive(n, "gate", p.gate);
  positive(n, "line_gate", p.line_gate);
  positive(n, "corner_direction_tolerance_rad", p.corner_direction_tolerance_rad);
  positive(n, "line_angle_tolerance_rad", p.line_angle_tolerance_rad);
  non_negative(n, "line_end_margin_mm", p.line_end_margin_mm);
  non_negative(n, "min_range_mm", p.min_range_mm);
  non_negative(n, "min_line_length_mm", p.min_line_length_mm);
  if (const auto c = n.optional_child("line_point_noise")) read_point_noise(*c, p.line_point_noise);
  if (const auto c = n.optional_child("camera_error")) {
    non_negative(*c, "correlation_s", p.camera_error.correlation_s);
    non_negative(*c, "yaw_sigma_rad", p.camera_error.yaw_sigma_rad);
    non_negative(*c, "tilt_sigma_rad", p.camera_error.tilt_sigma_rad);
    positive(*c, "height_mm", p.camera_error.height_mm);
    p.camera_error.max_scale = c->get<double>("max_scale", p.camera_error.max_scale, core::in_closed(1.0, 1000.0));
  }
  p.branch_likelihood_ratio = n.get<double>("branch_likelihood_ratio", p.branch_likelihood_ratio,
                                            core::in_open(0.0, 1.0));
  non_negative(n, "max_branches_per_update", p.max_branches_per_update);
  p.max_hypotheses = n.get<std::size_t>("max_hypotheses", p.max_hypotheses,
                                        core::in_closed<std::size_t>(1, 64));
  p.prune_log_weight = n.get<double>(
      "prune_log_weight", p.prune_log_weight,
      core::satisfies<double>([](const double& v) { return v < 0.0; }, "a negative number"));
  non_negative(n, "merge_distance_mm", p.merge_distance_mm);
  non_negative(n, "merge_angle_rad", p.merge_angle_rad);
  non_negative(n, "unassociated_log_penalty", p.unassociated_log_penalty);
  positive(n, "lost_keyframes", p.lost_keyframes);
  positive(n, "lost_min_measurements", p.lost_min_measurements);
  p.lost_association_ratio = n.get<double>("lost_association_ratio", p.lost_association_ratio,
                                           core::in_open(0.0, 1.0));
  if (const auto c = n.optional_child("map_clutter")) read_clutter(*c, p.map_clutter);
  positive(n, "relocalize_sigma_mm", p.relocalize_sigma_mm);
  positive(n, "relocalize_sigma_rad", p.relocalize_sigma_rad);
}

void read_history(const ConfigNode& n, HistoryParams& p) {
  positive(n, "duration_s", p.duration_s);
  positive(n, "snapshot_period_s", p.snapshot_period_s);
  if (p.snapshot_period_s > p.duration_s) {
    n.fail("snapshot_period_s", "expected at most duration_s (" + std::to_string(p.duration_s) + ")");
  }
}

void read_own_kick(const ConfigNode& n, BallParams::OwnKick& p) {
  positive(n, "speed_mm_s", p.speed_mm_s);
  positive(n, "speed_sigma_mm_s", p.speed_sigma_mm_s);
  positive(n, "direction_sigma_deg", p.direction_sigma_deg);
  non_negative(n, "ahead_min_mm", p.ahead_min_mm);
  positive(n, "ahead_max_mm", p.ahead_max_mm);
  if (p.ahead_max_mm <= p.ahead_min_mm) {
    n.fail("ahead_max_mm", "expected more than ahead_min_mm (" + std::to_string(p.ahead_min_mm) + ")");
  }
  positive(n, "across_mm", p.across_mm);
  non_negative(n, "foot_offset_mm", p.foot_offset_mm);
}

void read_ball(const ConfigNode& n, BallParams& p) {
  non_negative(n, "friction_deceleration_mm_s2", p.friction_deceleration_mm_s2);
  positive(n, "accel_sigma_mm_s2", p.accel_sigma_mm_s2);
  positive(n, "initial_velocity_sigma_mm_s", p.initial_velocity_sigma_mm_s);
  positive(n, "gate", p.gate);
  positive(n, "reset_after_misses", p.reset_after_misses);
  positive(n, "max_speed_mm_s", p.max_speed_mm_s);
  positive(n, "history_s", p.history_s);
  positive(n, "rest_sigma_mm_per_sqrt_s", p.rest_sigma_mm_per_sqrt_s);
  non_negative(n, "min_rolling_speed_mm_s", p.min_rolling_speed_mm_s);
  positive(n, "rolling_chi2", p.rolling_chi2);
  probability(n, "edge_restitution", p.edge_restitution);
  if (const auto k = n.optional_child("own_kick")) read_own_kick(*k, p.own_kick);
}

void read_initial_poses(const ConfigNode& n, InitialPoseParams& p) {
  p.sideline_x_mm = n.get<std::vector<double>>(
      "sideline_x_mm", p.sideline_x_mm,
      core::satisfies<std::vector<double>>(
          [](const std::vector<double>& xs) { return !xs.empty() && xs.size() <= 8; },
          "a sequence of 1 to 8 numbers"));
  positive(n, "sideline_sigma_x_mm", p.sideline_sigma_x_mm);
  positive(n, "sideline_sigma_y_mm", p.sideline_sigma_y_mm);
  positive(n, "sideline_sigma_rad", p.sideline_sigma_rad);
  if (n.has("kickoff")) {
    const auto rows = n.get<std::vector<std::vector<double>>>(
        "kickoff", {},
        core::satisfies<std::vector<std::vector<double>>>(
            [](const std::vector<std::vector<double>>& v) {
              if (v.empty() || v.size() > 7) return false;
              for (const auto& r : v) {
                if (r.size() != 3) return false;
              }
              return true;
            },
            "a sequence of 1 to 7 [x_mm, y_mm, heading_deg] triples"));
    p.kickoff.clear();
    for (const auto& r : rows) p.kickoff.push_back({r[0], r[1], core::deg_to_rad(r[2])});
  }
  positive(n, "kickoff_sigma_mm", p.kickoff_sigma_mm);
  positive(n, "kickoff_sigma_rad", p.kickoff_sigma_rad);
  p.penalty_return_x_mm = n.get<double>("penalty_return_x_mm", p.penalty_return_x_mm);
  positive(n, "penalty_return_sigma_mm", p.penalty_return_sigma_mm);
  positive(n, "penalty_return_sigma_rad", p.penalty_return_sigma_rad);
  positive(n, "known_start_sigma_mm", p.known_start_sigma_mm);
  positive(n, "known_start_sigma_rad", p.known_start_sigma_rad);
}

}  // namespace

OdometrySigma odometry_sigma(const OdometryNoise& n, const core::OdometryDelta& delta, double dt_s) {
  const double d = std::hypot(delta.x(), delta.y());
  const double turned = std::abs(delta.theta());
  const double dt = std::max(dt_s, 0.0);
  const auto square = [](double v) { return v * v; };
  return {std::sqrt(square(n.translation_per_sqrt_mm) * d + square(n.translation_per_second_mm) * dt),
          std::sqrt(square(n.rotation_per_sqrt_rad) * turned + square(n.rotation_per_sqrt_mm) * d +
                    square(n.rotation_per_second_rad) * dt)};
}

LocalizationParams LocalizationParams::from_config(const ConfigNode& root) {
  LocalizationParams p;
  root.read_section("odometry", p.odometry, read_odometry);
  root.read_section("teammates", p.teammates, read_teammates);
  root.read_section("moving_objects", p.moving_objects, read_moving_objects);
  root.read_section("tracks", p.tracks, read_tracks);
  root.read_section("association", p.association, read_association);
  root.read_section("history", p.history, read_history);
  root.read_section("ball", p.ball, read_ball);
  root.read_section("initial_poses", p.initial_poses, read_initial_poses);
  root.check_no_unknown_keys();
  return p;
}

LocalizationParams LocalizationParams::load(const std::filesystem::path& config_dir) {
  return from_config(core::load_config(config_dir, "localization.yaml"));
}

}  // namespace slat::perception::localization
