// The tables the background is drawn from: line coverage over the carpet
// (with coarser levels for far pixels), the carpet's grain and the light
// over the room (lamps and sun bands).
#include "render_internal.hpp"

#include "slat/core/angle.hpp"

#include <opencv2/imgproc.hpp>

namespace slat::sim::render {
namespace detail {

// Deterministic smooth noise in [-1, 1] on a coarse grid, upsampled.
cv::Mat smooth_noise(int rows, int cols, int coarse, std::mt19937& rng) {
  std::uniform_real_distribution<float> d(-1.0f, 1.0f);
  cv::Mat small(std::max(2, rows / coarse + 2), std::max(2, cols / coarse + 2), CV_32F);
  for (int r = 0; r < small.rows; ++r) {
    for (int c = 0; c < small.cols; ++c) small.at<float>(r, c) = d(rng);
  }
  cv::Mat big;
  cv::resize(small, big, cv::Size(cols, rows), 0, 0, cv::INTER_CUBIC);
  return big;
}

}  // namespace detail

using namespace detail;

void Renderer::Impl::cover(int ix, int iy, double d, double half_width) {
  const double c = std::clamp((half_width - d) / kLineRes + 0.5, 0.0, 1.0);
  auto& cell = line_cov[static_cast<std::size_t>(iy) * static_cast<std::size_t>(line_w) +
                        static_cast<std::size_t>(ix)];
  cell = std::max(cell, sat(c * 255.0));
}

template <class Distance>
void Renderer::Impl::paint(double x0, double x1, double y0, double y1, double half_width, Distance dist) {
  const int ix0 = std::max(0, static_cast<int>(std::floor((x0 - carpet.x_min) / kLineRes)) - 1);
  const int ix1 = std::min(line_w - 1, static_cast<int>(std::ceil((x1 - carpet.x_min) / kLineRes)) + 1);
  const int iy0 = std::max(0, static_cast<int>(std::floor((y0 - carpet.y_min) / kLineRes)) - 1);
  const int iy1 = std::min(line_h - 1, static_cast<int>(std::ceil((y1 - carpet.y_min) / kLineRes)) + 1);
  for (int iy = iy0; iy <= iy1; ++iy) {
    for (int ix = ix0; ix <= ix1; ++ix) {
      const P2 p(carpet.x_min + (ix + 0.5) * kLineRes, carpet.y_min + (iy + 0.5) * kLineRes);
      cover(ix, iy, dist(p), half_width);
    }
  }
}

void Renderer::Impl::build_lines() {
  // Multiples of 2^(levels - 1), so that every level halves exactly.
  constexpr int align = 1 << (kLineLevels - 1);
  line_w = (static_cast<int>(std::ceil((carpet.x_max - carpet.x_min) / kLineRes)) + align - 1) /
           align * align;
  line_h = (static_cast<int>(std::ceil((carpet.y_max - carpet.y_min) / kLineRes)) + align - 1) /
           align * align;
  line_cov.assign(static_cast<std::size_t>(line_w) * static_cast<std::size_t>(line_h), 0);
  const double hw = field.dimensions().line_width / 2.0;
  for (const auto& l : field.lines()) {
    const auto& s = l.segment;
    paint(std::min(s.a.x, s.b.x) - hw, std::max(s.a.x, s.b.x) + hw, std::min(s.a.y, s.b.y) - hw,
          std::max(s.a.y, s.b.y) + hw, hw, [&](const P2& p) { return s.distance_to(p); });
  }
  const auto& c = field.centre_circle();
  paint(c.centre.x - c.radius - hw, c.centre.x + c.radius + hw, c.centre.y - c.radius - hw,
        c.centre.y + c.radius + hw, hw, [&](const P2& p) { return c.distance_to(p); });
  // Penalty marks and the centre mark: crosses of two size x line_width bars.
  const double half = field.dimensions().penalty_mark_size / 2.0;
  const std::array<P2, 3> marks = {field.penalty_marks()[0], field.penalty_marks()[1],
                                   field.centre_mark()};
  for (const auto& m : marks) {
    paint(m.x - half, m.x + half, m.y - half, m.y + half, hw, [&, m = m](const P2& p) {
      // Bars with square ends: Chebyshev-style distance to each bar.
      const double dh = std::max(std::abs(p.y - m.y), std::abs(p.x - m.x) - (half - hw));
      const double dv = std::max(std::abs(p.x - m.x), std::abs(p.y - m.y) - (half - hw));
      return std::min(dh, dv);
    });
  }
  line_levels[0] = cv::Mat(line_h, line_w, CV_8U, line_cov.data());
  const int aw = line_w >> kAnyShift;
  line_any.assign(static_cast<std::size_t>(aw * (line_h >> kAnyShift)), 0);
  for (int iy = 0; iy < line_h; ++iy) {
    for (int ix = 0; ix < line_w; ++ix) {
      if (line_cov[static_cast<std::size_t>(iy * line_w + ix)] != 0) {
        line_any[static_cast<std::size_t>((iy >> kAnyShift) * aw + (ix >> kAnyShift))] = 1;
      }
    }
  }
  for (int l = 1; l < kLineLevels; ++l) {
    const cv::Mat& prev = line_levels[static_cast<std::size_t>(l - 1)];
    cv::resize(prev, line_levels[static_cast<std::size_t>(l)],
               cv::Size(prev.cols / 2, prev.rows / 2), 0, 0, cv::INTER_AREA);
  }
}

void Renderer::Impl::build_grain(std::mt19937& rng) {
  std::normal_distribution<float> nd(0.0f, 1.0f);
  cv::Mat g(kTexSize, kTexSize, CV_32F);
  for (int r = 0; r < kTexSize; ++r) {
    for (int c = 0; c < kTexSize; ++c) g.at<float>(r, c) = nd(rng);
  }
  cv::Scalar mean, sd;
  cv::meanStdDev(g, mean, sd);
  const double amp = opt.texture ? 16.0 : 0.0;
  // Mipmaps: level l averages 2^l x 2^l texels (its contrast falls as a
  // camera's would; partly given back, as real far carpet keeps some).
  cv::Mat m = g;
  for (int level = 0; level < kGrainLevels; ++level) {
    if (level > 0) cv::resize(m, m, cv::Size(m.cols / 2, m.rows / 2), 0, 0, cv::INTER_AREA);
    const double gain = amp * std::pow(1.4, level);
    auto& tile = grain[static_cast<std::size_t>(level)];
    tile.resize(static_cast<std::size_t>(m.rows * m.cols));
    for (int r = 0; r < m.rows; ++r) {
      for (int c = 0; c < m.cols; ++c) {
        const double v = (static_cast<double>(m.at<float>(r, c)) - mean[0]) / sd[0] * gain;
        tile[static_cast<std::size_t>(r * m.cols + c)] =
            static_cast<std::int8_t>(std::clamp(std::lround(v), -100L, 100L));
      }
    }
  }
}

void Renderer::Impl::build_light(std::mt19937& rng) {
  light_w = static_cast<int>(std::ceil((rx1 - rx0) / kLightRes)) + 1;
  light_h = static_cast<int>(std::ceil((ry1 - ry0) / kLightRes)) + 1;
  light.assign(static_cast<std::size_t>(light_w) * static_cast<std::size_t>(light_h), 128);
  if (!opt.uneven_light) return;
  // Slow variation (lamps) of about +-10 %, and sun patches through windows:
  // long bright bands with soft edges, and a few dim shadow bands.
  const cv::Mat slow = smooth_noise(light_h, light_w, 100, rng);
  std::uniform_real_distribution<double> ud(0.0, 1.0);
  struct Band {
    double nx, ny, offset, half_width, gain;
  };
  std::vector<Band> bands;
  const double angle = core::kPi * (0.15 + 0.2 * ud(rng));
  for (int i = 0; i < 4; ++i) {
    const double off = (ud(rng) - 0.5) * 9000.0;
    bands.push_back({std::cos(angle), std::sin(angle), off, 250.0 + 350.0 * ud(rng), 1.4});
  }
  for (int i = 0; i < 3; ++i) {
    const double off = (ud(rng) - 0.5) * 9000.0;
    bands.push_back({std::cos(angle), std::sin(angle), off, 150.0 + 250.0 * ud(rng), 0.66});
  }
  for (int iy = 0; iy < light_h; ++iy) {
    for (int ix = 0; ix < light_w; ++ix) {
      const double x = rx0 + ix * kLightRes;
      const double y = ry0 + iy * kLightRes;
      double g = 0.97 + 0.09 * static_cast<double>(slow.at<float>(iy, ix));
      for (const auto& b : bands) {
        const double d = std::abs(b.nx * x + b.ny * y - b.offset);
        const double w = std::clamp((b.half_width - d) / 120.0 + 0.5, 0.0, 1.0);
        g *= 1.0 + (b.gain - 1.0) * w;
      }
      light[static_cast<std::size_t>(iy * light_w + ix)] = sat(g * 128.0);
    }
  }
}

}  // namespace slat::sim::render
