// The budgeted cube search: it finds the maximum of known functions (interior, vertex), never calls
// the objective more often than its budget, is deterministic for a seed, and copes with NaN,
// infinity and throwing objectives.
#include "bb/verify/falsify.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

namespace bb {
namespace {

// A smooth concave bump with its maximum 0 at an interior point.
double Bump(const VecRef& z, const Vec& peak) { return -(z - peak).squaredNorm(); }

TEST(MaximizeOnCube, FindsAnInteriorMaximum) {
  Vec peak(5);
  peak << 0.3, -0.7, 0.1, 0.9, -0.2;
  const CubeSearchResult r =
      MaximizeOnCube(5, [&](const VecRef& z) { return Bump(z, peak); }, {.budget = 3000});
  EXPECT_GT(r.value, -1e-8);
  ASSERT_EQ(r.point.size(), 5);
  EXPECT_LT((r.point - peak).lpNorm<Eigen::Infinity>(), 1e-3);
}

TEST(MaximizeOnCube, FindsAVertexMaximum) {
  // A linear function is largest at the vertex sign(c): the search must reach the boundary.
  Vec c(8);
  c << 1, -2, 0.5, 3, -1, 0.25, -0.75, 2;
  const CubeSearchResult r =
      MaximizeOnCube(8, [&](const VecRef& z) { return c.dot(z); }, {.budget = 4000});
  EXPECT_NEAR(r.value, c.lpNorm<1>(), 1e-6);
}

TEST(MaximizeOnCube, FindsTheGlobalOfAMultimodalFunction) {
  // Rastrigin-like in 3-D: many local maxima; the global one (value 0) sits at z = 0.4 in every
  // coordinate, not at the centre where subplex alone would start.
  const auto f = [](const VecRef& z) {
    double sum = 0;
    for (Eigen::Index i = 0; i < z.size(); ++i) {
      const double u = 5 * (z(i) - 0.4);
      sum += u * u - 10 * std::cos(2 * M_PI * u) + 10;
    }
    return -sum;
  };
  const CubeSearchResult r = MaximizeOnCube(3, f, {.budget = 20000, .seed = 3});
  EXPECT_GT(r.value, -1e-6);
}

TEST(MaximizeOnCube, RespectsTheBudget) {
  for (const int budget : {1, 2, 7, 100, 1000}) {
    int calls = 0;
    const CubeSearchResult r = MaximizeOnCube(
        6,
        [&](const VecRef& z) {
          ++calls;
          EXPECT_LE(z.cwiseAbs().maxCoeff(), 1.0);  // the objective only sees the cube
          return std::sin(3 * z.sum());
        },
        {.budget = budget, .starts = {Vec::Constant(6, 0.5), Vec::Constant(6, -2.0)}});
    EXPECT_EQ(calls, r.evaluations) << budget;
    EXPECT_LE(r.evaluations, budget);
    // The search has every reason to spend its budget (no stop condition is met).
    EXPECT_EQ(r.evaluations, budget);
  }
}

TEST(MaximizeOnCube, DeterministicForASeed) {
  const auto run = [](std::uint64_t seed) {
    std::vector<Vec> seen;
    const CubeSearchResult r =
        MaximizeOnCube(4,
                       [&](const VecRef& z) {
                         seen.push_back(z);
                         return std::sin(5 * z(0)) * std::cos(4 * z(1)) + z(2) * z(3);
                       },
                       {.budget = 2000, .seed = seed});
    return std::make_pair(r, seen);
  };
  const auto [a, seen_a] = run(11);
  const auto [b, seen_b] = run(11);
  const auto [c, seen_c] = run(12);
  EXPECT_EQ(a.value, b.value);
  EXPECT_EQ(a.point, b.point);
  EXPECT_EQ(a.best_evaluation, b.best_evaluation);
  ASSERT_EQ(seen_a.size(), seen_b.size());
  for (std::size_t i = 0; i < seen_a.size(); ++i) ASSERT_EQ(seen_a[i], seen_b[i]) << i;
  // Another seed searches differently.
  bool differs = seen_a.size() != seen_c.size();
  for (std::size_t i = 0; !differs && i < seen_a.size(); ++i) differs = seen_a[i] != seen_c[i];
  EXPECT_TRUE(differs);
}

TEST(MaximizeOnCube, StartsComeFirstAndBoundTheResult) {
  std::vector<Vec> seen;
  const Vec good = Vec::Constant(3, 0.9);
  const Vec bad = Vec::Constant(3, -0.1);
  // A needle at `good`: elsewhere the function is flat, so only the start can find it.
  const CubeSearchResult r = MaximizeOnCube(3,
                                            [&](const VecRef& z) {
                                              seen.push_back(z);
                                              return (z - good).norm() < 1e-12 ? 5.0 : 0.0;
                                            },
                                            {.budget = 500, .starts = {bad, good}});
  ASSERT_GE(seen.size(), 2u);
  EXPECT_EQ(seen[0], bad);
  EXPECT_EQ(seen[1], good);
  EXPECT_EQ(r.start_value, 5.0);
  EXPECT_EQ(r.value, 5.0);
  EXPECT_EQ(r.point, good);
  EXPECT_EQ(r.best_evaluation, 1);
}

TEST(MaximizeOnCube, NanIsNoInformation) {
  // NaN on half of the cube, a maximum of 1 at the vertex (1, 1) of the other half.
  const CubeSearchResult r = MaximizeOnCube(
      2,
      [](const VecRef& z) {
        return z(0) < 0 ? std::numeric_limits<double>::quiet_NaN() : 0.5 * (z(0) + z(1));
      },
      {.budget = 1000});
  EXPECT_FALSE(std::isnan(r.value));
  EXPECT_NEAR(r.value, 1.0, 1e-6);
  EXPECT_GT(r.nan_evaluations, 0);

  const CubeSearchResult all_nan = MaximizeOnCube(
      2, [](const VecRef&) { return std::numeric_limits<double>::quiet_NaN(); }, {.budget = 50});
  EXPECT_EQ(all_nan.value, -std::numeric_limits<double>::infinity());
  EXPECT_EQ(all_nan.point.size(), 0);
  EXPECT_EQ(all_nan.nan_evaluations, all_nan.evaluations);
  EXPECT_EQ(all_nan.evaluations, 50);
}

TEST(MaximizeOnCube, InfinityEndsTheSearch) {
  int calls = 0;
  const CubeSearchResult r =
      MaximizeOnCube(2,
                     [&](const VecRef& z) {
                       ++calls;
                       return z(0) > 0.5 ? std::numeric_limits<double>::infinity() : z(0);
                     },
                     {.budget = 10000});
  EXPECT_EQ(r.value, std::numeric_limits<double>::infinity());
  EXPECT_TRUE(r.stopped_early);
  EXPECT_EQ(calls, r.evaluations);
  EXPECT_LT(r.evaluations, 10000);
  EXPECT_GT(r.point(0), 0.5);
}

TEST(MaximizeOnCube, StopAbove) {
  const CubeSearchResult r = MaximizeOnCube(3, [](const VecRef& z) { return z.sum(); },
                                            {.budget = 10000, .stop_above = 2.0});
  EXPECT_TRUE(r.stopped_early);
  EXPECT_GT(r.value, 2.0);
  EXPECT_LT(r.evaluations, 10000);
}

TEST(MaximizeOnCube, AThrowingObjectiveStopsAndRethrows) {
  int calls = 0;
  EXPECT_THROW(MaximizeOnCube(2,
                              [&](const VecRef&) -> double {
                                if (++calls == 40) throw std::runtime_error("objective failed");
                                return 0.0;
                              },
                              {.budget = 1000}),
               std::runtime_error);
  EXPECT_EQ(calls, 40);
}

// 1 where block 0 (the first `size` coordinates) is exactly the end of one semi-axis (one
// coordinate +-1, the others 0), else 0: a needle no vertex and no continuous search reaches.
double SemiAxisEndNeedle(const VecRef& z, int size) {
  int at_one = 0;
  for (int i = 0; i < size; ++i) {
    if (std::abs(z(i)) == 1) {
      ++at_one;
    } else if (z(i) != 0) {
      return 0;
    }
  }
  return at_one == 1 ? 1 : 0;
}

TEST(MaximizeOnCube, ExtremePointsReachTheEndsOfSemiAxesOfEachBlock) {
  // An initial state at the end of one semi-axis, with noise blocks anywhere: the extreme-point
  // phase draws the patterns per block, so it is hit within its 100 points.
  const std::vector<int> blocks = {4, 10, 10, 10};
  const CubeSearchResult r =
      MaximizeOnCube(34, [&](const VecRef& z) { return SemiAxisEndNeedle(z, 4); },
                     {.budget = 2000, .blocks = blocks, .stop_above = 0.5});
  EXPECT_EQ(r.value, 1);
  EXPECT_LT(r.evaluations, 101);
  // The faces and edges of each block are drawn too: some points have zero coordinates in block
  // 1 and +-1 in others, and every point of the phase lies on the boundary of some block.
  int mixed = 0, points = 0;
  MaximizeOnCube(34,
                 [&](const VecRef& z) {
                   if (points++ >= 100) return 0.0;
                   const auto block = z.segment(4, 10);
                   const bool has_zero = (block.array() == 0).any();
                   const bool has_one = (block.array().abs() == 1).any();
                   mixed += has_zero && has_one ? 1 : 0;
                   return 0.0;
                 },
                 {.budget = 2000, .blocks = blocks});
  EXPECT_GT(mixed, 10);
}

TEST(MaximizeOnCube, InvalidOptions) {
  const CubeObjective f = [](const VecRef& z) { return z.sum(); };
  EXPECT_THROW(MaximizeOnCube(0, f), std::invalid_argument);
  EXPECT_THROW(MaximizeOnCube(2, f, {.budget = 0}), std::invalid_argument);
  EXPECT_THROW(MaximizeOnCube(2, f, {.global_fraction = 1.5}), std::invalid_argument);
  EXPECT_THROW(MaximizeOnCube(2, f, {.vertex_fraction = -0.1}), std::invalid_argument);
  EXPECT_THROW(MaximizeOnCube(2, f, {.starts = {Vec::Zero(3)}}), std::invalid_argument);
  EXPECT_THROW(MaximizeOnCube(2, f, {.starts = {Vec::Constant(2, NAN)}}), std::invalid_argument);
  EXPECT_THROW(MaximizeOnCube(2, nullptr), std::invalid_argument);
  EXPECT_THROW(MaximizeOnCube(3, f, {.blocks = {1, 1}}), std::invalid_argument);
  EXPECT_THROW(MaximizeOnCube(2, f, {.blocks = {2, 0}}), std::invalid_argument);
  EXPECT_EQ(ValidateCubeSearchOptions({}, 2), "");
}

}  // namespace
}  // namespace bb
