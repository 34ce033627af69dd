#include "slat/perception/keyframe/entropy.hpp"

#include <cmath>

namespace slat::perception::keyframe {

double normalized_entropy(std::span<const double> probabilities) {
  if (probabilities.size() < 2) return 0.0;
  double h = 0.0;
  for (const double p : probabilities) {
    if (p > 0.0) h -= p * std::log2(p);
  }
  return h / std::log2(static_cast<double>(probabilities.size()));
}

double binary_entropy(double p) {
  if (p <= 0.0 || p >= 1.0) return 0.0;
  return -p * std::log2(p) - (1.0 - p) * std::log2(1.0 - p);
}

}  // namespace slat::perception::keyframe
