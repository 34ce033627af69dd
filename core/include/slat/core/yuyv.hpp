#pragma once
// YUYV (YUV422) images as the NAO's cameras deliver them: bytes Y0 U Y1 V per
// pixel pair, full-range BT.601 (as JPEG's YCbCr). Conversions to and from
// OpenCV images, for the simulator's renders, the image-file frame source,
// tools and tests (target slat::core_image, which links OpenCV).
#include <opencv2/core.hpp>

#include <cstddef>
#include <cstdint>
#include <span>

namespace slat::core {

struct Yuv {
  std::uint8_t y = 0;
  std::uint8_t u = 128;
  std::uint8_t v = 128;
};

/// The YUYV buffer size of a width x height image.
constexpr std::size_t yuyv_size(int width, int height) {
  return static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 2u;
}

/// Y, U, V of pixel (u, v) of a YUYV buffer (no bounds check).
inline Yuv yuyv_at(std::span<const std::uint8_t> yuyv, int width, int u, int v) {
  const std::size_t pair = (static_cast<std::size_t>(v) * static_cast<std::size_t>(width) +
                            static_cast<std::size_t>(u)) /
                           2u * 4u;
  return {yuyv[pair + ((u & 1) != 0 ? 2u : 0u)], yuyv[pair + 1], yuyv[pair + 3]};
}

/// A YUYV frame the caller owns, as the perception stages take it: the bytes,
/// width and height (an aggregate: {bytes, width, height}).
struct YuyvView {
  using Yuv = core::Yuv;
  std::span<const std::uint8_t> data;
  int width = 0;
  int height = 0;

  /// A positive, even width, and yuyv_size(width, height) bytes.
  bool valid() const {
    return width > 0 && height > 0 && (width % 2) == 0 && data.size() == yuyv_size(width, height);
  }
  /// Pixel (u, v), which must be inside the image.
  Yuv at(int u, int v) const { return yuyv_at(data, width, u, v); }
};

/// A BGR image of a YUYV buffer; throws std::invalid_argument (naming both
/// sizes) if the buffer does not hold yuyv_size(width, height) bytes or the
/// width is odd.
cv::Mat yuyv_to_bgr(std::span<const std::uint8_t> yuyv, int width, int height);

/// A 3-channel full-resolution Y, U, V image (each pixel gets its pair's U, V).
cv::Mat yuyv_to_yuv(std::span<const std::uint8_t> yuyv, int width, int height);

/// BGR -> YUYV, the inverse of yuyv_to_bgr (real images through the same path).
void bgr_to_yuyv(const cv::Mat& bgr, std::span<std::uint8_t> yuyv);

}  // namespace slat::core
