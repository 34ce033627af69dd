#include "slat/perception/localization/world_model_output.hpp"

#include "slat/perception/localization/odometry_calibration.hpp"
#include "slat/perception/localization/tracks.hpp"

#include <cmath>
#include <cstddef>
#include <cstdint>

namespace slat::perception::localization {

namespace {

template <class M>
void store(const M& m, double* out) {
  for (int r = 0; r < m.rows(); ++r) {
    for (int c = 0; c < m.cols(); ++c) out[r * m.cols() + c] = m(r, c);
  }
}

void report_teammates(WorldModel& w, const Hypothesis& h,
                      const std::array<TeammateBook, WorldModel::kMaxTeammates>& mates) {
  for (int r = 1; r < h.ekf.robot_count(); ++r) {
    const int player = h.players[static_cast<std::size_t>(r)];
    auto& t = w.teammates[static_cast<std::size_t>(player - 1)];
    t.valid = 1;
    t.player = static_cast<std::uint8_t>(player);
    t.last_message_ns = mates[static_cast<std::size_t>(player - 1)].stamp();
    t.pose = h.ekf.robot_pose(r);
    store(h.ekf.robot_covariance(r), t.covariance.data());
  }
}

void report_tracks(WorldModel& w, const Hypothesis& h, double report_min_log_odds) {
  for (std::size_t j = 0; j < h.tracks.size() && w.track_count < WorldModel::kMaxTracks; ++j) {
    const Track& t = h.tracks[j];
    if (t.log_odds < report_min_log_odds) continue;
    auto& out = w.tracks[w.track_count++];
    const MovingEstimate e = track_estimate(h, j);
    const Eigen::Vector4d& x = e.state;
    const Eigen::Matrix4d& P = e.covariance;
    out.id = t.id;
    out.team = t.team;
    out.position = FieldPoint(x.head<2>());
    out.vx = x[2];
    out.vy = x[3];
    store(Eigen::Matrix2d(P.topLeftCorner<2, 2>()), out.position_covariance.data());
    store(Eigen::Matrix2d(P.bottomRightCorner<2, 2>()), out.velocity_covariance.data());
    out.log_odds = static_cast<float>(t.log_odds);
    out.moving_probability = static_cast<float>(t.moving_probability);
    out.first_seen_ns = t.first_seen;
    out.last_seen_ns = t.last_seen;
  }
}

void report_ball(BallEstimate& out, const BallTracker& ball) {
  if (!ball.valid()) return;
  out.valid = 1;
  out.position = FieldPoint(ball.state().head<2>());
  out.vx = ball.state()[2];
  out.vy = ball.state()[3];
  store(Eigen::Matrix2d(ball.covariance().topLeftCorner<2, 2>()), out.position_covariance.data());
  out.last_seen_ns = ball.last_seen();
}

void report_hypotheses(WorldModel& w, const std::vector<Hypothesis>& hypotheses) {
  double total = 0.0;
  for (const auto& hyp : hypotheses) total += std::exp(hyp.log_weight);
  w.hypothesis_count = static_cast<std::uint32_t>(hypotheses.size());
  for (std::size_t i = 0; i < hypotheses.size() && i < WorldModel::kMaxHypotheses; ++i) {
    w.hypotheses[i].pose = hypotheses[i].ekf.robot_pose(0);
    w.hypotheses[i].weight = static_cast<float>(std::exp(hypotheses[i].log_weight) / total);
    w.hypotheses[i].track_count = static_cast<std::uint32_t>(hypotheses[i].tracks.size());
  }
}

}  // namespace

WorldModel make_world_model(core::Nanoseconds stamp, const std::vector<Hypothesis>& hypotheses,
                            const BallTracker& ball, const std::array<TeammateBook, WorldModel::kMaxTeammates>& mates,
                            const FilterStatistics& statistics, double report_min_log_odds) {
  WorldModel w;
  w.stamp_ns = stamp;
  const Hypothesis& h = hypotheses.front();
  w.own.valid = 1;
  w.own.pose = h.ekf.robot_pose(0);
  store(h.ekf.robot_covariance(0), w.own.covariance.data());
  report_calibration(h.ekf, w.odometry_calibration);
  report_teammates(w, h, mates);
  report_tracks(w, h, report_min_log_odds);
  report_ball(w.ball, ball);
  report_hypotheses(w, hypotheses);
  w.statistics = statistics;
  return w;
}

void count_keyframe(FilterStatistics& stats, const UpdateTally& t) {
  ++stats.keyframes;
  stats.last_keyframe_measurements = t.associated;
  stats.last_keyframe_unassociated = t.unassociated;
  stats.measurements += t.associated;
  stats.within_gate_95 += t.within_95;
  if (t.dof_sum > 0) {
    const double per_dof = t.nis_sum / t.dof_sum;
    stats.last_keyframe_nis_per_dof = static_cast<float>(per_dof);
    stats.nis_per_dof_mean += (per_dof - stats.nis_per_dof_mean) / static_cast<double>(stats.keyframes);
  }
}

}  // namespace slat::perception::localization
