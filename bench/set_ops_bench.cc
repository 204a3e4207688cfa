// The set operations on their own, over dimensions: the minimum-trace Minkowski sum of a full term
// and n axis segments (one box-noise prediction), one strip intersection, and one ellipsoidal
// measurement intersection with p = n / 2 rows. Names: "sets/<operation>/n:<n>".
#include <benchmark/benchmark.h>

#include "bb/core/intersection.h"
#include "bb/core/minkowski.h"
#include "bb/core/random.h"

namespace bb {
namespace {

Mat RandomSpd(int n, Rng& rng) {
  Mat g(n, n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) g(i, j) = StandardNormal(rng);
  }
  return g * g.transpose() / n + 0.1 * Mat::Identity(n, n);
}

// A full shape plus n axis segments, the terms of one box-noise prediction.
void BM_BoxPredictionSum(benchmark::State& state, SetCriterion criterion) {
  const int n = static_cast<int>(state.range(0));
  Rng rng = MakeRng(1, {static_cast<std::uint64_t>(n)});
  const Mat p = RandomSpd(n, rng);
  MinkowskiSumBuilder builder(n, 1, n);
  Mat out(n, n);
  for (auto _ : state) {
    builder.Clear();
    builder.AddShape(p);
    for (int i = 0; i < n; ++i) builder.AddAxisSegment(i, 0.1 + 0.01 * i);
    builder.Finish(criterion, out);
    benchmark::DoNotOptimize(out.data());
  }
}

void BM_StripIntersection(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  Rng rng = MakeRng(3, {static_cast<std::uint64_t>(n)});
  const Mat p = RandomSpd(n, rng);
  const Vec a = UniformOnSphere(rng, n);
  const double half = 0.5 * std::sqrt(a.dot(p * a));  // cuts the set: a real update
  StripIntersector strip(n);
  Vec c(n);
  Mat shape(n, n);
  for (auto _ : state) {
    c.setZero();  // restore the prior: an O(n^2) copy, included (PauseTiming would cost ~1 us)
    shape = p;
    strip.Intersect(c, shape, a, 0.2 * half, half);
    benchmark::DoNotOptimize(shape.data());
  }
}

void BM_EllipsoidalIntersection(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const int p = n / 2 > 0 ? n / 2 : 1;
  Rng rng = MakeRng(4, {static_cast<std::uint64_t>(n)});
  const Mat shape0 = RandomSpd(n, rng);
  Mat c_mat(p, n);
  for (int i = 0; i < p; ++i) c_mat.row(i) = UniformOnSphere(rng, n).transpose();
  const Mat r = 0.25 * RandomSpd(p, rng);
  const Vec y = Vec::Constant(p, 0.1);
  EllipsoidalIntersector intersector(n, p);
  Vec c(n);
  Mat shape(n, n);
  for (auto _ : state) {
    c.setZero();  // restore the prior: an O(n^2) copy, included
    shape = shape0;
    intersector.Intersect(c, shape, c_mat, y, r);
    benchmark::DoNotOptimize(shape.data());
  }
}

void Sizes(benchmark::internal::Benchmark* b) {
  b->ArgName("n");
  for (int n : {2, 4, 8, 16, 32, 64}) b->Arg(n);
}

BENCHMARK_CAPTURE(BM_BoxPredictionSum, trace, SetCriterion::kMinTrace)
    ->Name("sets/min-trace-sum")
    ->Apply(Sizes);
BENCHMARK_CAPTURE(BM_BoxPredictionSum, det, SetCriterion::kMinDeterminant)
    ->Name("sets/min-det-sum")
    ->Apply(Sizes);
BENCHMARK(BM_StripIntersection)->Name("sets/strip-intersection")->Apply(Sizes);
BENCHMARK(BM_EllipsoidalIntersection)->Name("sets/ellipsoidal-intersection")->Apply(Sizes);

}  // namespace
}  // namespace bb
