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
// y_t = h(x_t) + v_t (or missing), u_t = scenario.Input(t), x_{t+1} = f(x_t, u_t) + w_t, with
// w_t, v_t from `noise`. Deterministic given the rng state.
//
// Details: the missing-observation mask comes from its own stream (seeded by the first draw from
// rng), so the truth and the noise do not depend on missing_probability. Where !observed[t] the
// observation column is NaN. states holds x_0..x_{T-1}; times are 0..T-1. Throws
// std::invalid_argument for steps < 0 or a probability outside [0, 1].
Trajectory Simulate(const Scenario& scenario, const NoiseGenerator& noise,
                    const SimulationOptions& options, Rng& rng);

// The scenario's inputs u_0..u_{steps-1} as the columns of an input_dim x steps matrix
// (Scenario::InputInto). They are the same in every trajectory of that length, so a runner that
// simulates many computes them once per scenario and hands them to the overload below.
Mat InputSchedule(const Scenario& scenario, int steps);

// Simulate with u_t = inputs.col(t) for inputs = InputSchedule(scenario, n) with n >= steps: the
// same trajectory, without evaluating the inputs again. Throws std::invalid_argument when
// `inputs` has the wrong number of rows or too few columns.
Trajectory Simulate(const Scenario& scenario, const NoiseGenerator& noise,
                    const SimulationOptions& options, Rng& rng, const Mat& inputs);

// x_0 for a trial: uniform in the initial set E(c, P) (in the flat ellipsoid when P is singular),
// or uniform on its boundary (the unit sphere mapped through P's semi-axes) when on_boundary.
Vec SampleInitialState(const Ellipsoid& initial_set, bool on_boundary, Rng& rng);

}  // namespace bb
