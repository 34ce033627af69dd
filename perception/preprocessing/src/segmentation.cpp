// Colour segmentation: the frame's pixel pairs classified by the colour
// table into a half-width class image, below the horizon only.
#include "slat/perception/preprocessing/preprocessing.hpp"

#include <algorithm>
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

}  // namespace slat::perception::preprocessing
