#pragma once
// Shannon entropy (thesis eq. 4.1) in the two forms the gate uses.
#include <span>

namespace slat::perception::keyframe {

/// -sum p log2 p over a distribution, divided by log2 of its size (the
/// "normalised" or metric entropy of eq. 4.7), so that it lies in [0, 1]
/// whatever the number of outcomes; 0 for a single outcome. Zero
/// probabilities contribute nothing (p log p -> 0).
double normalized_entropy(std::span<const double> probabilities);

/// The entropy of a two-outcome distribution {p, 1 - p} in bits (eq. 4.9).
double binary_entropy(double p);

}  // namespace slat::perception::keyframe
