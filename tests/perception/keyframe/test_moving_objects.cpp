// The moving-object term (thesis §4.2): eq. 4.2-4.7, the matching and the
// epsilon merge.
#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <random>

#include "slat/perception/keyframe/assignment.hpp"
#include "slat/perception/keyframe/entropy.hpp"
#include "slat/perception/keyframe/moving_objects.hpp"

using namespace slat::perception;
using namespace slat::perception::keyframe;

namespace {

MovingObjectParams thesis_params() {
  MovingObjectParams p;
  p.max_speed_mm_s = 300;
  p.predicted_range_mm = 900;  // dt = 3 s
  p.epsilon = 0.05;
  return p;
}

const Eigen::Vector2d kStill{0, 0};

}  // namespace

TEST(Entropy, UniformIsOneAndCertainIsZero) {
  EXPECT_NEAR(normalized_entropy(std::vector<double>{0.25, 0.25, 0.25, 0.25}), 1.0, 1e-12);
  EXPECT_NEAR(normalized_entropy(std::vector<double>{1.0, 0.0, 0.0}), 0.0, 1e-12);
  EXPECT_EQ(normalized_entropy(std::vector<double>{1.0}), 0.0);
  EXPECT_NEAR(binary_entropy(0.5), 1.0, 1e-12);
  EXPECT_EQ(binary_entropy(0.0), 0.0);
  EXPECT_NEAR(binary_entropy(0.25), 0.811278, 1e-6);
}

// The thesis's example (§4.2.1, Figure 4.3): v_max 300 mm/s, own speed
// 200 mm/s forward, dt 3 s; a still object appears 300 mm further back.
TEST(MovingObjects, ThesisRelativeVelocityExample) {
  const auto p = thesis_params();
  const RobotPoint then{1000, 0}, now{700, 0};
  EXPECT_NEAR(similarity(then, now, kStill, p), 2.0 / 3.0, 1e-9);           // r = PR = 900
  EXPECT_NEAR(similarity(then, now, {200, 0}, p), 0.8, 1e-9);               // r = (300 + 200) 3
  EXPECT_NEAR(predicted_range({-300, 0}, {200, 0}, p), 1500, 1e-9);
  EXPECT_NEAR(predicted_range({300, 0}, {200, 0}, p), 300, 1e-9);           // along own motion: narrower
  EXPECT_NEAR(predicted_range({0, 300}, {200, 0}, p), 900, 1e-9);           // across it: unchanged
}

TEST(MovingObjects, SimilarityFallsWithDistanceAndIsZeroBeyondTheRange) {
  const auto p = thesis_params();
  const RobotPoint u{1500, 300};
  EXPECT_EQ(similarity(u, u, {250, 0}, p), 1.0);
  double previous = 1.0;
  for (double d = 50; d <= 850; d += 50) {
    const double s = similarity(u, {u.x, u.y + d}, kStill, p);
    EXPECT_LT(s, previous) << d;
    EXPECT_GE(s, 0.0);
    previous = s;
  }
  EXPECT_EQ(similarity(u, {u.x, u.y + 901}, kStill, p), 0.0);
  // Own speed above v_max along the path: r < 0, no similarity at all.
  EXPECT_EQ(similarity(u, {u.x + 10, u.y}, {400, 0}, p), 0.0);
}

TEST(Assignment, MatchesBruteForceOnRandomMatrices) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> weight(0.0, 1.0);
  std::bernoulli_distribution absent(0.3);
  for (int trial = 0; trial < 300; ++trial) {
    const int rows = 1 + trial % 5, cols = 1 + (trial / 5) % 6;
    Eigen::MatrixXd w(rows, cols);
    for (int r = 0; r < rows; ++r)
      for (int c = 0; c < cols; ++c) w(r, c) = absent(rng) ? 0.0 : weight(rng);
    const auto assigned = max_weight_assignment(w);
    double total = 0;
    std::vector<int> used;
    for (int r = 0; r < rows; ++r) {
      const int c = assigned[static_cast<std::size_t>(r)];
      if (c < 0) continue;
      EXPECT_GT(w(r, c), 0.0);
      EXPECT_EQ(std::count(used.begin(), used.end(), c), 0) << "column used twice";
      used.push_back(c);
      total += w(r, c);
    }
    // Brute force over all injective maps of the columns onto the rows.
    std::vector<int> perm(static_cast<std::size_t>(std::max(rows, cols)));
    std::iota(perm.begin(), perm.end(), 0);
    double best = 0;
    do {
      double sum = 0;
      for (int r = 0; r < rows; ++r) {
        const int c = perm[static_cast<std::size_t>(r)];
        if (c < cols) sum += w(r, c);
      }
      best = std::max(best, sum);
    } while (std::next_permutation(perm.begin(), perm.end()));
    EXPECT_NEAR(total, best, 1e-9) << "trial " << trial;
  }
}

TEST(Assignment, RefusesNegativeWeights) {
  Eigen::MatrixXd w(1, 1);
  w << -0.1;
  EXPECT_THROW(max_weight_assignment(w), std::invalid_argument);
  EXPECT_TRUE(max_weight_assignment(Eigen::MatrixXd(0, 3)).empty());
}

