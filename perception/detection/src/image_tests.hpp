#pragma once
// Colour tests on the image, for verifying what the candidates suggest.
#include "slat/perception/detection/detection.hpp"

#include <algorithm>
#include <cstdlib>

namespace slat::perception::detection::internal {

inline bool is_white(const YuyvView::Yuv& p, const ColorParams& c, int y_min) {
  return p.y >= y_min && std::abs(p.u - 128) <= c.white_chroma_max && std::abs(p.v - 128) <= c.white_chroma_max;
}
inline bool is_white(const YuyvView::Yuv& p, const ColorParams& c) { return is_white(p, c, c.white_y_min); }

inline bool is_black(const YuyvView::Yuv& p, const ColorParams& c) {
  return p.y <= c.black_y_max && std::abs(p.u - 128) <= c.black_chroma_max && std::abs(p.v - 128) <= c.black_chroma_max;
}

inline bool is_field(const YuyvView::Yuv& p, const ColorParams& c) {
  return p.u <= c.field_u_max && p.v <= c.field_v_max && p.y > 25;
}

/// Whether the disk of 0.9 radius_px around the centre (px) looks like a
/// ball: little carpet, enough of the ball's white and of its black patches,
/// told apart by their brightness (see BallParams). In ball.cpp.
bool looks_like_a_ball(const YuyvView& image, const DetectionParams& params, Eigen::Vector2d centre, double radius_px);

struct Box {
  int u0 = 0, v0 = 0, u1 = -1, v1 = -1;  // inclusive
  bool empty() const { return u1 < u0 || v1 < v0; }
  Box clipped(int width, int height) const {
    return {std::max(u0, 0), std::max(v0, 0), std::min(u1, width - 1), std::min(v1, height - 1)};
  }
};

/// Share of pixels (sampled every step pixels) of box that pass test.
template <class Test>
double share(const YuyvView& image, const Box& box, int step, Test test) {
  const Box b = box.clipped(image.width, image.height);
  if (b.empty()) return 0.0;
  int hits = 0, total = 0;
  for (int v = b.v0; v <= b.v1; v += step) {
    for (int u = b.u0; u <= b.u1; u += step) {
      hits += test(image.at(u, v)) ? 1 : 0;
      ++total;
    }
  }
  return total > 0 ? static_cast<double>(hits) / total : 0.0;
}

}  // namespace slat::perception::detection::internal
