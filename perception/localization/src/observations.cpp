#include "slat/perception/localization/observations.hpp"

#include "slat/core/pose2d.hpp"

#include <algorithm>
#include <cmath>

namespace slat::perception::localization {

namespace {

void add_correlated_camera_error(std::vector<Observation>& observations, std::optional<double> since_previous_s,
                                 const CameraErrorParams& c) {
  // The noise model's camera part counts (1 + rho) / (1 - rho) times: that
  // many frames of an AR(1) error rho apart tell as much as one independent
  // one. The first keyframe, or one long after the previous, is as it was;
  // one at the same instant gets max_scale.
  if (c.correlation_s <= 0.0 || !since_previous_s) return;
  const double rho = std::exp(-std::max(*since_previous_s, 0.0) / c.correlation_s);
  const double extra = (rho < 1.0 ? std::min((1.0 + rho) / (1.0 - rho), c.max_scale) : c.max_scale) - 1.0;
  if (extra <= 0.0) return;
  for (Observation& o : observations) {
    for (int k = 0; k < o.point_count; ++k) {
      auto& p = o.points[static_cast<std::size_t>(k)];
      const double range_sigma = c.range_shift_mm(c.tilt_sigma_rad, p.z[0]);
      p.R(0, 0) += extra * range_sigma * range_sigma;
      p.R(1, 1) += extra * c.yaw_sigma_rad * c.yaw_sigma_rad;
    }
  }
}

/// The camera error, and each observation's place in the update.
std::vector<Observation> finished(std::vector<Observation> out, std::optional<double> since_previous_s,
                                  const AssociationParams& ap) {
  add_correlated_camera_error(out, since_previous_s, ap.camera_error);
  for (std::size_t i = 0; i < out.size(); ++i) out[i].index = i;
  return out;
}

/// A detected line: long enough, both end points on the field line (two
/// point-to-line residuals that also fix the heading); else its closest
/// point. None if a point lies too near.
std::optional<Observation> line_observation(const DetectedLine& l, const AssociationParams& ap) {
  auto usable = [&](const PolarMeasurement& p) { return p.z[0] >= ap.min_range_mm; };
  Observation o;
  o.kind = Observation::Kind::line;
  if (core::distance(l.a, l.b) >= ap.min_line_length_mm) {
    const auto& n = ap.line_point_noise;
    int k = 0;
    for (const RobotPoint& p : {l.a, l.b}) {
      const double r = p.norm();
      const double sr = n.range_base_mm + n.range_per_mm2 * r * r;
      o.points[static_cast<std::size_t>(k)].z << r, p.angle();
      o.points[static_cast<std::size_t>(k)].R << sr * sr, 0.0, 0.0, n.bearing_rad * n.bearing_rad;
      ++k;
    }
    o.point_count = 2;
    if (!usable(o.points[0]) || !usable(o.points[1])) return std::nullopt;
  } else {
    o.points[0] = polar(l.closest);
    if (!usable(o.points[0])) return std::nullopt;
  }
  return o;
}

}  // namespace

bool is_corner(LandmarkKind k) {
  return k == LandmarkKind::l_corner || k == LandmarkKind::t_corner || k == LandmarkKind::x_corner;
}

PolarMeasurement polar(const RangeBearing& m) {
  PolarMeasurement p;
  p.z << m.range_mm, m.bearing_rad;
  const double var_r = std::max(static_cast<double>(m.var_range), 1.0);
  const double var_b = std::max(static_cast<double>(m.var_bearing), 1e-6);
  const double cov = m.cov_range_bearing;
  p.R << var_r, cov, cov, var_b;
  return p;
}

PolarMeasurement wire_polar(const net::RangeBearing& m) {
  PolarMeasurement p;
  p.z << m.range_mm, m.bearing_rad;
  p.R << std::max(m.covariance[0], 1.0), m.covariance[1], m.covariance[1], std::max(m.covariance[2], 1e-6);
  return p;
}

BallMeasurement on_field(const AugmentedEkf& ekf, int observer, const PolarMeasurement& m) {
  return ball_in_field(0, ekf.robot_pose(observer), ekf.robot_covariance(observer), m);
}

std::vector<Observation> own_observations(const Detections& d, std::optional<double> since_previous_s,
                                          const AssociationParams& ap) {
  std::vector<Observation> out;
  auto usable = [&](const PolarMeasurement& p) { return p.z[0] >= ap.min_range_mm; };
  for (std::uint32_t i = 0; i < std::min<std::uint32_t>(d.landmark_count, Detections::kMaxLandmarks); ++i) {
    const auto& l = d.landmarks[i];
    Observation o;
    o.kind = Observation::Kind::landmark;
    o.landmark = l.kind;
    o.has_direction = is_corner(l.kind);
    o.direction = l.direction;
    o.points[0] = polar(l.measurement);
    if (usable(o.points[0])) out.push_back(o);
  }
  for (std::uint32_t i = 0; i < std::min<std::uint32_t>(d.line_count, Detections::kMaxLines); ++i) {
    if (const auto o = line_observation(d.lines[i], ap)) out.push_back(*o);
  }
  for (std::uint32_t i = 0; i < std::min<std::uint32_t>(d.robot_count, Detections::kMaxRobots); ++i) {
    Observation o;
    o.kind = Observation::Kind::robot;
    o.team = d.robots[i].team;
    o.points[0] = polar(d.robots[i].measurement);
    if (usable(o.points[0])) out.push_back(o);
  }
  return finished(std::move(out), since_previous_s, ap);
}

std::vector<Observation> team_observations(const net::TeamMeasurement& m, int observer,
                                           std::optional<double> since_previous_s, const AssociationParams& ap,
                                           std::uint8_t own_jersey) {
  std::vector<Observation> out;
  auto add = [&](Observation o) {
    o.observer = observer;
    o.own = false;
    if (o.points[0].z[0] >= ap.min_range_mm) out.push_back(o);
  };
  for (std::uint32_t i = 0; i < std::min(m.landmark_count, net::TeamMeasurement::kMaxLandmarks); ++i) {
    const auto& w = m.landmarks[i];
    Observation o;
    o.points[0] = wire_polar(w);
    o.kind = Observation::Kind::landmark;
    switch (static_cast<net::MeasurementKind>(w.kind)) {
      case net::MeasurementKind::line: o.kind = Observation::Kind::line; break;
      case net::MeasurementKind::center_circle: o.landmark = LandmarkKind::centre_circle; break;
      case net::MeasurementKind::corner_l: o.landmark = LandmarkKind::l_corner; break;
      case net::MeasurementKind::corner_t: o.landmark = LandmarkKind::t_corner; break;
      case net::MeasurementKind::corner_x: o.landmark = LandmarkKind::x_corner; break;
      case net::MeasurementKind::penalty_mark: o.landmark = LandmarkKind::penalty_mark; break;
      case net::MeasurementKind::goal_post: o.landmark = LandmarkKind::goal_post; break;
      default: continue;
    }
    add(o);
  }
  auto add_robot = [&](const net::RangeBearing& w, std::uint8_t team) {
    Observation o;
    o.kind = Observation::Kind::robot;
    o.team = team;
    o.points[0] = wire_polar(w);
    add(o);
  };
  for (std::uint32_t i = 0; i < std::min(m.robot_count, net::TeamMeasurement::kMaxRobots); ++i) {
    const auto& w = m.robots[i];
    switch (static_cast<net::MeasurementKind>(w.kind)) {
      case net::MeasurementKind::teammate: add_robot(w, own_jersey); break;
      case net::MeasurementKind::opponent: add_robot(w, kNotOwnTeam); break;
      default: add_robot(w, w.id); break;  // robot: id is the jersey team, 0 unknown
    }
  }
  for (std::uint32_t i = 0; i < std::min(m.moving_object_count, net::TeamMeasurement::kMaxMovingObjects); ++i) {
    add_robot(m.moving_objects[i], 0);
  }
  return finished(std::move(out), since_previous_s, ap);
}

}  // namespace slat::perception::localization
