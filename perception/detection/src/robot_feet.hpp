#pragma once
// Where a robot's feet are in the image (robot_feet.cpp), for robots.cpp.
#include "objects.hpp"

#include <optional>
#include <span>
#include <vector>

namespace slat::perception::detection::internal {

/// The row where the robot meets the carpet: from the region's bottom down
/// while the box's middle columns still show no carpet (a segmentation may
/// cut a robot short at its white shins, or split off its feet), and no
/// ball's black patch (a ball in front hides the feet; through it, the feet
/// were found at the ball's bottom, 13 % too near). nullopt if that runs out
/// of the image (the feet are not in view).
std::optional<int> foot_row(const MovingObjectCandidate& c, const YuyvView& image, const DetectionParams& params);

/// The field markings this frame's detection found, on the ground: a robot
/// standing on one reaches down through it in the image (the colour table
/// calls a line white, as it calls a NAO's feet).
struct Markings {
  std::span<const DetectedLine> lines;
  std::optional<RobotPoint> circle_centre;
  double circle_radius_mm = 0.0;
  bool empty() const { return lines.empty() && !circle_centre; }
};

Markings markings_of(const Detections& found, const DetectionParams& params);

/// Where the feet are seen, in the image.
struct Feet {
  int v;     // the row where the robot meets the carpet
  double u;  // the foot column
};

/// The feet of a robot whose region reaches down through a field marking it
/// stands on: the foot row moves up by as much as the marking took of the
/// middle columns, the foot column to the middle of the columns that reach
/// that low. Without a marking there, the region's own foot.
Feet feet_above_markings(const MovingObjectCandidate& c, int foot_v, const core::CameraModel& camera,
                         const YuyvView& image, const Markings& markings, const DetectionParams& params);

/// A region of several robots, one behind the other, meets the carpet at
/// different rows: the nearer robot's feet lower in the image. Its columns
/// grouped by that row, every group as wide as a robot at its own distance
/// is a candidate of its own (the region's foot column finds only the
/// nearest robot). Empty when the region stands on one row.
std::vector<MovingObjectCandidate> split_by_feet(const MovingObjectCandidate& c, const core::CameraModel& camera,
                                                 const YuyvView& image, const DetectionParams& params);

}  // namespace slat::perception::detection::internal
