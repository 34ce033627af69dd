#pragma once
// Parameters of object detection, one struct per detector, read from
// config/detection.yaml (every key optional; the defaults are the shipped
// values, tuned on the sim's renders). Lengths in mm, angles in rad, pixels
// of a 640x480 frame.
#include "slat/core/config.hpp"

#include <cstdint>
#include <filesystem>
#include <vector>

namespace slat::perception::detection {

/// How a measurement's uncertainty grows with distance r (mm):
///   sigma_range   = range_base_mm + range_per_mm2 * r^2
///   sigma_bearing = bearing_base_rad + pixel_sigma_px / fx
/// The r^2 term is the ground-plane error of a pixel error (a pixel at
/// distance r covers r^2 / (h f) mm on the ground for a camera at height h).
struct MeasurementNoise {
  double range_base_mm = 40.0;
  double range_per_mm2 = 8e-6;  // 2 px at h ~ 460 mm, f ~ 560 px
  double bearing_base_rad = 0.02;
  double pixel_sigma_px = 2.0;
};

/// Colour classes of single YUV pixels (for verifying detections in the image).
struct ColorParams {
  int white_y_min = 165;
  int white_chroma_max = 24;  // |U - 128| and |V - 128|
  int black_y_max = 70;
  int black_chroma_max = 30;
  int field_u_max = 120;  // the carpet's green: U and V below neutral
  int field_v_max = 127;
};

struct LineParams {
  double hough_theta_step_rad = 0.0349;  // 2 degrees
  double hough_rho_step_mm = 40.0;
  double max_range_mm = 7000.0;          // points farther away are too imprecise
  std::uint32_t min_support = 8;         // points on a line
  double inlier_base_mm = 40.0;          // tolerance = base + per_mm2 * r^2
  double inlier_per_mm2 = 4e-6;
  double max_gap_base_mm = 500.0;        // a line splits at a gap of base + per_mm * r
  double max_gap_per_mm = 0.25;
  double min_length_mm = 300.0;
  double merge_angle_rad = 0.087;  // 5 degrees
  double merge_distance_mm = 120.0;
  std::uint32_t max_lines = 12;
};

struct CircleParams {
  double radius_mm = 750.0;  // from the field model (centre_circle.diameter / 2)
  std::uint32_t iterations = 120;
  std::uint32_t min_support = 10;
  double inlier_base_mm = 40.0;
  double inlier_per_mm2 = 4e-6;
  double min_coverage_rad = 1.2;  // angular span of occupied bins (~70 degrees)
  double coverage_bin_rad = 0.1745;  // 10 degrees
  double long_line_mm = 1100.0;      // inliers on longer lines do not count for a circle, unless their run bends like it
  // A line's points are judged in runs split at gaps wider than this many
  // times their median spacing, and at least run_gap_min_mm.
  double run_gap_spacings = 8.0;
  double run_gap_min_mm = 150.0;
  double max_range_mm = 6000.0;
  std::uint32_t seed = 7;
};

struct CornerParams {
  double max_angle_error_rad = 0.26;  // 15 degrees from perpendicular
  double end_tolerance_mm = 250.0;    // a line "ends" at the junction within this
  double max_extension_mm = 400.0;    // the junction may lie this far beyond a segment's end
};

struct PenaltyMarkParams {
  double size_mm = 100.0;
  double min_distance_to_line_mm = 250.0;
  double min_white_share = 0.35;  // of the mark's projected box
  double max_ring_white_share = 0.06;  // of a ring out to 2.5x the size around it
  double min_ring_field_share = 0.75;  // the ring is carpet
  double max_black_share = 0.01;  // of the outer box (and 3 px at least): black that is not carpet, a ball's patches
  double max_range_mm = 5000.0;
};

struct GoalPostParams {
  double diameter_mm = 100.0;
  double min_width_ratio = 0.5;  // image width / expected width
  double max_width_ratio = 2.5;
  double max_column_width_ratio = 1.6;  // of the white run around the post's column, over its rise
  double min_white_share = 0.3;   // of the candidate region (posts, bar and net)
  double max_range_mm = 6000.0;   // farther foot points are too imprecise
  double min_rise_mm = 680.0;     // the white column reaches this high (robots are 575 mm)
  double max_field_gap_mm = 100.0;  // field green this near in front of the foot (not a wall beyond the carpet)
  double goal_height_mm = 800.0;     // where a post ends (load() takes field.yaml's goal.height)
  int white_y_min = 175;          // posts in shade too
  int edge_probe_px = 4;          // a post at the carpet's edge is white this far above the boundary
  int edge_window_px = 30;        // and its runs are looked for this far above that
  int edge_candidate_gap_px = 8;  // a candidate whose top is this near the boundary holds what rises above it
  double edge_foot_px = 12.0;        // its foot is this near the boundary
  double edge_min_rise_mm = 600.0;  // a hall's goal may be lower than the SPL's
  /// Whether rises and ends_at_goal_height also ask the column to be
  /// narrow; set by detection for posts at the carpet's edge, not read.
  bool narrow_column = false;
  int edge_white_y_min = 140;     // its white (shaded, against a hall; white_y_min: against the sim's walls)
};

struct RobotParams {
  double height_mm = 575.0;
  double min_height_ratio = 0.55;  // box height / expected height at the foot's distance
  double max_height_ratio = 1.5;
  double min_width_mm = 100.0;
  double max_width_mm = 650.0;
  /// A region wider than this on the ground (at its foot) may hold robots
  /// one behind another: it is split by the rows their feet stand on. Less
  /// than a NAO's shoulders: a robot mostly hidden behind a nearer one
  /// widens the region by little (the parts are checked like any region,
  /// and a part that is the nearer robot again is a duplicate).
  double split_width_mm = 250.0;
  /// A robot standing on a field line or the centre circle reaches down
  /// through it in the image: pixels whose ground point lies within this of
  /// a detected marking's middle (half the 50 mm line and a margin; plus a
  /// pixel's footprint far away) are not its feet.
  double on_marking_mm = 45.0;
  /// The shell: pixels at least this bright and as neutral as
  /// color.white_chroma_max, at least this share of the box (measured in
  /// the image; shaded faces are darker than the colour table's white).
  int shell_y_min = 140;
  double min_shell_share = 0.3;
  /// Without an image: the candidate's white share instead.
  double min_white_share = 0.2;
  double max_black_share = 0.35;
  double min_score = 0.5;
  double min_green_below = 0.3;  // share of carpet just below the box: the feet stand on the field
  double max_range_mm = 7000.0;
  double foot_offset_mm = 115.0;  // the foot point is the nearest edge of the feet, the robot's centre is behind it
  /// Jersey colours (U, V) of team t at jerseys[t - 1]; team 1 blue, team 2 red in the sim.
  std::vector<std::vector<int>> jerseys{{188, 100}, {104, 216}};
  int jersey_chroma_tolerance = 28;
  double min_jersey_share = 0.02;  // of the box's pixels
};

struct BallParams {
  double radius_mm = 50.0;
  double min_radius_ratio = 0.6;  // box radius / expected radius at the distance
  double max_radius_ratio = 1.6;
  double min_black_share = 0.08;  // of the candidate's cells, without the image (with it: min_image_*)
  double min_white_share = 0.25;
  double max_range_mm = 6000.0;
  /// A box whose size and aspect are within this |log ratio| of a ball's
  /// (and that does not reach the boundary) gives the centre; any other is
  /// refined by the ball's black patches.
  double box_fit_log_ratio = 0.15;
  /// With the image: a box up to this many times a ball's size, or not of
  /// a ball's shape, may hold a ball beside something else (a line, the
  /// carpet's sunlit edge); its black patches (by the colour test: a real
  /// ball's grey patches in sunlight are not found so) say where.
  double max_search_ratio = 3.0;
  /// The ball's look in the image, in a disk of 0.9 radii around the
  /// centre (these replace the candidate's colour-table shares): little
  /// carpet, and among the neutral pixels that are not carpet the ball's
  /// white and its black patches, by their Y against the disk's brightest
  /// tenth. Not the colour table's classes: a real camera's white balance
  /// and exposure make a sunlit ball's white warm (U ~101, V ~141, Y
  /// 150-190 on the shared NAO v6 images) and its patches grey (Y ~100
  /// beside a white of 230).
  int image_white_y_min = 130;          // the brightest tenth at least this
  int image_chroma_max = 32;            // |U - 128| and |V - 128| of the ball's pixels
  double image_white_of_bright = 0.8;   // white: Y at least this share of the brightest tenth's
  double image_black_of_bright = 0.55;  // black: Y at most this share of it
  double min_image_white_share = 0.12;  // of the disk's pixels
  double min_image_black_share = 0.06;
  double max_image_field_share = 0.45;
  /// A ball lies on the carpet: of the band just below it (the ground in
  /// front of it), at least this share is carpet. A robot's dark shorts in
  /// front of a goal's white net have its white legs below them.
  double min_carpet_below_share = 0.2;
};

struct DetectionParams {
  ColorParams color;
  LineParams lines;
  CircleParams circle;
  CornerParams corners;
  PenaltyMarkParams penalty_mark;
  GoalPostParams goal_post;
  RobotParams robots;
  BallParams ball;
  MeasurementNoise line_noise;
  MeasurementNoise landmark_noise;
  MeasurementNoise robot_noise;
  MeasurementNoise ball_noise;

  /// Reads the layout of config/detection.yaml; unknown keys are an error.
  static DetectionParams from_config(const core::ConfigNode& root);
  /// config_dir/detection.yaml.
  static DetectionParams load(const std::filesystem::path& config_dir);
};

}  // namespace slat::perception::detection
