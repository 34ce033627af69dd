// What the camera adds: motion blur while the head turns, vignetting, the
// demosaicing's smoothing of Y, sensor noise, and the YUYV packing.
#include "render_internal.hpp"

#include <opencv2/imgproc.hpp>

namespace slat::sim::render {

using namespace detail;

void Renderer::Impl::build_noise(std::mt19937& rng) {
  std::normal_distribution<float> nd(0.0f, 1.0f);
  noise.resize(kNoiseSize);
  for (auto& n : noise) {
    n = static_cast<std::int8_t>(std::clamp(std::lround(static_cast<double>(nd(rng)) * opt.noise_sigma), -127L, 127L));
  }
}

void Renderer::Impl::motion_blur(double turn_rate_rad_s) {
  // Motion blur along the rows while the head turns.
  const double blur = std::abs(turn_rate_rad_s) * opt.exposure_s * k.fx;
  if (std::isfinite(blur) && blur >= 1.5) {
    const int kw = std::min(k.width / 4, static_cast<int>(std::lround(blur)));
    if (kw >= 2) cv::blur(img, img, cv::Size(kw, 1), cv::Point(-1, -1), cv::BORDER_REPLICATE);
  }
}

const cv::Mat& Renderer::Impl::vignette_for(int w, int h) {
  if (vignette.cols != w || vignette.rows != h) {
    vignette.create(h, w, CV_16U);
    const double cx = (w - 1) / 2.0, cy = (h - 1) / 2.0;
    const double r2max = cx * cx + cy * cy;
    for (int v = 0; v < h; ++v) {
      for (int u = 0; u < w; ++u) {
        const double r2 = ((u - cx) * (u - cx) + (v - cy) * (v - cy)) / r2max;
        const double gain = opt.vignetting ? 1.06 - 0.2 * r2 : 1.0;
        vignette.at<std::uint16_t>(v, u) = static_cast<std::uint16_t>(std::lround(gain * 256.0));
      }
    }
  }
  return vignette;
}

void Renderer::Impl::pack(std::span<std::uint8_t> yuyv, std::uint64_t frame) {
  const cv::Mat& vig = vignette_for(k.width, k.height);
  const std::size_t wrap = kNoiseSize - 1;
  std::size_t off = static_cast<std::size_t>((frame * 0x9E3779B97F4A7C15ull) >> 40) & wrap;
  const std::int8_t* nz = noise.data();
  const bool with_noise = opt.noise;
  std::uint8_t* dst = yuyv.data();
  for (int v = 0; v < k.height; ++v) {
    const std::uint8_t* s = img.ptr<std::uint8_t>(v);
    const std::uint16_t* g = vig.ptr<std::uint16_t>(v);
    const int w = k.width;
    for (int u = 0; u < w; u += 2) {
      // A mild horizontal smoothing of Y, as the camera's demosaicing does.
      const int l = u > 0 ? s[3 * (u - 1)] : s[3 * u];
      const int y0c = s[3 * u];
      const int y1c = s[3 * u + 3];
      const int r = u + 2 < w ? s[3 * (u + 2)] : y1c;
      int y0 = ((l + 2 * y0c + y1c + 2) >> 2) * g[u] >> 8;
      int y1 = ((y0c + 2 * y1c + r + 2) >> 2) * g[u + 1] >> 8;
      int uu = (s[3 * u + 1] + s[3 * u + 4] + 1) >> 1;
      int vv = (s[3 * u + 2] + s[3 * u + 5] + 1) >> 1;
      if (with_noise) {
        y0 += nz[off];
        y1 += nz[(off + 1) & wrap];
        uu += nz[(off + 2) & wrap] / 2;
        vv += nz[(off + 3) & wrap] / 2;
        off = (off + 4) & wrap;
      }
      dst[0] = sat(y0);
      dst[1] = sat(uu);
      dst[2] = sat(y1);
      dst[3] = sat(vv);
      dst += 4;
    }
  }
}

}  // namespace slat::sim::render
