// Simulating a scenario into a Trajectory (truth, inputs, observations).
#pragma once

#include "bb/core/random.h"
#include "bb/core/trajectory.h"
#include "bb/envs/noise.h"
#include "bb/envs/scenario.h"

namespace bb {

struct SimulationOptions {
  int steps = 100;
  double missing_probability = 0.0;  // each y_t is dropped independently with this probability
};

// x_0 drawn in the initial set (on its boundary for worst-case generators); then for each t:
// y_t = C x_t + v_t (or missing), u_t = scenario.Input(t), x_{t+1} = A x_t + B u_t + w_t, with
// w_t, v_t from `noise`. Deterministic given the rng state.
Trajectory Simulate(const Scenario& scenario, const NoiseGenerator& noise,
                    const SimulationOptions& options, Rng& rng);

}  // namespace bb
