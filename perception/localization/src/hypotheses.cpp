#include "slat/perception/localization/hypotheses.hpp"

#include "slat/core/angle.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace slat::perception::localization {

namespace {

double log_add(double a, double b) {
  const double m = std::max(a, b);
  return m + std::log(std::exp(a - m) + std::exp(b - m));
}

}  // namespace

int Hypothesis::slot_of(int player) const {
  const auto it = std::find(players.begin(), players.end(), player);
  return it == players.end() ? -1 : static_cast<int>(it - players.begin());
}

void manage_hypotheses(std::vector<Hypothesis>& hs, const AssociationParams& ap) {
  std::sort(hs.begin(), hs.end(), [](const Hypothesis& a, const Hypothesis& b) { return a.log_weight > b.log_weight; });
  const double top = hs.front().log_weight;
  for (auto& h : hs) h.log_weight -= top;
  std::erase_if(hs, [&](const Hypothesis& h) { return h.log_weight < ap.prune_log_weight; });
  // Merge hypotheses whose own poses agree: the better one stays and takes
  // the other's weight (their tracks may differ; keeping the better one's
  // whole state avoids averaging over different associations).
  for (std::size_t i = 0; i < hs.size(); ++i) {
    const core::RobotPose a = hs[i].ekf.robot_pose(0);
    for (std::size_t j = hs.size(); j-- > i + 1;) {
      const core::RobotPose b = hs[j].ekf.robot_pose(0);
      if (core::distance(a.position(), b.position()) <= ap.merge_distance_mm &&
          std::abs(core::angle_difference(a.theta(), b.theta())) <= ap.merge_angle_rad &&
          hs[i].players == hs[j].players) {
        hs[i].log_weight = log_add(hs[i].log_weight, hs[j].log_weight);
        hs.erase(hs.begin() + static_cast<std::ptrdiff_t>(j));
      }
    }
  }
  if (hs.size() > ap.max_hypotheses) hs.resize(ap.max_hypotheses);
  std::sort(hs.begin(), hs.end(), [](const Hypothesis& a, const Hypothesis& b) { return a.log_weight > b.log_weight; });
  const double best_weight = hs.front().log_weight;
  for (auto& h : hs) h.log_weight -= best_weight;
}

void count_lost_streak(Hypothesis& h, double lost_association_ratio) {
  // A keyframe that measured nothing of the field leaves the streak as
  // it is; one or two measurements count too, summed over the streak
  // (near a goal one sees a corner and a line: a robot pushed there
  // stood 1 m off with a 15 mm sigma while each keyframe was too small
  // to count).
  if (h.tally.map_measurements == 0) return;
  const bool lost = static_cast<double>(h.tally.map_associated) <
                    lost_association_ratio * static_cast<double>(h.tally.map_measurements);
  h.lost_streak = lost ? h.lost_streak + 1 : 0;
  h.lost_streak_measurements = lost ? h.lost_streak_measurements + h.tally.map_measurements : 0;
}

}  // namespace slat::perception::localization
