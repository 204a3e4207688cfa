// Set geometry on its own, complementing set_ops_bench.cc: the minimum-trace Minkowski sum of k
// full terms, the sequential strip update of box observation noise (p = n / 2 rows, what one
// sm-ellipsoid update costs), the intersection of two ellipsoids, and the normalised distance
// (what a containment check costs). Names: "sets/<operation>/n:<n>[/k:<k>]".
#include <benchmark/benchmark.h>

#include <cstdint>
#include <vector>

#include "bb/core/ellipsoid.h"
#include "bb/core/intersection.h"
#include "bb/core/minkowski.h"
#include "bb/core/random.h"

namespace bb {
namespace {

Mat RandomDefinite(int n, Rng& rng) {
  Mat g(n, n);
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) g(i, j) = StandardNormal(rng);
  }
  return g * g.transpose() / n + 0.1 * Mat::Identity(n, n);
}

void BM_MinTraceSumOfKTerms(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const int k = static_cast<int>(state.range(1));
  Rng rng = MakeRng(11, {static_cast<std::uint64_t>(n), static_cast<std::uint64_t>(k)});
  std::vector<Mat> terms;
  for (int i = 0; i < k; ++i) terms.push_back(RandomDefinite(n, rng));
  MinkowskiSumBuilder builder(n, k, 0);
  Mat out(n, n);
  for (auto _ : state) {
    builder.Clear();
    for (const Mat& term : terms) builder.AddShape(term);
    builder.Finish(SetCriterion::kMinTrace, out);
    benchmark::DoNotOptimize(out.data());
  }
}

// One box-noise update: p = n / 2 strips in sequence, each through the current set.
void BM_SequentialStrips(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const int p = n / 2 > 0 ? n / 2 : 1;
  Rng rng = MakeRng(12, {static_cast<std::uint64_t>(n)});
  const Mat prior = RandomDefinite(n, rng);
  Mat rows(n, p);
  for (int i = 0; i < p; ++i) rows.col(i) = UniformOnSphere(rng, n);
  Vec half(p);
  for (int i = 0; i < p; ++i) half(i) = 0.4 * std::sqrt(rows.col(i).dot(prior * rows.col(i)));
  StripIntersector strip(n);
  Vec c(n);
  Mat shape(n, n);
  for (auto _ : state) {
    c.setZero();  // restore the prior: O(n^2), small against the p O(n^2) strips
    shape = prior;
    for (int i = 0; i < p; ++i) strip.Intersect(c, shape, rows.col(i), 0.1 * half(i), half(i));
    benchmark::DoNotOptimize(shape.data());
  }
}

void BM_TwoEllipsoids(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  Rng rng = MakeRng(13, {static_cast<std::uint64_t>(n)});
  const Mat prior = RandomDefinite(n, rng);
  const Mat other = RandomDefinite(n, rng);
  const Mat identity = Mat::Identity(n, n);
  const Vec other_center = 0.3 * UniformOnSphere(rng, n);
  EllipsoidalIntersector intersector(n, n);
  Vec c(n);
  Mat shape(n, n);
  for (auto _ : state) {
    c.setZero();
    shape = prior;
    intersector.Intersect(c, shape, identity, other_center, other);
    benchmark::DoNotOptimize(shape.data());
  }
}

void BM_NormalizedDistance(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  Rng rng = MakeRng(14, {static_cast<std::uint64_t>(n)});
  const Ellipsoid set = Ellipsoid::Unchecked(Vec::Zero(n), RandomDefinite(n, rng));
  const Vec x = 0.5 * UniformOnSphere(rng, n);
  for (auto _ : state) benchmark::DoNotOptimize(set.NormalizedDistance(x));
}

void Sizes(benchmark::internal::Benchmark* b) {
  b->ArgName("n");
  for (int n : {2, 4, 8, 16, 32, 64}) b->Arg(n);
}

void SizesAndTerms(benchmark::internal::Benchmark* b) {
  b->ArgNames({"n", "k"});
  for (int n : {2, 4, 8, 16, 32, 64}) {
    for (int k : {2, 8}) b->Args({n, k});
  }
}

BENCHMARK(BM_MinTraceSumOfKTerms)->Name("sets/min-trace-sum-k-terms")->Apply(SizesAndTerms);
BENCHMARK(BM_SequentialStrips)->Name("sets/sequential-strips")->Apply(Sizes);
BENCHMARK(BM_TwoEllipsoids)->Name("sets/two-ellipsoids")->Apply(Sizes);
BENCHMARK(BM_NormalizedDistance)->Name("sets/normalized-distance")->Apply(Sizes);

}  // namespace
}  // namespace bb
