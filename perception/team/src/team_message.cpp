#include "slat/perception/team/team_message.hpp"

#include <algorithm>

namespace slat::perception {

namespace {

// No pose estimate yet: the largest variance the team protocol carries
// (net::kMaxVariance, a 10 m standard deviation), which no filter takes for
// information.
constexpr double kUnknownPositionVariance = 1e8;  // mm^2
constexpr double kUnknownHeadingVariance = 1e2;    // rad^2

net::MeasurementKind kind_of(LandmarkKind k) {
  switch (k) {
    case LandmarkKind::l_corner: return net::MeasurementKind::corner_l;
    case LandmarkKind::t_corner: return net::MeasurementKind::corner_t;
    case LandmarkKind::x_corner: return net::MeasurementKind::corner_x;
    case LandmarkKind::centre_circle: return net::MeasurementKind::center_circle;
    case LandmarkKind::penalty_mark: return net::MeasurementKind::penalty_mark;
    case LandmarkKind::goal_post: return net::MeasurementKind::goal_post;
  }
  return net::MeasurementKind::unknown;
}

net::RangeBearing wire(const RangeBearing& m, net::MeasurementKind kind, std::uint8_t id = 0) {
  net::RangeBearing out;
  out.kind = static_cast<std::uint8_t>(kind);
  out.id = id;
  out.range_mm = m.range_mm;
  out.bearing_rad = m.bearing_rad;
  out.covariance = {m.var_range, m.cov_range_bearing, m.var_bearing};
  return out;
}

}  // namespace

net::TeamMeasurement team_message(const Detections& d, core::Nanoseconds stamp_ns,
                                  const std::optional<core::OdometryDelta>& odometry_since_last,
                                  double entropy, const PoseEstimate& own) {
  net::TeamMeasurement m;
  m.stamp_ns = stamp_ns;
  if (odometry_since_last) {
    m.odom_dx_mm = odometry_since_last->x();
    m.odom_dy_mm = odometry_since_last->y();
    m.odom_dtheta_rad = odometry_since_last->theta();
  }
  if (own.valid) {
    m.pose_x_mm = own.pose.x();
    m.pose_y_mm = own.pose.y();
    m.pose_theta_rad = own.pose.theta();
    m.pose_covariance = own.covariance;
  } else {
    m.pose_covariance = {kUnknownPositionVariance, 0, 0, 0, kUnknownPositionVariance, 0, 0, 0,
                         kUnknownHeadingVariance};
  }
  m.keyframe = 1;
  m.entropy = entropy;
  // Landmarks first, then the closest lines, as many as the message holds.
  for (std::uint32_t i = 0; i < d.landmark_count && m.landmark_count < net::TeamMeasurement::kMaxLandmarks; ++i) {
    m.landmarks[m.landmark_count++] = wire(d.landmarks[i].measurement, kind_of(d.landmarks[i].kind));
  }
  for (std::uint32_t i = 0; i < d.line_count && m.landmark_count < net::TeamMeasurement::kMaxLandmarks; ++i) {
    m.landmarks[m.landmark_count++] = wire(d.lines[i].closest, net::MeasurementKind::line);
  }
  // Robots beyond the message's 8 go as moving objects (robots of unknown
  // team): a robot left out would count as not seen where the view says the
  // sender looked.
  for (std::uint32_t i = 0; i < d.robot_count; ++i) {
    if (m.robot_count < net::TeamMeasurement::kMaxRobots) {
      m.robots[m.robot_count++] = wire(d.robots[i].measurement, net::MeasurementKind::robot, d.robots[i].team);
    } else if (m.moving_object_count < net::TeamMeasurement::kMaxMovingObjects) {
      m.moving_objects[m.moving_object_count++] = wire(d.robots[i].measurement, net::MeasurementKind::robot);
    }
  }
  if (d.ball.valid) m.ball[m.ball_count++] = wire(d.ball.measurement, net::MeasurementKind::ball);
  return m;
}

void add_kick(net::TeamMeasurement& m, const localization::BallKick& kick) {
  m.kick_stamp_ns = kick.stamp;
  m.kick_vx_mm_s = kick.velocity.x();
  m.kick_vy_mm_s = kick.velocity.y();
  m.kick_velocity_covariance = {kick.velocity_covariance(0, 0), kick.velocity_covariance(0, 1),
                                kick.velocity_covariance(1, 1)};
}

void add_view(net::TeamMeasurement& m, const localization::ViewCone& view) {
  m.view_bearing_rad = view.centre_bearing_rad;
  m.view_half_angle_rad = view.half_angle_rad;
  m.view_range_mm = view.max_range_mm;
}

}  // namespace slat::perception
