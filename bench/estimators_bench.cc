// Per-step cost (Update with y_t, then Predict with u_t) of each estimator on the random-stable
// scenario, over state dimensions, with box and with ellipsoidal noise bounds. Names:
// "step/<estimator>/<bounds>/n:<n>", parsed by main.cc to report the ratio targets of
// docs/benchmarks.md.
#include <benchmark/benchmark.h>
#include <fmt/format.h>

#include <memory>
#include <string>

#include "bb/core/random.h"
#include "bb/envs/noise.h"
#include "bb/envs/scenario.h"
#include "bb/envs/simulate.h"
#include "bb/estimators/registry.h"

namespace bb {
namespace {

// Long enough that the reset every kSteps steps (outside the timed region's hot loop) is
// negligible, short enough to precompute for n = 64.
constexpr int kSteps = 512;

struct StepFixture {
  std::unique_ptr<Scenario> scenario;
  Trajectory trajectory;
  std::unique_ptr<Estimator> estimator;
};

StepFixture MakeFixture(const std::string& estimator, const std::string& bounds, int n) {
  StepFixture f;
  const int p = n / 2 > 0 ? n / 2 : 1;
  f.scenario = MakeScenario("random-stable", {{"state_dim", std::to_string(n)},
                                              {"input_dim", "1"},
                                              {"obs_dim", std::to_string(p)},
                                              {"noise_shape", bounds},
                                              {"seed", "7"}});
  auto noise = MakeNoiseGenerator("uniform", {});
  Rng rng = MakeRng(2024, {static_cast<std::uint64_t>(n)});
  SimulationOptions options;
  options.steps = kSteps;
  f.trajectory = Simulate(*f.scenario, *noise, options, rng);
  f.estimator = BuiltinRegistry().Create(estimator, f.scenario->model());
  return f;
}

void BM_EstimatorStep(benchmark::State& state, const std::string& estimator,
                      const std::string& bounds) {
  const int n = static_cast<int>(state.range(0));
  StepFixture f = MakeFixture(estimator, bounds, n);
  const Ellipsoid& initial = f.scenario->model().initial_set();
  f.estimator->Reset(initial);
  int t = 0;
  for (auto _ : state) {
    if (t == kSteps) {
      f.estimator->Reset(initial);
      t = 0;
    }
    f.estimator->Update(f.trajectory.observations.col(t));
    f.estimator->Predict(f.trajectory.inputs.col(t));
    benchmark::DoNotOptimize(f.estimator->belief().set.shape().data());
    ++t;
  }
  state.SetLabel(fmt::format("p={}", n / 2 > 0 ? n / 2 : 1));
}

int RegisterStepBenchmarks() {
  for (const std::string bounds : {"box", "ellipsoid"}) {
    for (const std::string name : {"kf", "sm-ellipsoid"}) {
      auto* b = benchmark::RegisterBenchmark(
          fmt::format("step/{}/{}", name, bounds).c_str(),
          [name, bounds](benchmark::State& s) { BM_EstimatorStep(s, name, bounds); });
      b->ArgName("n");
      for (int n : {2, 4, 8, 16, 32, 64}) b->Arg(n);
    }
  }
  return 0;
}

[[maybe_unused]] const int kRegistered = RegisterStepBenchmarks();

}  // namespace
}  // namespace bb
