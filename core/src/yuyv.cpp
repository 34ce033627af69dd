#include "slat/core/yuyv.hpp"

#include <opencv2/imgproc.hpp>

#include <stdexcept>
#include <string>
#include <utility>

namespace slat::core {

namespace {

void check_size(std::size_t given, int width, int height) {
  if (width <= 0 || height <= 0 || width % 2 != 0 || given != yuyv_size(width, height)) {
    throw std::invalid_argument("YUYV buffer of " + std::to_string(given) + " bytes does not fit a " +
                      std::to_string(width) + "x" + std::to_string(height) +
                      " image (expected " +
                      std::to_string(width > 0 && height > 0 ? yuyv_size(width, height) : 0) +
                      " bytes, even width)");
  }
}

}  // namespace

cv::Mat yuyv_to_bgr(std::span<const std::uint8_t> yuyv, int width, int height) {
  check_size(yuyv.size(), width, height);
  // The NAO's YUV is full range (as JPEG's YCbCr), which OpenCV's YUYV
  // conversions are not: go through YCrCb.
  cv::Mat ycrcb(height, width, CV_8UC3);
  for (int v = 0; v < height; ++v) {
    auto* row = ycrcb.ptr<cv::Vec3b>(v);
    for (int u = 0; u < width; ++u) {
      const Yuv p = yuyv_at(yuyv, width, u, v);
      row[u] = cv::Vec3b(p.y, p.v, p.u);
    }
  }
  cv::Mat bgr;
  cv::cvtColor(ycrcb, bgr, cv::COLOR_YCrCb2BGR);
  return bgr;
}

cv::Mat yuyv_to_yuv(std::span<const std::uint8_t> yuyv, int width, int height) {
  check_size(yuyv.size(), width, height);
  cv::Mat out(height, width, CV_8UC3);
  for (int v = 0; v < height; ++v) {
    auto* row = out.ptr<cv::Vec3b>(v);
    for (int u = 0; u < width; ++u) {
      const Yuv p = yuyv_at(yuyv, width, u, v);
      row[u] = cv::Vec3b(p.y, p.u, p.v);
    }
  }
  return out;
}

void bgr_to_yuyv(const cv::Mat& bgr, std::span<std::uint8_t> yuyv) {
  check_size(yuyv.size(), bgr.cols, bgr.rows);
  cv::Mat yuv;
  cv::cvtColor(bgr, yuv, cv::COLOR_BGR2YCrCb);
  cv::Mat planes[3];
  cv::split(yuv, planes);
  std::swap(planes[1], planes[2]);
  cv::merge(planes, 3, yuv);
  std::size_t k = 0;
  for (int v = 0; v < yuv.rows; ++v) {
    const auto* row = yuv.ptr<cv::Vec3b>(v);
    for (int u = 0; u + 1 < yuv.cols; u += 2) {
      yuyv[k++] = row[u][0];
      yuyv[k++] = static_cast<std::uint8_t>((row[u][1] + row[u + 1][1] + 1) / 2);
      yuyv[k++] = row[u + 1][0];
      yuyv[k++] = static_cast<std::uint8_t>((row[u][2] + row[u + 1][2] + 1) / 2);
    }
  }
}

}  // namespace slat::core
