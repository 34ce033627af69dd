#pragma once
// A straight segment between two points of one frame.
#include "slat/core/point.hpp"

#include <algorithm>

namespace slat::core {

template <class Frame>
struct Segment2 {
  Point2<Frame> a;
  Point2<Frame> b;

  double length() const { return distance(a, b); }
  /// Unit vector from a to b (zero for a degenerate segment).
  Eigen::Vector2d direction() const { return (b - a).normalized(); }

  Point2<Frame> closest_point(const Point2<Frame>& p) const {
    const Eigen::Vector2d ab = b - a;
    const double len2 = ab.squaredNorm();
    if (len2 == 0.0) return a;
    const double s = std::clamp((p - a).dot(ab) / len2, 0.0, 1.0);
    return a + s * ab;
  }
  double distance_to(const Point2<Frame>& p) const { return distance(p, closest_point(p)); }
};

}  // namespace slat::core
