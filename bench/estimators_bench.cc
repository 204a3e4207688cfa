// Per-step cost (Update with y_t, then Predict with u_t) of every registered estimator, on
// precomputed trajectories. Names, parsed by main.cc for the ratio targets of docs/benchmarks.md:
//   step/<estimator>/<bounds>/n:<n>     random-stable, state dimension n, p = max(1, n/2) outputs
//   step/kf-dynamic/<bounds>/n:<n>      the same for kf with impl=dynamic
//   pendulum/<estimator>/<measurement>  the nonlinear pendulum (estimators that accept it)
//   pf/particles:<N>/n:<n>              the particle filter by particle count (random-stable, box)
//   pf/one-particle/n:<n>               one particle's propagate-and-weigh (the pf target's unit)
// sm-sdp solves an SDP per step, so it runs at n = 2, 4, 8 only; pf at its default 1000
// particles in the step/ family as well. sbm runs at n = 6 too, its largest fixed-size instance
// (docs/estimators/sbm.md).
#include <benchmark/benchmark.h>
#include <fmt/format.h>

#include <memory>
#include <string>
#include <vector>

#include "bb/core/random.h"
#include "bb/envs/noise.h"
#include "bb/envs/scenario.h"
#include "bb/envs/simulate.h"
#include "bb/estimators/particle/pf.h"
#include "bb/estimators/registry.h"
#include "step_fixture.h"

namespace bb {
namespace {

using bench::kSteps;
using bench::MakeFixture;
using bench::RandomStable;
using bench::RunSteps;
using bench::StepFixture;

std::vector<int> SizesFor(const std::string& estimator) {
  if (estimator == "sm-sdp") return {2, 4, 8};
  if (estimator == "sbm") return {2, 4, 6, 8, 16, 32, 64};
  return {2, 4, 8, 16, 32, 64};
}

int RegisterStepBenchmarks() {
  const Registry& registry = BuiltinRegistry();
  for (const std::string bounds : {"box", "ellipsoid"}) {
    for (const std::string& name : registry.names()) {
      auto* b = benchmark::RegisterBenchmark(
          fmt::format("step/{}/{}", name, bounds).c_str(), [name, bounds](benchmark::State& s) {
            const int n = static_cast<int>(s.range(0));
            StepFixture f = MakeFixture("random-stable", RandomStable(n, bounds), name, {});
            RunSteps(s, f);
            s.SetLabel(fmt::format("p={}", n / 2 > 0 ? n / 2 : 1));
          });
      b->ArgName("n");
      for (int n : SizesFor(name)) b->Arg(n);
    }
  }
  // kf with its dynamic-size instance forced (at n = 2 and 4 `step/kf` runs a fixed-size one):
  // the denominator of the sm-ellipsoid and ukf targets, which compare dynamic-size
  // implementations of the same step (docs/benchmarks.md).
  if (registry.Contains("kf")) {
    for (const std::string bounds : {"box", "ellipsoid"}) {
      auto* b = benchmark::RegisterBenchmark(
          fmt::format("step/kf-dynamic/{}", bounds).c_str(), [bounds](benchmark::State& s) {
            const int n = static_cast<int>(s.range(0));
            StepFixture f =
                MakeFixture("random-stable", RandomStable(n, bounds), "kf", {{"impl", "dynamic"}});
            RunSteps(s, f);
            s.SetLabel(fmt::format("p={}", n / 2 > 0 ? n / 2 : 1));
          });
      b->ArgName("n");
      for (int n : SizesFor("kf")) b->Arg(n);
    }
  }
  // Particle counts at n = 4 (the pf target) and n = 16.
  if (registry.Contains("pf")) {
    for (int particles : {100, 1000, 10000}) {
      auto* b = benchmark::RegisterBenchmark(
          fmt::format("pf/particles:{}", particles).c_str(), [particles](benchmark::State& s) {
            const int n = static_cast<int>(s.range(0));
            StepFixture f = MakeFixture("random-stable", RandomStable(n, "box"), "pf",
                                        {{"particles", std::to_string(particles)}});
            RunSteps(s, f);
          });
      b->ArgName("n")->Arg(4)->Arg(16);
    }
    // The unit of the pf target: the filter's own per-particle work (PropagateAndWeigh, the same
    // kernel calls its Predict and Update make), on the same model with the filter's default
    // likelihood. The particle walks along the true trajectory, so its values stay typical.
    auto* b = benchmark::RegisterBenchmark("pf/one-particle", [](benchmark::State& s) {
      const int n = static_cast<int>(s.range(0));
      const auto scenario = MakeScenario("random-stable", RandomStable(n, "box"));
      const auto noise = MakeNoiseGenerator("uniform", {});
      Rng rng = MakeRng(2024, {StableHash("random-stable"), static_cast<std::uint64_t>(n)});
      const Trajectory traj = Simulate(*scenario, *noise, {.steps = kSteps}, rng);
      ParticleKernel kernel(scenario->model(), PfOptions{}.likelihood);
      Vec out(n);
      int t = 0;
      for (auto _ : s) {
        if (t + 1 == kSteps) t = 0;
        benchmark::DoNotOptimize(PropagateAndWeigh(kernel, traj.states.col(t), traj.inputs.col(t),
                                                   traj.observations.col(t + 1), rng, out));
        ++t;
      }
    });
    b->ArgName("n")->Arg(4)->Arg(16);
  }
  return 0;
}

int RegisterPendulumBenchmarks() {
  const Registry& registry = BuiltinRegistry();
  bool has_pendulum = false;
  for (const ScenarioInfo& info : Scenarios()) {
    has_pendulum = has_pendulum || info.name == "pendulum";
  }
  if (!has_pendulum) return 0;
  for (const std::string measurement : {"angle", "horizontal"}) {
    for (const std::string& name : registry.names()) {
      if (!registry.Info(name).accepts_nonlinear) continue;
      benchmark::RegisterBenchmark(
          fmt::format("pendulum/{}/{}", name, measurement).c_str(),
          [name, measurement](benchmark::State& s) {
            StepFixture f = MakeFixture("pendulum", {{"measurement", measurement}}, name, {});
            RunSteps(s, f);
          });
    }
  }
  return 0;
}

[[maybe_unused]] const int kRegisteredSteps = RegisterStepBenchmarks();
[[maybe_unused]] const int kRegisteredPendulum = RegisterPendulumBenchmarks();

}  // namespace
}  // namespace bb
