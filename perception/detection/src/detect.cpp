// The detection's entry points: the field features, then the objects (the
// ball, goal posts, robots, in that order: each claims its candidates).
#include "objects.hpp"
#include "slat/perception/detection/detection.hpp"

#include <algorithm>
#include <vector>

namespace slat::perception::detection {

void detect_objects(const MovingObjectCandidates& candidates, const FieldBoundary& boundary,
                    const core::CameraModel& camera, const YuyvView& image, const DetectionParams& params,
                    Detections& out) {
  const std::size_t n = std::min<std::size_t>(candidates.count, MovingObjectCandidates::kMax);
  internal::CandidatesLeft left{{candidates.candidates.data(), n}, std::vector<char>(n, 0)};
  out.ball = internal::detect_ball(left, camera, image, params);
  if (image.valid()) internal::detect_posts(left, boundary, camera, image, params, out);
  internal::detect_robots(left, camera, image, params, out);
}

void detect(const LineCandidates& lines, const MovingObjectCandidates& objects, const FieldBoundary& boundary,
            const core::CameraModel& camera, const YuyvView& image, const DetectionParams& params, Detections& out) {
  out = Detections{};
  detect_field_features(lines, camera, image, params, out);
  detect_objects(objects, boundary, camera, image, params, out);
}

}  // namespace slat::perception::detection