#pragma once
// Maximum-weight one-to-one assignment between two sets (the bipartite
// matching step of thesis §4.2.1). The sets here are small (at most 16
// moving-object candidates per frame), so the O(n^3) Hungarian method on the
// padded square matrix is exact and cheap. Boost.Graph's
// maximum_weighted_matching (Debian's Boost 1.74) is not used: it returns
// wrong matchings on bipartite graphs (boostorg/graph#306, #399).
#include <Eigen/Core>

#include <vector>

namespace slat::perception::keyframe {

/// For each row i the column assigned to it, or -1 where the best
/// assignment leaves it without a partner of positive weight. Weights must
/// be finite and >= 0; a pair of weight 0 counts as no pair.
std::vector<int> max_weight_assignment(const Eigen::MatrixXd& weights);

}  // namespace slat::perception::keyframe
