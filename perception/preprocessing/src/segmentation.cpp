#include "slat/perception/preprocessing/preprocessing.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>

namespace slat::perception::preprocessing {

void check_frame(const YuyvView& frame, const core::CameraModel& camera) {
  const auto size = [](int w, int h) { return std::to_string(w) + "x" + std::to_string(h); };
  if (frame.width <= 0 || frame.height <= 0 || frame.width > 4096 || frame.height > 4096) {
    throw FrameError("frame: size " + size(frame.width, frame.height) +
                     " is not a usable image size");
  }
  if (frame.width % 2 != 0) {
    throw FrameError("frame: width " + std::to_string(frame.width) +
                     " is odd, YUYV needs pixel pairs");
  }
  const std::size_t expected =
      static_cast<std::size_t>(frame.width) * static_cast<std::size_t>(frame.height) * 2u;
  if (frame.data.size() != expected) {
    throw FrameError("frame: " + size(frame.width, frame.height) + " YUYV needs " +
                     std::to_string(expected) + " bytes, got " +
                     std::to_string(frame.data.size()));
  }
  if (camera.width() != frame.width || camera.height() != frame.height) {
    throw FrameError("frame: " + size(frame.width, frame.height) + " but the camera model is " +
                     size(camera.width(), camera.height()));
  }
}

int first_ground_row(const core::CameraModel& camera) {
  // The ground's rows are a suffix of the image (the horizon is one line),
  // so the first row touching the ground is found by bisection.
  int lo = 0;
  int hi = camera.height();
  if (camera.row_touches_ground(0.0)) return 0;
  if (!camera.row_touches_ground(camera.height() - 1)) return camera.height();
  while (hi - lo > 1) {
    const int mid = (lo + hi) / 2;
    if (camera.row_touches_ground(mid)) {
      hi = mid;
    } else {
      lo = mid;
    }
  }
  return hi;
}

void segment(const YuyvView& frame, const core::CameraModel& camera, const ColorTable& table,
             ClassImage& out) {
  check_frame(frame, camera);
  out.width = frame.width / 2;
  out.height = frame.height;
  out.classes.resize(static_cast<std::size_t>(out.width) * static_cast<std::size_t>(out.height));
  out.first_ground_row = first_ground_row(camera);
  const std::size_t sky =
      static_cast<std::size_t>(out.first_ground_row) * static_cast<std::size_t>(out.width);
  std::fill(out.classes.begin(), out.classes.begin() + static_cast<std::ptrdiff_t>(sky),
            ColorClass::other);
  const std::uint8_t* src = frame.data.data() + sky * 4u;
  ColorClass* dst = out.classes.data() + sky;
  ColorClass* const end = out.classes.data() + out.classes.size();
  for (; dst != end; ++dst, src += 4) {
    const auto y = static_cast<std::uint8_t>((src[0] + src[2] + 1) / 2);
    *dst = table.classify(y, src[1], src[3]);
  }
}

CameraMatrix camera_matrix(const core::CameraModel& camera) {
  CameraMatrix m;
  const auto& in = camera.intrinsics();
  m.width = static_cast<std::uint16_t>(in.width);
  m.height = static_cast<std::uint16_t>(in.height);
  m.fx = in.fx;
  m.fy = in.fy;
  m.cx = in.cx;
  m.cy = in.cy;
  m.extrinsics = camera.extrinsics();
  if (const auto ends = camera.horizon_endpoints()) {
    m.horizon_v_left = static_cast<float>(ends->first.y());
    m.horizon_v_right = static_cast<float>(ends->second.y());
  } else {
    const float v = camera.is_row_below_horizon(0.0) ? -1e6f : 1e6f;
    m.horizon_v_left = v;
    m.horizon_v_right = v;
  }
  return m;
}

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

void remove_lines_in_objects(LineCandidates& lines, const MovingObjectCandidates& objects) {
  std::uint32_t kept = 0;
  for (std::uint32_t i = 0; i < lines.count; ++i) {
    const Pixel& p = lines.points[i].pixel;
    bool inside = false;
    for (std::uint32_t k = 0; k < objects.count && !inside; ++k) {
      const auto& o = objects.candidates[k];
      inside = p.u >= o.u0 && p.u <= o.u1 && p.v >= o.v0 && p.v <= o.v1;
    }
    if (!inside) lines.points[kept++] = lines.points[i];
  }
  lines.count = kept;
}

}  // namespace slat::perception::preprocessing
