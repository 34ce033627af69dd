#include "slat/perception/detection/params.hpp"

#include "slat/core/field.hpp"

#include <string>

namespace slat::perception::detection {
namespace {

using core::ConfigNode;

/// Overwrites value with key's value if the section has it (positive numbers
/// unless told otherwise).
template <class T>
void read(const ConfigNode& section, std::string_view key, T& value) {
  value = section.get<T>(key, value, core::positive<T>());
}
template <class T>
void read_any(const ConfigNode& section, std::string_view key, T& value) {
  value = section.get<T>(key, value);
}

void read_noise(const ConfigNode& n, MeasurementNoise& p) {
  read(n, "range_base_mm", p.range_base_mm);
  read_any(n, "range_per_mm2", p.range_per_mm2);
  read_any(n, "bearing_base_rad", p.bearing_base_rad);
  read_any(n, "pixel_sigma_px", p.pixel_sigma_px);
}

void read_color(const ConfigNode& n, ColorParams& p) {
  read(n, "white_y_min", p.white_y_min);
  read(n, "white_chroma_max", p.white_chroma_max);
  read(n, "black_y_max", p.black_y_max);
  read(n, "black_chroma_max", p.black_chroma_max);
  read(n, "field_u_max", p.field_u_max);
  read(n, "field_v_max", p.field_v_max);
}

void read_lines(const ConfigNode& n, LineParams& p) {
  read(n, "hough_theta_step_rad", p.hough_theta_step_rad);
  read(n, "hough_rho_step_mm", p.hough_rho_step_mm);
  read(n, "max_range_mm", p.max_range_mm);
  read(n, "min_support", p.min_support);
  read(n, "inlier_base_mm", p.inlier_base_mm);
  read_any(n, "inlier_per_mm2", p.inlier_per_mm2);
  read(n, "max_gap_base_mm", p.max_gap_base_mm);
  read_any(n, "max_gap_per_mm", p.max_gap_per_mm);
  read(n, "min_length_mm", p.min_length_mm);
  read(n, "merge_angle_rad", p.merge_angle_rad);
  read(n, "merge_distance_mm", p.merge_distance_mm);
  read(n, "max_lines", p.max_lines);
}

void read_circle(const ConfigNode& n, CircleParams& p) {
  read(n, "radius_mm", p.radius_mm);
  read(n, "iterations", p.iterations);
  read(n, "min_support", p.min_support);
  read(n, "inlier_base_mm", p.inlier_base_mm);
  read_any(n, "inlier_per_mm2", p.inlier_per_mm2);
  read(n, "min_coverage_rad", p.min_coverage_rad);
  read(n, "coverage_bin_rad", p.coverage_bin_rad);
  read(n, "long_line_mm", p.long_line_mm);
  read(n, "run_gap_spacings", p.run_gap_spacings);
  read(n, "run_gap_min_mm", p.run_gap_min_mm);
  read(n, "max_range_mm", p.max_range_mm);
  read_any(n, "seed", p.seed);
}

void read_corners(const ConfigNode& n, CornerParams& p) {
  read(n, "max_angle_error_rad", p.max_angle_error_rad);
  read(n, "end_tolerance_mm", p.end_tolerance_mm);
  read(n, "max_extension_mm", p.max_extension_mm);
}

void read_mark(const ConfigNode& n, PenaltyMarkParams& p) {
  read(n, "size_mm", p.size_mm);
  read(n, "min_distance_to_line_mm", p.min_distance_to_line_mm);
  read(n, "min_white_share", p.min_white_share);
  read(n, "max_ring_white_share", p.max_ring_white_share);
  read(n, "min_ring_field_share", p.min_ring_field_share);
  read(n, "max_black_share", p.max_black_share);
  read(n, "max_range_mm", p.max_range_mm);
}

void read_post(const ConfigNode& n, GoalPostParams& p) {
  read(n, "diameter_mm", p.diameter_mm);
  read(n, "min_width_ratio", p.min_width_ratio);
  read(n, "max_width_ratio", p.max_width_ratio);
  read(n, "max_column_width_ratio", p.max_column_width_ratio);
  read(n, "min_white_share", p.min_white_share);
  read(n, "min_rise_mm", p.min_rise_mm);
  read(n, "max_field_gap_mm", p.max_field_gap_mm);
  read(n, "max_range_mm", p.max_range_mm);
  read(n, "white_y_min", p.white_y_min);
  read(n, "edge_probe_px", p.edge_probe_px);
  read(n, "edge_window_px", p.edge_window_px);
  read(n, "edge_white_y_min", p.edge_white_y_min);
  read(n, "edge_min_rise_mm", p.edge_min_rise_mm);
  read(n, "edge_foot_px", p.edge_foot_px);
  read(n, "edge_candidate_gap_px", p.edge_candidate_gap_px);
}

void read_robots(const ConfigNode& n, RobotParams& p) {
  read(n, "height_mm", p.height_mm);
  read(n, "min_height_ratio", p.min_height_ratio);
  read(n, "max_height_ratio", p.max_height_ratio);
  read(n, "min_width_mm", p.min_width_mm);
  read(n, "max_width_mm", p.max_width_mm);
  read(n, "split_width_mm", p.split_width_mm);
  read(n, "on_marking_mm", p.on_marking_mm);
  read(n, "shell_y_min", p.shell_y_min);
  read(n, "min_shell_share", p.min_shell_share);
  read(n, "min_white_share", p.min_white_share);
  read(n, "max_black_share", p.max_black_share);
  read_any(n, "min_score", p.min_score);
  read_any(n, "min_green_below", p.min_green_below);
  read(n, "max_range_mm", p.max_range_mm);
  read_any(n, "foot_offset_mm", p.foot_offset_mm);
  p.jerseys = n.get<std::vector<std::vector<int>>>(
      "jerseys", p.jerseys,
      core::satisfies<std::vector<std::vector<int>>>(
          [](const std::vector<std::vector<int>>& js) {
            for (const auto& j : js) {
              if (j.size() != 2 || j[0] < 0 || j[0] > 255 || j[1] < 0 || j[1] > 255) return false;
            }
            return true;
          },
          "a sequence of [U, V] pairs in [0,255]"));
  read(n, "jersey_chroma_tolerance", p.jersey_chroma_tolerance);
  read_any(n, "min_jersey_share", p.min_jersey_share);
}

void read_ball(const ConfigNode& n, BallParams& p) {
  read(n, "radius_mm", p.radius_mm);
  read(n, "min_radius_ratio", p.min_radius_ratio);
  read(n, "max_radius_ratio", p.max_radius_ratio);
  read_any(n, "min_black_share", p.min_black_share);
  read_any(n, "min_white_share", p.min_white_share);
  read(n, "max_range_mm", p.max_range_mm);
  read(n, "box_fit_log_ratio", p.box_fit_log_ratio);
  read(n, "max_search_ratio", p.max_search_ratio);
  p.image_white_y_min = n.get<int>("image_white_y_min", p.image_white_y_min, core::in_closed(0, 255));
  p.image_chroma_max = n.get<int>("image_chroma_max", p.image_chroma_max, core::in_closed(0, 127));
  p.image_white_of_bright = n.get<double>("image_white_of_bright", p.image_white_of_bright, core::in_closed(0.0, 1.0));
  p.image_black_of_bright = n.get<double>("image_black_of_bright", p.image_black_of_bright, core::in_closed(0.0, 1.0));
  const auto share = core::in_closed(0.0, 1.0);
  p.min_image_white_share = n.get<double>("min_image_white_share", p.min_image_white_share, share);
  p.min_image_black_share = n.get<double>("min_image_black_share", p.min_image_black_share, share);
  p.max_image_field_share = n.get<double>("max_image_field_share", p.max_image_field_share, share);
  p.min_carpet_below_share = n.get<double>("min_carpet_below_share", p.min_carpet_below_share, share);
  if (p.image_black_of_bright >= p.image_white_of_bright) {
    n.fail("image_black_of_bright", "must be below image_white_of_bright (" + std::to_string(p.image_white_of_bright) + ")");
  }
  if (p.max_search_ratio < p.max_radius_ratio) {
    n.fail("max_search_ratio", "must be at least max_radius_ratio (" + std::to_string(p.max_radius_ratio) + ")");
  }
}


}  // namespace

DetectionParams DetectionParams::from_config(const ConfigNode& root) {
  DetectionParams p;
  root.read_section("color", p.color, read_color);
  root.read_section("lines", p.lines, read_lines);
  root.read_section("circle", p.circle, read_circle);
  root.read_section("corners", p.corners, read_corners);
  root.read_section("penalty_mark", p.penalty_mark, read_mark);
  root.read_section("goal_post", p.goal_post, read_post);
  root.read_section("robots", p.robots, read_robots);
  root.read_section("ball", p.ball, read_ball);
  root.read_section("line_noise", p.line_noise, read_noise);
  root.read_section("landmark_noise", p.landmark_noise, read_noise);
  root.read_section("robot_noise", p.robot_noise, read_noise);
  root.read_section("ball_noise", p.ball_noise, read_noise);
  root.check_no_unknown_keys();
  return p;
}

DetectionParams DetectionParams::load(const std::filesystem::path& config_dir) {
  DetectionParams p = from_config(core::load_config(config_dir, "detection.yaml"));
  // The goal's height is the field's, not detection's to set.
  p.goal_post.goal_height_mm = core::FieldModel::load(config_dir).dimensions().goal_height;
  return p;
}

}  // namespace slat::perception::detection
