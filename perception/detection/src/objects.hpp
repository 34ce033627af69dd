#pragma once
// What the ball, goal-post and robot detections share (internal to the
// detection library): the candidate's box, rays at a height above the
// ground, and each object's step of detect_objects (detect.cpp chains them:
// the ball first, then posts, then robots among the candidates left).
#include "image_tests.hpp"
#include "slat/perception/detection/detection.hpp"

#include <cmath>
#include <optional>
#include <span>
#include <vector>

namespace slat::perception::detection::internal {

inline Box box_of(const MovingObjectCandidate& c) { return {c.u0, c.v0, c.u1, c.v1}; }
inline double box_width(const MovingObjectCandidate& c) { return c.u1 - c.u0 + 1.0; }
inline double box_height(const MovingObjectCandidate& c) { return c.v1 - c.v0 + 1.0; }

/// Where the ray through pixel (u, v) meets the plane z = height (robot frame).
inline std::optional<Eigen::Vector3d> ray_at_height(const core::CameraModel& camera, double u, double v, double height) {
  const core::RobotRay ray = camera.pixel_to_ray(u, v);
  const double dz = ray.direction.z();
  const double rise = height - ray.origin.z;
  if (std::abs(dz) < 1e-9 || rise / dz <= 0.0) return std::nullopt;
  return ray.origin.vec() + (rise / dz) * ray.direction;
}

inline double camera_distance(const core::CameraModel& camera, const Eigen::Vector3d& p) {
  return (p - camera.extrinsics().translation()).norm();
}

/// The candidates of a frame (the first count of MovingObjectCandidates) and
/// which of them an object already claimed (a ball's, a goal's).
struct CandidatesLeft {
  std::span<const MovingObjectCandidate> all;
  std::vector<char> used;
};

/// The ball: the nearest candidate that is one (ball.cpp). It claims its
/// candidate when the candidate is the ball's alone.
DetectedBall detect_ball(CandidatesLeft& candidates, const core::CameraModel& camera, const YuyvView& image,
                         const DetectionParams& params);

/// Goal posts into out's landmarks, from the candidates that cut the field
/// boundary (claimed) and along the boundary itself (posts.cpp). Needs the
/// image.
void detect_posts(CandidatesLeft& candidates, const FieldBoundary& boundary, const core::CameraModel& camera,
                  const YuyvView& image, const DetectionParams& params, Detections& out);

/// Robots from the candidates left, out's lines and circle telling where
/// the feet are (robots.cpp).
void detect_robots(const CandidatesLeft& candidates, const core::CameraModel& camera, const YuyvView& image,
                   const DetectionParams& params, Detections& out);

}  // namespace slat::perception::detection::internal
