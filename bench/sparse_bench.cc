// The sparse track's steps on sparse-grid at n = 100, 1024 and 10 000 (side 10, 32, 100):
//   sparse/sm-box/n:N              SparseSmBox: O(nnz(A) + nnz(C)) a step
//   sparse/kf-sparse/n:N           kf-sparse, window 8 (its default): one CHOLMOD factorisation of
//                                  the 8 n x 8 n window and one solve a step
//   sparse/kf-sparse-window4/n:N   the same with a window of 4 states
// and the dense estimators on the dense catalog form of the same grid (n x n matrices):
//   sparse-dense/{sm-box,sm-ellipsoid,kf}/n:N   N = 100 and 1024
// One iteration is one Update and one Predict on a precomputed trajectory (uniform noise), as in
// the step/ benchmarks, after 8 untimed steps (kf-sparse's window full). The large sizes run few
// iterations (MinTime 0.01 s): a kf-sparse step at n = 10 000 takes about a second.
// docs/benchmarks.md has the figures and the fitted growth.
#include <benchmark/benchmark.h>
#include <fmt/format.h>

#include <cmath>
#include <memory>
#include <string>

#include "bb/envs/sparse_grid.h"
#include "bb/sparse/box_noise.h"
#include "bb/sparse/sparse_registry.h"
#include "step_fixture.h"

namespace bb {
namespace {

constexpr int kSparseSteps = 64;  // the trajectory is replayed, the estimator reset after it

struct SparseFixture {
  SparseGrid grid;
  Mat observations;  // p x kSparseSteps
  Mat inputs;        // m x kSparseSteps
  std::unique_ptr<SparseEstimator> estimator;
};

SparseFixture MakeSparseFixture(int side, const std::string& estimator, const RawParams& params) {
  SparseFixture f{MakeSparseGrid(RawParams{{"side", std::to_string(side)}}), Mat(), Mat(), {}};
  const SparseLinearModel& m = f.grid.model;
  Rng rng = MakeRng(2024, {StableHash("sparse-bench"), static_cast<std::uint64_t>(side)});
  Vec x(m.state_dim());
  Vec w(m.state_dim());
  Vec v(m.obs_dim());
  Vec u(m.input_dim());
  SampleInitialInBox(BoxNoiseKind::kUniform, m.initial_box.Center(), m.initial_box.HalfWidths(),
                     rng, x);
  f.observations.resize(m.obs_dim(), kSparseSteps);
  f.inputs.resize(m.input_dim(), kSparseSteps);
  for (int t = 0; t < kSparseSteps; ++t) {
    SampleBoxNoise(BoxNoiseKind::kUniform, m.observation_half_widths, rng, v);
    f.observations.col(t) = m.C * x + v;
    f.grid.InputInto(t, u);
    f.inputs.col(t) = u;
    SampleBoxNoise(BoxNoiseKind::kUniform, m.process_half_widths, rng, w);
    x = Vec(m.A * x) + Vec(m.B * u) + w;
  }
  f.estimator = BuiltinSparseRegistry().Create(estimator, m, params);
  return f;
}

// The first kWarmUp steps after each Reset run untimed, so that kf-sparse's window is full (its
// steady-state cost) in every timed step; the trajectory is replayed from a Reset when it ends.
constexpr int kWarmUp = 8;

void ResetAndWarmUp(SparseFixture& f) {
  f.estimator->Reset(f.grid.model.initial_box);
  for (int t = 0; t < kWarmUp; ++t) {
    f.estimator->Update(f.observations.col(t));
    f.estimator->Predict(f.inputs.col(t));
  }
}

void RunSparseSteps(benchmark::State& state, SparseFixture& f) {
  ResetAndWarmUp(f);
  int t = kWarmUp;
  for (auto _ : state) {
    if (t == kSparseSteps) {
      state.PauseTiming();
      ResetAndWarmUp(f);
      t = kWarmUp;
      state.ResumeTiming();
    }
    f.estimator->Update(f.observations.col(t));
    f.estimator->Predict(f.inputs.col(t));
    ++t;
  }
  benchmark::DoNotOptimize(f.estimator->status());
}

int SideOf(int n) { return static_cast<int>(std::lround(std::sqrt(n))); }

int RegisterSparseBenchmarks() {
  struct Variant {
    std::string label;
    std::string estimator;
    RawParams params;
  };
  const Variant variants[] = {{"sm-box", "sm-box", {}},
                              {"kf-sparse", "kf-sparse", {}},
                              {"kf-sparse-window4", "kf-sparse", {{"window", "4"}}}};
  for (const Variant& variant : variants) {
    for (int n : {100, 1024, 10000}) {
      auto* b = benchmark::RegisterBenchmark(
          fmt::format("sparse/{}/n:{}", variant.label, n).c_str(),
          [variant, n](benchmark::State& s) {
            SparseFixture f = MakeSparseFixture(SideOf(n), variant.estimator, variant.params);
            RunSparseSteps(s, f);
            s.SetLabel(
                fmt::format("p={} nnz(A)={}", f.grid.model.obs_dim(), f.grid.model.A.nonZeros()));
          });
      b->Unit(benchmark::kMicrosecond);
      // Few iterations for the slow steps (a kf-sparse step at n = 10 000 takes about a second).
      if (variant.estimator == "kf-sparse" && n >= 1024) b->MinTime(n == 1024 ? 0.2 : 0.01);
    }
  }
  for (const std::string name : {"sm-box", "sm-ellipsoid", "kf"}) {
    for (int n : {100, 1024}) {
      auto* b = benchmark::RegisterBenchmark(
          fmt::format("sparse-dense/{}/n:{}", name, n).c_str(), [name, n](benchmark::State& s) {
            bench::StepFixture f =
                bench::MakeFixture("sparse-grid", {{"side", std::to_string(SideOf(n))}}, name, {});
            bench::RunSteps(s, f);
          });
      b->Unit(benchmark::kMicrosecond);
      if (n >= 1024) b->MinTime(0.01);
    }
  }
  return 0;
}

[[maybe_unused]] const int kRegisteredSparse = RegisterSparseBenchmarks();

}  // namespace
}  // namespace bb
