#pragma once
// Object detection (keyframes only): from the preprocessing's candidates,
// the image and the camera model to Detections, each with a RangeBearing
// measurement whose covariance grows with distance.
//
//   detect_field_features  lines (Hough on the ground points, least squares,
//                          merged), centre circle (RANSAC, known radius),
//                          corners (L/T/X with direction), penalty marks
//   detect_objects         goal posts, robots (scored, team from the jersey),
//                          the ball
//   detect                 both, into one Detections
//
// All ground points are robot-relative (RobotFrame, mm). The functions are
// plain and reentrant: no state between frames, no allocation that outlives
// a call.
#include "slat/core/camera.hpp"
#include "slat/core/yuyv.hpp"
#include "slat/perception/detection/params.hpp"
#include "slat/perception/representations.hpp"

#include <cstdint>
#include <span>
#include <string_view>

namespace slat::perception::detection {

/// A YUYV frame the caller owns (the one view type of core and the
/// preprocessing).
using YuyvView = core::YuyvView;

/// Range, bearing and their covariance of a robot-relative ground point
/// (see MeasurementNoise for the model).
RangeBearing measure(const RobotPoint& p, const MeasurementNoise& noise, double fx);

/// Lines, centre circle, corners and penalty marks into out (lines and
/// landmarks; the other fields are left alone). The image is only used to
/// verify penalty marks (an invalid view skips them).
void detect_field_features(const LineCandidates& candidates, const core::CameraModel& camera,
                           const YuyvView& image, const DetectionParams& params, Detections& out);

/// Goal posts (appended to out's landmarks), robots and the ball. A robot
/// standing on a line or the centre circle already in out (from
/// detect_field_features) has its feet above that marking. Posts are
/// looked for in the candidates that cut the field boundary and, where a
/// hall's carpet ends behind the goal so that no candidate holds them,
/// along the boundary itself.
void detect_objects(const MovingObjectCandidates& candidates, const FieldBoundary& boundary,
                    const core::CameraModel& camera, const YuyvView& image, const DetectionParams& params,
                    Detections& out);

/// Why detect_objects makes no robot of the candidate (before it checks
/// for duplicates, balls and goal posts), or empty if it makes one;
/// field_features are the frame's lines and circle (detect_field_features),
/// which detect_objects looks for the feet above. For tools and tests.
std::string_view robot_rejection(const MovingObjectCandidate& candidate, const core::CameraModel& camera,
                                 const YuyvView& image, const Detections& field_features,
                                 const DetectionParams& params);

/// Everything: out is cleared first.
void detect(const LineCandidates& lines, const MovingObjectCandidates& objects, const FieldBoundary& boundary,
            const core::CameraModel& camera, const YuyvView& image, const DetectionParams& params,
            Detections& out);

}  // namespace slat::perception::detection
