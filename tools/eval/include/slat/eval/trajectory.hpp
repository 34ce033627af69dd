#pragma once
// Trajectory metrics as the TUM RGB-D benchmark tools (and evo) define them:
// absolute trajectory error (ATE) and relative pose error (RPE) between a
// ground-truth and an estimated trajectory in TUM format
// ("t x y z qx qy qz qw", metres), associated by time stamp. The poses here
// are planar (field frame: x, y, heading); z and roll/pitch are ignored on
// reading, as every slat trajectory is on the field plane.
#include <Eigen/Geometry>

#include <filesystem>
#include <optional>
#include <string_view>
#include <utility>
#include <vector>

namespace slat::eval {

struct StampedPose {
  double t_s = 0;
  double x_mm = 0;
  double y_mm = 0;
  double theta_rad = 0;
};
using Trajectory = std::vector<StampedPose>;

/// Reads a TUM file (comments with '#', blank lines skipped). Throws
/// std::runtime_error naming file:line on a malformed line.
Trajectory read_tum(const std::filesystem::path& file);
Trajectory parse_tum(std::string_view text, std::string_view source);

/// Pairs of (truth, estimate) indices whose stamps differ by at most
/// max_difference_s, one to one, the closest first (TUM's associate.py).
std::vector<std::pair<std::size_t, std::size_t>> associate(const Trajectory& truth, const Trajectory& estimate,
                                                           double max_difference_s = 0.02);

enum class Alignment { none, se2, se3 };
Alignment parse_alignment(std::string_view name);  // throws std::invalid_argument

struct ErrorStats {
  std::size_t count = 0;
  double rmse = 0;
  double mean = 0;
  double median = 0;
  double max = 0;
};
ErrorStats error_stats(std::vector<double> errors);

struct AteResult {
  ErrorStats position_mm;
  ErrorStats heading_rad;  // |angle difference| after the alignment's rotation
  Eigen::Isometry3d alignment = Eigen::Isometry3d::Identity();  // applied to the estimate (mm)
};

/// ATE over the associated pairs. With an alignment, the rigid transform that
/// best maps the estimate's positions onto the truth's (Horn / Umeyama, no
/// scale; se2 in the plane, se3 in space) is applied first. Throws
/// std::invalid_argument when fewer than 2 pairs associate.
AteResult ate(const Trajectory& truth, const Trajectory& estimate, Alignment alignment = Alignment::none,
              double max_difference_s = 0.02);

struct RpeResult {
  ErrorStats translation_mm;
  ErrorStats rotation_rad;
};

/// RPE over pose pairs delta_s apart (TUM's evaluate_rpe with a fixed time
/// delta): for associated i, j with t_j - t_i closest to delta_s (and within
/// max_difference_s of it), E = (Q_i^-1 Q_j)^-1 (P_i^-1 P_j) with Q the
/// truth and P the estimate.
RpeResult rpe(const Trajectory& truth, const Trajectory& estimate, double delta_s = 1.0,
              double max_difference_s = 0.02);

/// The truth's pose at t, interpolated linearly (heading along the shorter
/// arc); nullopt outside the trajectory or across a gap over max_gap_s.
std::optional<StampedPose> pose_at(const Trajectory& trajectory, double t_s, double max_gap_s = 0.1);

}  // namespace slat::eval
