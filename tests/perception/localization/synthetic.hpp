#pragma once
// A synthetic world for the localization tests, built from the field model:
// the robot's true path, odometry with noise drawn from the filter's own
// motion model, and detections of what a camera cone sees (field features,
// robots, the ball) with known range/bearing noise. Nothing here is tuned
// to the filter beyond sharing its noise models, so that the filter's
// consistency (NEES) can be tested against the truth.
#include "slat/core/angle.hpp"
#include "slat/core/field.hpp"
#include "slat/core/pose2d.hpp"
#include "slat/perception/localization/localizer.hpp"
#include "slat/perception/representations.hpp"

#include <Eigen/LU>

#include <cmath>
#include <optional>
#include <random>
#include <vector>

namespace slat::perception::localization::testing {

struct Noise {
  double range_base_mm = 40.0;
  double range_per_mm2 = 8e-6;
  double bearing_rad = 0.025;
};

struct SeenRobot {
  core::Point2<core::FieldFrame> position;
  std::uint8_t team = 0;
};

class SyntheticWorld {
 public:
  explicit SyntheticWorld(unsigned seed, const LocalizationParams& params = {})
      : field_(core::FieldModel::from_dimensions({})), params_(params), rng_(seed) {
    line_noise_ = {params.association.line_point_noise.range_base_mm, params.association.line_point_noise.range_per_mm2,
                   params.association.line_point_noise.bearing_rad};
    // The camera errs as the filter's model says (none when it models none).
    camera = params.association.camera_error;
    if (camera.correlation_s <= 0.0) camera.yaw_sigma_rad = camera.tilt_sigma_rad = 0.0;
  }

  const core::FieldModel& field() const { return field_; }
  std::mt19937& rng() { return rng_; }

  double gauss(double sigma) { return std::normal_distribution<double>(0.0, sigma)(rng_); }

  /// The camera error drifts on by dt (call once a frame). Standing, the
  /// sway settles: it decays without new draws, as in the sim.
  void sway(double dt, bool walking) {
    if (camera.yaw_sigma_rad == 0.0 && camera.tilt_sigma_rad == 0.0) return;
    const double keep = std::exp(-dt / camera.correlation_s);
    yaw_error_ *= keep;
    tilt_error_ *= keep;
    if (!walking) return;  // and draws nothing
    const double fresh = std::sqrt(1.0 - keep * keep);
    if (camera.yaw_sigma_rad > 0.0) yaw_error_ += fresh * gauss(camera.yaw_sigma_rad);
    if (camera.tilt_sigma_rad > 0.0) tilt_error_ += fresh * gauss(camera.tilt_sigma_rad);
  }

  /// Range and bearing of a robot-frame point with noise drawn from `noise`,
  /// and that noise's variances. Of those variances the camera's part is
  /// the sway's, shared by the frame and drifting (sway()); the rest is
  /// drawn afresh.
  RangeBearing measure(const core::Point2<core::RobotFrame>& p, const Noise& noise) {
    const double r = p.norm();
    const double sr = noise.range_base_mm + noise.range_per_mm2 * r * r;
    const double camera_range_sigma = camera.range_shift_mm(camera.tilt_sigma_rad, r);
    const double white_range = std::sqrt(std::max(sr * sr - camera_range_sigma * camera_range_sigma, 0.0));
    const double white_bearing = std::sqrt(std::max(
        noise.bearing_rad * noise.bearing_rad - camera.yaw_sigma_rad * camera.yaw_sigma_rad, 0.0));
    RangeBearing m;
    m.range_mm = static_cast<float>(r + camera.range_shift_mm(tilt_error_, r) + gauss(white_range));
    m.bearing_rad = static_cast<float>(p.angle() + yaw_error_ + gauss(white_bearing));
    m.var_range = static_cast<float>(sr * sr);
    m.var_bearing = static_cast<float>(noise.bearing_rad * noise.bearing_rad);
    return m;
  }
  static core::Point2<core::RobotFrame> point(const RangeBearing& m) {
    return {static_cast<double>(m.range_mm) * std::cos(static_cast<double>(m.bearing_rad)),
            static_cast<double>(m.range_mm) * std::sin(static_cast<double>(m.bearing_rad))};
  }

  /// The odometry a robot reports for a true motion: noise drawn from the
  /// filter's odometry model.
  core::OdometryDelta odometry(const core::OdometryDelta& truth, double dt) {
    const auto sigma = odometry_sigma(params_.odometry, truth, dt);
    return {truth.x() + gauss(sigma.translation_mm), truth.y() + gauss(sigma.translation_mm),
            truth.theta() + gauss(sigma.rotation_rad)};
  }

  static bool in_view(const core::Point2<core::RobotFrame>& p, const ViewCone& view, double min_range = 300.0) {
    return p.norm() >= min_range && p.norm() <= view.max_range_mm &&
           std::abs(core::angle_difference(p.angle(), view.centre_bearing_rad)) <= view.half_angle_rad;
  }

