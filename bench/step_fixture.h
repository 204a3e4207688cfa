// The per-step fixture of the step/ benchmarks (estimators_bench.cc) and of the dense Kalman
// reference (dense_kf_bench.cc): a scenario, a precomputed trajectory under uniform noise and an
// estimator, and the timed loop of one Update and one Predict per iteration.
#pragma once

#include <benchmark/benchmark.h>

#include <cstdint>
#include <memory>
#include <string>

#include "bb/core/random.h"
#include "bb/envs/noise.h"
#include "bb/envs/scenario.h"
#include "bb/envs/simulate.h"
#include "bb/estimators/registry.h"
#include "bb/estimators/step_loop.h"

namespace bb::bench {

// Long enough that the reset every kSteps steps (outside the timed region's hot loop) is
// negligible, short enough to precompute for n = 64.
inline constexpr int kSteps = 512;

struct StepFixture {
  std::unique_ptr<Scenario> scenario;
  Trajectory trajectory;
  std::unique_ptr<Estimator> estimator;
};

inline StepFixture MakeFixture(const std::string& scenario, const RawParams& scenario_params,
                               const std::string& estimator, const RawParams& estimator_params) {
  StepFixture f;
  f.scenario = MakeScenario(scenario, scenario_params);
  auto noise = MakeNoiseGenerator("uniform", {});
  Rng rng = MakeRng(
      2024, {StableHash(scenario), static_cast<std::uint64_t>(f.scenario->model().state_dim())});
  SimulationOptions options;
  options.steps = kSteps;
  f.trajectory = Simulate(*f.scenario, *noise, options, rng);
  f.estimator = BuiltinRegistry().Create(estimator, f.scenario->model(), estimator_params);
  f.estimator->SetSeed(11);
  return f;
}

// The random-stable scenario of the step/ family: state dimension n, p = max(1, n / 2) outputs,
// one input, `bounds` "box" or "ellipsoid".
inline RawParams RandomStable(int n, const std::string& bounds) {
  const int p = n / 2 > 0 ? n / 2 : 1;
  return {{"state_dim", std::to_string(n)},
          {"input_dim", "1"},
          {"obs_dim", std::to_string(p)},
          {"noise_shape", bounds},
          {"seed", "7"}};
}

inline void RunSteps(benchmark::State& state, StepFixture& f) {
  const Ellipsoid& initial = f.scenario->model().initial_set();
  f.estimator->Reset(initial);
  int t = 0;
  for (auto _ : state) {
    if (t == kSteps) {
      f.estimator->Reset(initial);
      t = 0;
    }
    // One step of StepThrough per benchmark iteration (the benchmark's loop owns the iteration,
    // so it calls the loop's two halves itself; it predicts after the last step too, and resets).
    UpdateAt(*f.estimator, f.trajectory, t);
    PredictFrom(*f.estimator, f.trajectory, t);
    benchmark::DoNotOptimize(f.estimator->belief().set.shape().data());
    ++t;
  }
}

}  // namespace bb::bench
