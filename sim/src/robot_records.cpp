#include "robot_records.hpp"

#include <algorithm>
#include <cmath>

namespace slat::sim {

nlohmann::json detections_record(const perception::Detections& d) {
  const auto mm = [](double v) { return std::round(v); };
  nlohmann::json out{{"lines", nlohmann::json::array()},
                     {"landmarks", nlohmann::json::array()},
                     {"robots", nlohmann::json::array()}};
  for (std::size_t i = 0; i < std::min<std::size_t>(d.line_count, d.lines.size()); ++i) {
    const auto& l = d.lines[i];
    out["lines"].push_back({mm(l.a.x), mm(l.a.y), mm(l.b.x), mm(l.b.y)});
  }
  for (std::size_t i = 0; i < std::min<std::size_t>(d.landmark_count, d.landmarks.size()); ++i) {
    const auto& l = d.landmarks[i];
    out["landmarks"].push_back({static_cast<int>(l.kind), mm(l.position.x), mm(l.position.y)});
  }
  for (std::size_t i = 0; i < std::min<std::size_t>(d.robot_count, d.robots.size()); ++i) {
    const auto& r = d.robots[i];
    out["robots"].push_back({mm(r.position.x), mm(r.position.y), r.team});
  }
  if (d.ball.valid) out["ball"] = {mm(d.ball.position.x), mm(d.ball.position.y)};
  return out;
}

nlohmann::json own_covariance(const std::array<double, 9>& c, double flip) {
  nlohmann::json out = nlohmann::json::array();
  for (std::size_t i = 0; i < 9; ++i) {
    const bool mixed = (i / 3 == 2) != (i % 3 == 2);  // x or y with theta
    out.push_back(mixed ? flip * c[i] : c[i]);
  }
  return out;
}

core::RobotPose to_sim_field(const core::RobotPose& p, double flip) {
  return core::RobotPose(flip * p.x(), flip * p.y(), p.theta() + (flip < 0 ? core::kPi : 0.0));
}

namespace {

nlohmann::json tracks_record(const perception::WorldModel& w, double flip) {
  const auto point = [&](const perception::FieldPoint& p) {
    return nlohmann::json{std::round(flip * p.x), std::round(flip * p.y)};
  };
  auto tracks = nlohmann::json::array();
  for (std::size_t i = 0; i < std::min<std::size_t>(w.track_count, w.tracks.size()); ++i) {
    const auto& k = w.tracks[i];
    tracks.push_back({{"id", k.id},
                      {"team", k.team},
                      {"position", point(k.position)},
                      {"velocity", {std::round(flip * k.vx), std::round(flip * k.vy)}},
                      {"moving_probability", std::round(static_cast<double>(k.moving_probability) * 100) / 100},
                      {"sigma_mm", std::round(std::sqrt(k.position_covariance[0] + k.position_covariance[3]))},
                      {"log_odds", std::round(static_cast<double>(k.log_odds) * 100) / 100},
                      {"age_s", std::round(core::to_seconds(w.stamp_ns - k.last_seen_ns) * 1000) / 1000}});
  }
  return tracks;
}

}  // namespace

nlohmann::json world_record(const perception::WorldModel& w, double t, bool keyframe, double flip) {
  const auto point = [&](const perception::FieldPoint& p) {
    return nlohmann::json{std::round(flip * p.x), std::round(flip * p.y)};
  };
  const auto pose = [&](const core::RobotPose& field_pose) {
    const auto p = to_sim_field(field_pose, flip);
    return nlohmann::json{std::round(p.x()), std::round(p.y()), std::round(p.theta() * 1e4) / 1e4};
  };
  nlohmann::json record{{"t", std::round(t * 1000) / 1000},
                        {"keyframe", keyframe ? 1 : 0},
                        {"hypotheses", w.hypothesis_count},
                        {"nis_per_dof", w.statistics.last_keyframe_nis_per_dof}};
  if (w.own.valid) {
    record["own"] = pose(w.own.pose);
    record["own_sigma_mm"] = std::round(std::sqrt(w.own.covariance[0] + w.own.covariance[4]));
    record["own_covariance"] = own_covariance(w.own.covariance, flip);
  }
  if (const auto& c = w.odometry_calibration; c.valid) {
    const auto rounded = [](float v) { return std::round(static_cast<double>(v) * 1e4) / 1e4; };
    record["odometry_calibration"] = {{"forward_scale", rounded(c.forward_scale)},
                                      {"lateral_scale", rounded(c.lateral_scale)},
                                      {"turn_scale", rounded(c.turn_scale)},
                                      {"drift_rad_per_m", rounded(c.drift_rad_per_m)}};
  }
  auto& mates = record["teammates"] = nlohmann::json::array();
  for (const auto& m : w.teammates) {
    if (m.valid) mates.push_back({{"player", m.player}, {"pose", pose(m.pose)}});
  }
  record["tracks"] = tracks_record(w, flip);
  if (w.ball.valid) {
    record["ball"] = {{"position", point(w.ball.position)},
                      {"age_s", std::round(core::to_seconds(w.stamp_ns - w.ball.last_seen_ns) * 1000) / 1000}};
  }
  return record;
}

}  // namespace slat::sim
