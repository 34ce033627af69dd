#pragma once
// A pose from a single frame, with no prior beyond an area of the field (a
// field half): the Localizer's update run from a grid of guesses over the
// area, each scored by how many of the frame's measurements it explains and
// then how well (mean NIS), and the best few refined by a second update.
// For the real images of the dataset, and for a robot that knows nothing.
#include "slat/perception/localization/localizer.hpp"

#include <optional>
#include <vector>

namespace slat::perception::localization {

struct OneFrameSearch {
  core::FieldRect area{0.0, 4500.0, -3000.0, 3000.0};  // where the robot may stand (the opponent half)
  double heading_rad = 0.0;             // the headings searched: this one
  double heading_half_range_rad = core::kPi;  // and this far either side (pi: all)
  double grid_mm = 500.0;
  double grid_rad = core::kPi / 8.0;
  std::size_t refined = 8;  // best guesses given a second update
};

struct OneFramePose {
  core::RobotPose pose;
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Identity();
  std::uint32_t associated = 0;    // measurements it explains
  std::uint32_t unassociated = 0;  // and does not
  double nis_per_dof = 0.0;
};

/// The refined guesses that explain at least two measurements, best first,
/// each at least half a grid step (in position or heading) from the better
/// ones: the frame's distinct explanations (a view of one corner and a line
/// has several).
std::vector<OneFramePose> poses_from_one_frame(const LocalizationParams& params, const core::FieldModel& field,
                                               const Detections& detections, const ViewCone& view,
                                               const OneFrameSearch& search = {});

/// The best of poses_from_one_frame; nullopt when no guess explains at
/// least two measurements.
std::optional<OneFramePose> pose_from_one_frame(const LocalizationParams& params, const core::FieldModel& field,
                                                const Detections& detections, const ViewCone& view,
                                                const OneFrameSearch& search = {});

}  // namespace slat::perception::localization