  Detections see(const core::RobotPose& truth, const ViewCone& view, const std::vector<SeenRobot>& robots = {},
                 std::optional<core::Point2<core::FieldFrame>> ball = std::nullopt) {
    Detections d;
    const auto to_robot = truth.inverse();
    auto landmark = [&](LandmarkKind kind, const core::Point2<core::FieldFrame>& p, double direction) {
      const auto local = to_robot * p;
      if (!in_view(local, view) || d.landmark_count >= Detections::kMaxLandmarks) return;
      auto& l = d.landmarks[d.landmark_count++];
      l.kind = kind;
      l.measurement = measure(local, landmark_noise);
      l.position = point(l.measurement);
      l.direction = static_cast<float>(core::normalize_angle(direction - truth.theta() + gauss(0.05)));
      l.score = 1.0f;
    };
    for (const auto& c : field_.corners()) {
      const LandmarkKind kind = c.type == core::CornerType::L   ? LandmarkKind::l_corner
                                : c.type == core::CornerType::T ? LandmarkKind::t_corner
                                                                : LandmarkKind::x_corner;
      landmark(kind, c.position, c.direction);
    }
    landmark(LandmarkKind::centre_circle, field_.centre_circle().centre, 0.0);
    for (const auto& m : field_.penalty_marks()) landmark(LandmarkKind::penalty_mark, m, 0.0);
    for (const auto& p : field_.goal_posts()) landmark(LandmarkKind::goal_post, p.position, 0.0);

    for (const auto& line : field_.lines()) {
      // The visible part of the line: sampled along it, first and last point in view.
      const double length = line.segment.length();
      std::optional<core::Point2<core::RobotFrame>> first, last;
      for (double s = 0.0; s <= length; s += 25.0) {
        const auto local = to_robot * (line.segment.a + line.segment.direction() * s);
        if (!in_view(local, view)) continue;
        if (!first) first = local;
        last = local;
      }
      if (!first || core::distance(*first, *last) < 400.0 || d.line_count >= Detections::kMaxLines) continue;
      auto& l = d.lines[d.line_count++];
      l.a = point(measure(*first, line_noise_));
      l.b = point(measure(*last, line_noise_));
      const core::Segment2<core::RobotFrame> seen{*first, *last};
      l.closest = measure(seen.closest_point({0.0, 0.0}), line_noise_);
      l.support = 20;
    }
    for (const auto& r : robots) {
      const auto local = to_robot * r.position;
      if (!in_view(local, view) || d.robot_count >= Detections::kMaxRobots) continue;
      auto& out = d.robots[d.robot_count++];
      out.measurement = measure(local, robot_noise);
      out.position = point(out.measurement);
      out.team = r.team;
      out.score = 1.0f;
    }
    if (ball) {
      const auto local = to_robot * *ball;
      if (in_view(local, view)) {
        d.ball.valid = 1;
        d.ball.measurement = measure(local, ball_noise);
        d.ball.position = point(d.ball.measurement);
      }
    }
    return d;
  }

  Noise landmark_noise{40.0, 8e-6, 0.025};
  Noise robot_noise{60.0, 1e-5, 0.03};
  Noise ball_noise{30.0, 8e-6, 0.02};
  /// The camera's orientation error: one for all of a frame's measurements,
  /// slowly changing (first-order Gauss-Markov), as the sim's walking camera
  /// errs. Zero sigmas: none.
  CameraErrorParams camera;

 private:
  double yaw_error_ = 0.0;
  double tilt_error_ = 0.0;
  core::FieldModel field_;
  LocalizationParams params_;
  std::mt19937 rng_;
  Noise line_noise_;
};

/// The squared Mahalanobis distance of the estimate's error.
inline double nees(const core::RobotPose& truth, const core::RobotPose& estimate, const Eigen::Matrix3d& P) {
  Eigen::Vector3d e(truth.x() - estimate.x(), truth.y() - estimate.y(),
                    core::angle_difference(truth.theta(), estimate.theta()));
  return e.dot(P.ldlt().solve(e));
}

constexpr core::Nanoseconds kFrame = 33'333'333;  // 30 Hz

/// The textbook EKF update of a range and bearing from robot 0 to a map
/// point: the dense 2 x n Jacobian, K = P H^T S^-1, x += K y,
/// P = (I - K H) P. What the augmented EKF is tested and benchmarked against.
inline void textbook_map_update(Eigen::VectorXd& x, Eigen::MatrixXd& P, const Eigen::Vector2d& point,
                                const PolarMeasurement& m) {
  const double dx = point.x() - x[0];
  const double dy = point.y() - x[1];
  const double q = dx * dx + dy * dy;
  const double r = std::sqrt(q);
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(2, x.size());
  H.row(0).head<3>() << -dx / r, -dy / r, 0.0;
  H.row(1).head<3>() << dy / q, -dx / q, -1.0;
  const Eigen::Vector2d y(m.z[0] - r, core::angle_difference(m.z[1], std::atan2(dy, dx) - x[2]));
  const Eigen::Matrix2d S = H * P * H.transpose() + m.R;
  const Eigen::MatrixXd K = P * H.transpose() * S.inverse();
  x += K * y;
  P = ((Eigen::MatrixXd::Identity(x.size(), x.size()) - K * H) * P).eval();
}

}  // namespace slat::perception::localization::testing
