// The reference kernel of scripts/perf-check: a plain Eigen product that no change to the
// project's code can make faster or slower. Every benchmark's time is divided by this one's,
// measured in the same process run, so that the ratios compared with the committed baseline
// (bench/baseline.json) cancel most of what a shared, noisy machine does to absolute times.
#include <benchmark/benchmark.h>

#include "bb/core/linalg.h"

namespace bb {
namespace {

void BM_ReferenceKernel(benchmark::State& state) {
  constexpr int kSize = 32;  // in cache, like the estimators' workspaces at small n
  const Mat a = Mat::Random(kSize, kSize);
  const Mat b = Mat::Random(kSize, kSize);
  Mat c = Mat::Zero(kSize, kSize);
  for (auto _ : state) {
    c.noalias() = a * b;
    benchmark::DoNotOptimize(c.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_ReferenceKernel)->Name("reference/eigen-gemm-32");

}  // namespace
}  // namespace bb
