// PPO training throughput, and the flop rate of its update against a plain Eigen matrix product
// of the same shape, measured in one run. Names, parsed by main.cc for docs/benchmarks.md:
//   ppo/mountain-hike/sm-ellipsoid   one benchmark iteration = one PPO iteration with the default
//                                    (CleanRL) settings: a rollout of 2048 environment steps
//                                    behind sm-ellipsoid, then 10 epochs of 32 minibatches
//   ppo/reference-gemm               C = A B with 64 x 64 matrices, the shape of the update's
//                                    hidden-layer products (64 units x a 64-sample minibatch)
// Counters: env_steps_per_s (environment steps per CPU second, the updates included), the time
// per environment step of each part, and the update's GFLOP/s (2 flops per multiply-add of the
// networks' forward and backward products).
#include <benchmark/benchmark.h>

#include <cstdint>

#include "bb/core/linalg.h"
#include "bb/suites/ppo_trainer.h"

namespace bb {
namespace {

PpoTrainingSetup MountainHikeSetup() {
  PpoTrainingSetup setup;
  setup.task = TaskEntry{.name = "mountain-hike",
                         .type = "mountain-hike",
                         .params = {},
                         .noise = "uniform",
                         .noise_params = {},
                         .where = "bench"};
  setup.estimator = EstimatorEntry{
      .name = "sm-ellipsoid", .type = "sm-ellipsoid", .params = {}, .where = "bench"};
  setup.seed = 20261223;
  setup.steps = std::int64_t{2048} * 1000000;  // never reached: the benchmark decides the count
  return setup;
}

void BM_PpoIteration(benchmark::State& state) {
  PpoTrainer trainer(MountainHikeSetup());
  trainer.Iterate();  // warms the normalisers and the caches
  const PpoTimeSplit before = trainer.time_split();
  const std::int64_t steps_before = trainer.steps_done();
  for (auto _ : state) benchmark::DoNotOptimize(trainer.Iterate().mean_return);
  const PpoTimeSplit after = trainer.time_split();
  const double steps = static_cast<double>(trainer.steps_done() - steps_before);
  const auto per_step = [&](std::int64_t a, std::int64_t b) {
    return static_cast<double>(a - b) / steps;
  };
  state.counters["env_steps_per_s"] = benchmark::Counter(steps, benchmark::Counter::kIsRate);
  state.counters["env_ns"] = per_step(after.environment_ns, before.environment_ns);
  state.counters["estimator_ns"] = per_step(after.estimator_ns, before.estimator_ns);
  state.counters["policy_ns"] = per_step(after.policy_ns, before.policy_ns);
  state.counters["update_ns"] = per_step(after.update_ns, before.update_ns);
  state.counters["update_gflops"] = (after.update_flops - before.update_flops) /
                                    static_cast<double>(after.update_ns - before.update_ns);
}
BENCHMARK(BM_PpoIteration)
    ->Name("ppo/mountain-hike/sm-ellipsoid")
    ->Unit(benchmark::kMillisecond)
    ->MinTime(3.0);

void BM_ReferenceGemm(benchmark::State& state) {
  constexpr int kSize = 64;
  const Mat a = Mat::Random(kSize, kSize);
  const Mat b = Mat::Random(kSize, kSize);
  Mat c = Mat::Zero(kSize, kSize);
  for (auto _ : state) {
    c.noalias() = a * b;
    benchmark::DoNotOptimize(c.data());
    benchmark::ClobberMemory();
  }
  state.counters["gflops"] = benchmark::Counter(
      2.0 * kSize * kSize * kSize * static_cast<double>(state.iterations()) / 1e9,
      benchmark::Counter::kIsRate);
}
BENCHMARK(BM_ReferenceGemm)->Name("ppo/reference-gemm");

}  // namespace
}  // namespace bb
