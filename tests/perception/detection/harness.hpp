#pragma once
// Rendered frames with ground truth for the detection tests: random camera
// poses and robot layouts (deterministic seeds), candidates built from the
// truth with realistic noise, and the accuracy measures against the truth.
#include "slat/core/camera.hpp"
#include "slat/core/field.hpp"
#include "slat/core/pose2d.hpp"
#include "slat/perception/detection/detection.hpp"
#include "slat/perception/representations.hpp"
#include "slat/sim/render/renderer.hpp"

#include <cstdint>
#include <random>
#include <string>
#include <vector>

namespace slat::perception::detection::test {

const core::FieldModel& field();
sim::render::Renderer& renderer();

struct Frame {
  core::RobotPose pose;
  core::CameraModel camera;
  std::vector<std::uint8_t> yuyv;
  sim::render::Visibility truth;

  YuyvView view() const { return {yuyv, camera.width(), camera.height()}; }
  core::Point2<core::RobotFrame> to_robot(const core::Point2<core::FieldFrame>& p) const {
    return pose.inverse() * p;
  }
};

/// A random frame: a robot somewhere on the field looking about with one of
/// its cameras, other robots and the ball mostly in front of it.
Frame random_frame(std::uint32_t seed);
/// The frame of one camera of a robot at pose, with the head turned so.
Frame render_frame(const core::RobotPose& pose, bool upper, double head_yaw, double head_pitch,
                   const sim::render::RenderScene& scene);

/// Line candidates from the truth's line points (pixel noise, then projected
/// with the camera model) plus a few points on the penalty marks and outliers.
LineCandidates synthetic_line_candidates(const Frame& frame, std::mt19937& rng);
/// Candidates of the visible robots, the ball, the goal posts and clutter.
MovingObjectCandidates synthetic_object_candidates(const Frame& frame, std::mt19937& rng);

/// Accumulated accuracy over many frames.
struct Scores {
  std::vector<double> line_px;  // per sampled point of a detected line: px to the nearest true line
  std::vector<double> circle_error_mm;  // detected circles of truth circles within 3 m
  int circles_truth = 0, circles_found = 0, circles_false = 0;
  std::vector<double> robot_rel_error;  // matched robots within 4 m: error / distance
  std::vector<double> robot_range_bias;  // and their (detected range - true range) / distance
  int robots_truth = 0, robots_found = 0;
  int robot_detections = 0, robot_true_detections = 0;
  int team_known = 0, team_correct = 0;
  std::vector<double> ball_rel_error;
  int balls_truth = 0, balls_found = 0, balls_false = 0;
  int corners = 0, corners_right_type = 0;
  int marks = 0, marks_true = 0, centre_marks = 0, posts = 0, posts_true = 0;

  void add(const Frame& frame, const Detections& detections);
  std::string report() const;
  double line_share_within(double px) const;

 private:
  void add_lines(const Frame& frame, const Detections& detections);
  void add_landmarks(const Frame& frame, const Detections& detections);
  void add_robots(const Frame& frame, const Detections& detections);
  void add_ball(const Frame& frame, const Detections& detections);
};

double percentile(std::vector<double> values, double q);

}  // namespace slat::perception::detection::test
