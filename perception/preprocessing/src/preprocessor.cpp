// The preprocessing's stages in the order of the data path, each timed:
// segmentation, field boundary, line candidates, moving-object candidates.
#include "slat/perception/preprocessing/preprocessing.hpp"

#include <chrono>

namespace slat::perception::preprocessing {

namespace {
double ms_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
      .count();
}
}  // namespace

void Preprocessor::run(const YuyvView& frame, const core::CameraModel& camera,
                       PreprocessingOutput& out) {
  using clock = std::chrono::steady_clock;
  auto t = clock::now();
  segment(frame, camera, table_, classes_);
  out.segmentation_ms = ms_since(t);
  out.camera_matrix = camera_matrix(camera);
  t = clock::now();
  out.boundary = find_field_boundary(classes_, frame, camera, params_.boundary);
  out.boundary_ms = ms_since(t);
  t = clock::now();
  out.lines = find_line_candidates(classes_, out.boundary, camera, params_.lines);
  out.lines_ms = ms_since(t);
  t = clock::now();
  out.objects = find_moving_objects(classes_, out.boundary, camera, params_.objects);
  remove_lines_in_objects(out.lines, out.objects);
  out.objects_ms = ms_since(t);
}

}  // namespace slat::perception::preprocessing
