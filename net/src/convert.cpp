#include "slat/net/convert.hpp"

#include <span>
#include <vector>

#include "TeamMessagePubSubTypes.h"

namespace slat::net {

namespace {

// Upper triangle of a row-major 3x3: xx xy xt yy yt tt.
constexpr std::array<std::size_t, 6> kUpper{0, 1, 2, 4, 5, 8};

float f(double v) { return static_cast<float>(v); }

idl::RangeBearing to_idl(const RangeBearing& r) {
  idl::RangeBearing out;
  out.kind(r.kind);
  out.id(r.id);
  out.range_mm(f(r.range_mm));
  out.bearing_rad(f(r.bearing_rad));
  out.var_range(f(r.covariance[0]));
  out.cov_range_bearing(f(r.covariance[1]));
  out.var_bearing(f(r.covariance[2]));
  return out;
}

RangeBearing from_idl(const idl::RangeBearing& r) {
  RangeBearing out;
  out.kind = r.kind();
  out.id = r.id();
  out.range_mm = r.range_mm();
  out.bearing_rad = r.bearing_rad();
  out.covariance = {r.var_range(), r.cov_range_bearing(), r.var_bearing()};
  return out;
}

std::vector<idl::RangeBearing> list_to_idl(std::span<const RangeBearing> all, std::uint32_t count) {
  std::vector<idl::RangeBearing> out;
  const auto n = std::min<std::size_t>(count, all.size());
  out.reserve(n);
  for (std::size_t i = 0; i < n; ++i) out.push_back(to_idl(all[i]));
  return out;
}

template <std::size_t N>
bool list_from_idl(const std::vector<idl::RangeBearing>& in, std::array<RangeBearing, N>& out,
                   std::uint32_t& count) {
  if (in.size() > N) return false;
  count = static_cast<std::uint32_t>(in.size());
  for (std::size_t i = 0; i < in.size(); ++i) out[i] = from_idl(in[i]);
  return true;
}

idl::BallKick kick_to_idl(const TeamMeasurement& m) {
  idl::BallKick out;
  out.stamp_ns(m.kick_stamp_ns);
  out.vx_mm_s(f(m.kick_vx_mm_s));
  out.vy_mm_s(f(m.kick_vy_mm_s));
  out.var_vx(f(m.kick_velocity_covariance[0]));
  out.cov_vx_vy(f(m.kick_velocity_covariance[1]));
  out.var_vy(f(m.kick_velocity_covariance[2]));
  return out;
}

void kick_from_idl(const idl::BallKick& k, TeamMeasurement& out) {
  out.kick_stamp_ns = k.stamp_ns();
  out.kick_vx_mm_s = k.vx_mm_s();
  out.kick_vy_mm_s = k.vy_mm_s();
  out.kick_velocity_covariance = {k.var_vx(), k.cov_vx_vy(), k.var_vy()};
}

idl::CameraView view_to_idl(const TeamMeasurement& m) {
  idl::CameraView out;
  out.bearing_rad(f(m.view_bearing_rad));
  out.half_angle_rad(f(m.view_half_angle_rad));
  out.range_mm(f(m.view_range_mm));
  return out;
}

void view_from_idl(const idl::CameraView& v, TeamMeasurement& out) {
  out.view_bearing_rad = v.bearing_rad();
  out.view_half_angle_rad = v.half_angle_rad();
  out.view_range_mm = v.range_mm();
}

idl::Pose2 pose(double x, double y, double theta) {
  idl::Pose2 p;
  p.x_mm(f(x));
  p.y_mm(f(y));
  p.theta_rad(f(theta));
  return p;
}

}  // namespace

idl::TeamMessage to_idl(const TeamMeasurement& m) {
  idl::TeamMessage msg;
  msg.team(static_cast<std::uint8_t>(m.team));
  msg.player(static_cast<std::uint8_t>(m.player));
  msg.sequence_number(m.sequence);
  msg.stamp_ns(m.stamp_ns);
  msg.odometry_delta(pose(m.odom_dx_mm, m.odom_dy_mm, m.odom_dtheta_rad));
  msg.pose(pose(m.pose_x_mm, m.pose_y_mm, m.pose_theta_rad));
  for (std::size_t i = 0; i < kUpper.size(); ++i) msg.pose_covariance()[i] = f(m.pose_covariance[kUpper[i]]);
  msg.keyframe(m.keyframe != 0);
  msg.entropy(f(m.entropy));
  msg.landmarks(list_to_idl(m.landmarks, m.landmark_count));
  msg.robots(list_to_idl(m.robots, m.robot_count));
  msg.moving_objects(list_to_idl(m.moving_objects, m.moving_object_count));
  msg.ball(list_to_idl(m.ball, m.ball_count));
  msg.kick(kick_to_idl(m));
  msg.view(view_to_idl(m));
  return msg;
}

bool from_idl(const idl::TeamMessage& msg, TeamMeasurement& out) {
  out = TeamMeasurement{};
  out.team = msg.team();
  out.player = msg.player();
  out.sequence = msg.sequence_number();
  out.stamp_ns = msg.stamp_ns();
  out.odom_dx_mm = msg.odometry_delta().x_mm();
  out.odom_dy_mm = msg.odometry_delta().y_mm();
  out.odom_dtheta_rad = msg.odometry_delta().theta_rad();
  out.pose_x_mm = msg.pose().x_mm();
  out.pose_y_mm = msg.pose().y_mm();
  out.pose_theta_rad = msg.pose().theta_rad();
  const auto& cov = msg.pose_covariance();
  out.pose_covariance = {cov[0], cov[1], cov[2], cov[1], cov[3], cov[4], cov[2], cov[4], cov[5]};
  out.keyframe = msg.keyframe() ? 1 : 0;
  out.entropy = msg.entropy();
  kick_from_idl(msg.kick(), out);
  view_from_idl(msg.view(), out);
  return list_from_idl(msg.landmarks(), out.landmarks, out.landmark_count) &&
         list_from_idl(msg.robots(), out.robots, out.robot_count) &&
         list_from_idl(msg.moving_objects(), out.moving_objects, out.moving_object_count) &&
         list_from_idl(msg.ball(), out.ball, out.ball_count);
}

std::size_t max_serialized_size() {
  idl::TeamMessagePubSubType type;
  return type.m_typeSize;  // includes the 4-byte encapsulation
}

std::size_t serialized_size(const TeamMeasurement& m) {
  const auto msg = to_idl(m);
  return idl::TeamMessage::getCdrSerializedSize(msg) + 4;
}

}  // namespace slat::net
