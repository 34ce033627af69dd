#pragma once
// YUYV (YUV422) buffers as OpenCV images: for tools, tests and debugging.
#include "slat/sim/render/renderer.hpp"

#include <opencv2/core.hpp>

#include <cstdint>
#include <span>
#include <utility>

namespace slat::sim::render {

/// A BGR image of a YUYV buffer (full-range BT.601, as JPEG); throws
/// RenderError if the buffer does not hold yuyv_size(width, height) bytes.
cv::Mat yuyv_to_bgr(std::span<const std::uint8_t> yuyv, int width, int height);

/// A 3-channel full-resolution Y, U, V image (each pixel gets its pair's U, V).
cv::Mat yuyv_to_yuv(std::span<const std::uint8_t> yuyv, int width, int height);

/// Y, U, V of pixel (u, v) of a YUYV buffer (no bounds check beyond an assert).
inline Yuv yuyv_at(std::span<const std::uint8_t> yuyv, int width, int u, int v) {
  const std::size_t pair = (static_cast<std::size_t>(v) * static_cast<std::size_t>(width) +
                            static_cast<std::size_t>(u)) /
                           2u * 4u;
  return {yuyv[pair + ((u & 1) != 0 ? 2u : 0u)], yuyv[pair + 1], yuyv[pair + 3]};
}

/// BGR -> YUYV, the inverse of yuyv_to_bgr (for feeding real images through
/// the same path).
void bgr_to_yuyv(const cv::Mat& bgr, std::span<std::uint8_t> yuyv);

}  // namespace slat::sim::render