TEST(MovingObjects, NoCurrentCandidatesIsNoInformation) {
  const std::vector<RobotPoint> keyframe{{1000, 0}, {2000, 500}};
  const auto term = moving_object_term(keyframe, {}, kStill, thesis_params());
  EXPECT_EQ(term.entropy, 0.0);
  EXPECT_EQ(term.background, 1.0);
  EXPECT_EQ(term.outcomes, 1);
}

TEST(MovingObjects, AllNewCandidatesGiveEntropyOne) {
  const std::vector<RobotPoint> current{{1000, 0}, {2000, 500}, {3000, -800}};
  const auto term = moving_object_term({}, current, kStill, thesis_params());
  EXPECT_NEAR(term.entropy, 1.0, 1e-12);
  EXPECT_TRUE(term.matches.empty());
  EXPECT_EQ(term.outcomes, 4);
  for (const double p : term.candidate_probability) EXPECT_NEAR(p, 0.25, 1e-12);
  EXPECT_NEAR(term.background, 0.25, 1e-12);
}

TEST(MovingObjects, IdenticalCandidatesMergeIntoTheBackground) {
  const std::vector<RobotPoint> both{{1000, 0}, {2000, 500}, {3000, -800}};
  const auto term = moving_object_term(both, both, kStill, thesis_params());
  EXPECT_EQ(term.entropy, 0.0);
  EXPECT_EQ(term.matches.size(), 3u);
  for (const auto& m : term.matches) {
    EXPECT_EQ(m.current, m.keyframe);
    EXPECT_EQ(m.similarity, 1.0);
  }
  EXPECT_EQ(std::count(term.merged.begin(), term.merged.end(), true), 3);
  EXPECT_EQ(term.outcomes, 1);
}

// Figure 4.5: one new robot next to still ones. With the merge (our reading
// of §4.2.2) the new robot alone against the background gives H_MO = 1;
// without it, it would be lost below tau.
TEST(MovingObjects, ANewRobotNextToStillOnesStandsOut) {
  const std::vector<RobotPoint> still{{1000, 0}, {2000, 500}};
  auto current = still;
  current.push_back({1500, -1200});
  const auto term = moving_object_term(still, current, kStill, thesis_params());
  EXPECT_NEAR(term.entropy, 1.0, 1e-12);
  EXPECT_EQ(term.outcomes, 2);
  EXPECT_TRUE(term.merged[0] && term.merged[1] && !term.merged[2]);
  EXPECT_NEAR(term.candidate_probability[2], 0.5, 1e-12);
}

TEST(MovingObjects, EpsilonDecidesWhatMerges) {
  // Both moved 90 mm: s = 0.9, p = 0.1/3 = 0.033 over X.
  const std::vector<RobotPoint> keyframe{{1000, 0}, {2000, 500}};
  const std::vector<RobotPoint> current{{1000, 90}, {2000, 590}};
  auto p = thesis_params();
  p.epsilon = 0.05;
  auto term = moving_object_term(keyframe, current, kStill, p);
  EXPECT_EQ(term.outcomes, 1);
  EXPECT_EQ(term.entropy, 0.0);
  p.epsilon = 0.01;  // kept: recomputed over |X| = 3, p = 0.1/3 each
  term = moving_object_term(keyframe, current, kStill, p);
  EXPECT_EQ(term.outcomes, 3);
  EXPECT_NEAR(term.candidate_probability[0], 0.1 / 3, 1e-9);
  EXPECT_NEAR(term.background, 1 - 0.2 / 3, 1e-9);
  const double h = -(2 * (0.1 / 3) * std::log2(0.1 / 3) + (1 - 0.2 / 3) * std::log2(1 - 0.2 / 3)) / std::log2(3.0);
  EXPECT_NEAR(term.entropy, h, 1e-9);
}

TEST(MovingObjects, EntropyGrowsAsACandidateMovesAway) {
  const std::vector<RobotPoint> keyframe{{1500, 0}};
  auto p = thesis_params();
  p.epsilon = 0.0;
  double previous = -1;
  for (double d = 0; d <= 1000; d += 100) {
    const std::vector<RobotPoint> current{{1500, d}};
    const double h = moving_object_term(keyframe, current, kStill, p).entropy;
    EXPECT_GE(h, previous) << d;
    previous = h;
  }
  EXPECT_NEAR(previous, 1.0, 1e-12);  // beyond the range: a new candidate
}

TEST(MovingObjects, MatchingIsOneToOneAndMostSimilar) {
  // Two current candidates both near keyframe candidate 0; only one may
  // take it, the pairing with the larger total similarity wins.
  const std::vector<RobotPoint> keyframe{{1000, 0}, {1000, 600}};
  const std::vector<RobotPoint> current{{1000, 100}, {1000, 300}};
  const auto term = moving_object_term(keyframe, current, kStill, thesis_params());
  ASSERT_EQ(term.matches.size(), 2u);
  EXPECT_EQ(term.matches[0].keyframe, 0);
  EXPECT_EQ(term.matches[1].keyframe, 1);
}
