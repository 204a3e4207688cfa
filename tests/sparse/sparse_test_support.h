// Shared helpers of the sparse-track tests: a sparse-grid model with scaled bounds, and a
// simulated run that counts containment misses.
#pragma once

#include <string>

#include "bb/core/ellipsoid.h"
#include "bb/core/random.h"
#include "bb/envs/sparse_grid.h"
#include "bb/sparse/box_noise.h"
#include "bb/sparse/sparse_estimator.h"

namespace bb::testing {

// sparse-grid with `side` (default bounds), then its bounds (process, observation, initial) and
// its input multiplied by `scale`, which may lie outside the parameters' ranges.
inline SparseGrid ScaledGrid(int side, double scale, const std::string& measured = "0.25") {
  SparseGrid grid =
      MakeSparseGrid(RawParams{{"side", std::to_string(side)}, {"measured", measured}});
  SparseLinearModel& m = grid.model;
  m.process_half_widths *= scale;
  m.observation_half_widths *= scale;
  m.initial_box = Box::Centered(m.initial_box.Center() * scale, m.initial_box.HalfWidths() * scale);
  grid.input_amplitude *= scale;
  return grid;
}

struct MissCount {
  long long checks = 0;
  long long misses = 0;  // normalised distance > 1 + kContainmentTol
  double max_distance = 0;
  long long inconsistent = 0;
};

// trials x steps of the grid under `noise`, the estimator checked after every update and every
// prediction.
inline MissCount CountMisses(SparseEstimator& estimator, const SparseGrid& grid, BoxNoiseKind noise,
                             int trials, int steps, std::uint64_t seed) {
  const SparseLinearModel& model = grid.model;
  MissCount count;
  Vec x(model.state_dim());
  Vec w(model.state_dim());
  Vec v(model.obs_dim());
  Vec y(model.obs_dim());
  Vec u(model.input_dim());
  auto check = [&] {
    const double d = estimator.NormalisedDistance(x);
    ++count.checks;
    if (!(d <= 1 + kContainmentTol)) ++count.misses;
    count.max_distance = std::max(count.max_distance, d);
  };
  for (int trial = 0; trial < trials; ++trial) {
    Rng rng = MakeRng(seed, {static_cast<std::uint64_t>(trial)});
    SampleInitialInBox(noise, model.initial_box.Center(), model.initial_box.HalfWidths(), rng, x);
    estimator.Reset(model.initial_box);
    check();
    for (int t = 0; t < steps; ++t) {
      SampleBoxNoise(noise, model.observation_half_widths, rng, v);
      y = model.C * x + v;
      if (estimator.Update(y) == StepStatus::kInconsistent) ++count.inconsistent;
      check();
      grid.InputInto(t, u);
      estimator.Predict(u);
      SampleBoxNoise(noise, model.process_half_widths, rng, w);
      x = Vec(model.A * x) + Vec(model.B * u) + w;
      check();
    }
  }
  return count;
}

}  // namespace bb::testing
