#include "slat/perception/keyframe/assignment.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>

namespace slat::perception::keyframe {

// The Hungarian method with row and column potentials (Kuhn-Munkres in its
// O(n^3) shortest-augmenting-path form), minimising cost = max - weight on
// the matrix padded to a square with zeros.
std::vector<int> max_weight_assignment(const Eigen::MatrixXd& weights) {
  const auto rows = static_cast<int>(weights.rows());
  const auto cols = static_cast<int>(weights.cols());
  std::vector<int> assigned(static_cast<std::size_t>(rows), -1);
  if (rows == 0 || cols == 0) return assigned;
  if (!weights.allFinite() || weights.minCoeff() < 0.0) {
    throw std::invalid_argument("max_weight_assignment: weights must be finite and >= 0");
  }
  const int n = std::max(rows, cols);
  const double top = weights.maxCoeff();
  const auto cost = [&](int r, int c) {  // 1-based, padded
    const bool real = r <= rows && c <= cols;
    return top - (real ? weights(r - 1, c - 1) : 0.0);
  };
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const auto size = static_cast<std::size_t>(n + 1);
  std::vector<double> u(size, 0.0), v(size, 0.0);
  std::vector<int> row_of_col(size, 0), way(size, 0);
  for (int r = 1; r <= n; ++r) {
    row_of_col[0] = r;
    int col = 0;
    std::vector<double> min_reduced(size, kInf);
    std::vector<char> used(size, 0);
    do {
      used[static_cast<std::size_t>(col)] = 1;
      const int row = row_of_col[static_cast<std::size_t>(col)];
      double delta = kInf;
      int next = 0;
      for (int c = 1; c <= n; ++c) {
        const auto ci = static_cast<std::size_t>(c);
        if (used[ci]) continue;
        const double reduced = cost(row, c) - u[static_cast<std::size_t>(row)] - v[ci];
        if (reduced < min_reduced[ci]) {
          min_reduced[ci] = reduced;
          way[ci] = col;
        }
        if (min_reduced[ci] < delta) {
          delta = min_reduced[ci];
          next = c;
        }
      }
      for (int c = 0; c <= n; ++c) {
        const auto ci = static_cast<std::size_t>(c);
        if (used[ci]) {
          u[static_cast<std::size_t>(row_of_col[ci])] += delta;
          v[ci] -= delta;
        } else {
          min_reduced[ci] -= delta;
        }
      }
      col = next;
    } while (row_of_col[static_cast<std::size_t>(col)] != 0);
    do {  // augment along the path found
      const int previous = way[static_cast<std::size_t>(col)];
      row_of_col[static_cast<std::size_t>(col)] = row_of_col[static_cast<std::size_t>(previous)];
      col = previous;
    } while (col != 0);
  }
  for (int c = 1; c <= cols; ++c) {
    const int r = row_of_col[static_cast<std::size_t>(c)];
    if (r >= 1 && r <= rows && weights(r - 1, c - 1) > 0.0) assigned[static_cast<std::size_t>(r - 1)] = c - 1;
  }
  return assigned;
}

}  // namespace slat::perception::keyframe
