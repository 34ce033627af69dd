#include "slat/perception/localization/pose_from_one_frame.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace slat::perception::localization {
namespace {

/// One update of a fresh filter from `guess`; the own player number and
/// jersey do not matter for map measurements.
OneFramePose update_from(const LocalizationParams& params, const core::FieldModel& field, const Detections& d,
                         const ViewCone& view, const PoseGuess& guess) {
  Localizer localizer(params, field, 1, 0);
  constexpr core::Nanoseconds kStamp = 1'000'000;
  localizer.reset({guess}, kStamp);
  localizer.update_keyframe(kStamp, d, view);
  const Hypothesis& h = localizer.best();
  OneFramePose out;
  out.pose = h.ekf.robot_pose(0);
  out.covariance = h.ekf.robot_covariance(0);
  out.associated = h.tally.associated;
  out.unassociated = h.tally.unassociated;
  out.nis_per_dof = h.tally.dof_sum > 0 ? h.tally.nis_sum / h.tally.dof_sum : 0.0;
  return out;
}

/// More measurements explained wins; then the better fit.
bool better(const OneFramePose& a, const OneFramePose& b) {
  if (a.associated != b.associated) return a.associated > b.associated;
  return a.nis_per_dof < b.nis_per_dof;
}

}  // namespace

std::vector<OneFramePose> poses_from_one_frame(const LocalizationParams& params, const core::FieldModel& field,
                                               const Detections& detections, const ViewCone& view,
                                               const OneFrameSearch& search) {
  LocalizationParams p = params;
  p.association.max_branches_per_update = 0;  // one association per guess: the grid is the search
  // A guess's filter never relocalizes (that would search again, from within the search).
  p.association.lost_keyframes = std::numeric_limits<std::size_t>::max();
  // A guess's spread covers its grid cell, so that a pose between grid
  // points is still within the gates.
  const Eigen::Matrix3d cell = pose_covariance(search.grid_mm, search.grid_mm, search.grid_rad);
  std::vector<OneFramePose> found;
  const auto& a = search.area;
  // All around: n headings a step apart; a window: both its ends and
  // steps of at most grid_rad between them.
  const bool all_around = search.heading_half_range_rad >= core::kPi - 1e-9;
  const double span = all_around ? 2.0 * core::kPi : 2.0 * search.heading_half_range_rad;
  const int steps = std::max(1, static_cast<int>(std::ceil(span / search.grid_rad - 1e-9)));
  const int headings = all_around ? steps : steps + 1;
  const double first = all_around ? -core::kPi : -search.heading_half_range_rad;
  for (double x = a.x_min + search.grid_mm / 2; x < a.x_max; x += search.grid_mm) {
    for (double y = a.y_min + search.grid_mm / 2; y < a.y_max; y += search.grid_mm) {
      for (int k = 0; k < headings; ++k) {
        const double dt = first + span * static_cast<double>(k) / static_cast<double>(steps);
        const core::RobotPose guess(x, y, core::normalize_angle(search.heading_rad + dt));
        const OneFramePose f = update_from(p, field, detections, view, {guess, cell});
        if (a.contains(f.pose.position())) found.push_back(f);
      }
    }
  }
  const std::size_t keep = std::min(search.refined, found.size());
  std::partial_sort(found.begin(), found.begin() + static_cast<std::ptrdiff_t>(keep), found.end(), better);
  found.resize(keep);
  // The second update starts where the first one ended, with a spread of a
  // few of its sigmas: the associations it makes there are the final ones.
  std::vector<OneFramePose> refined;
  for (const auto& f : found) {
    const OneFramePose r = update_from(p, field, detections, view, {f.pose, 4.0 * f.covariance});
    if (r.associated >= 2) refined.push_back(r);
  }
  std::sort(refined.begin(), refined.end(), better);
  std::vector<OneFramePose> distinct;
  for (const auto& r : refined) {
    const bool seen = std::any_of(distinct.begin(), distinct.end(), [&](const OneFramePose& d) {
      return core::distance(d.pose.position(), r.pose.position()) < search.grid_mm / 2 &&
             std::abs(core::angle_difference(d.pose.theta(), r.pose.theta())) < search.grid_rad / 2;
    });
    if (!seen) distinct.push_back(r);
  }
  return distinct;
}

std::optional<OneFramePose> pose_from_one_frame(const LocalizationParams& params, const core::FieldModel& field,
                                                const Detections& detections, const ViewCone& view,
                                                const OneFrameSearch& search) {
  const auto all = poses_from_one_frame(params, field, detections, view, search);
  if (all.empty()) return std::nullopt;
  return all.front();
}

}  // namespace slat::perception::localization
