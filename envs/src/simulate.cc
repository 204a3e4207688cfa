#include "bb/envs/simulate.h"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "sampling.h"

namespace bb {

Vec SampleInitialState(const Ellipsoid& initial_set, bool on_boundary, Rng& rng) {
  return on_boundary ? envs_internal::SampleOnEllipsoidBoundary(initial_set, rng)
                     : envs_internal::SampleInEllipsoid(initial_set, rng);
}

namespace {

// Simulate's loop; u_t from `inputs` when given, else from the scenario.
Trajectory SimulateWith(const Scenario& scenario, const NoiseGenerator& noise,
                        const SimulationOptions& options, Rng& rng, const Mat* inputs) {
  if (options.steps < 0) throw std::invalid_argument("Simulate: steps must be >= 0");
  if (!(options.missing_probability >= 0 && options.missing_probability <= 1)) {
    throw std::invalid_argument("Simulate: missing_probability must be in [0, 1]");
  }
  const SystemModel& model = scenario.model();
  const int n = model.state_dim();
  const int m = model.input_dim();
  const int p = model.obs_dim();
  const int steps = options.steps;

  // A separate stream for the mask keeps common random numbers across missing probabilities.
  Rng mask_rng = MakeRng(rng(), {StableHash("missing-observations")});

  Trajectory out;
  out.inputs.resize(m, steps);
  out.observations.resize(p, steps);
  out.states.resize(n, steps);
  out.observed.assign(static_cast<std::size_t>(steps), 1);
  out.times.resize(static_cast<std::size_t>(steps));

  Vec x = SampleInitialState(model.initial_set(), noise.initial_on_boundary(), rng);
  // The step's vectors, sized once: a step allocates nothing (SampleInto, InputInto).
  Vec next(n), v(model.observation_noise().dim()), w(model.process_noise().dim());
  for (int t = 0; t < steps; ++t) {
    out.times[static_cast<std::size_t>(t)] = t;
    out.states.col(t) = x;
    noise.SampleInto(model.observation_noise(), t, rng, v);
    const bool missing = options.missing_probability > 0 &&
                         Uniform(mask_rng, 0.0, 1.0) < options.missing_probability;
    if (missing) {
      out.observed[static_cast<std::size_t>(t)] = 0;
      out.observations.col(t).setConstant(std::numeric_limits<double>::quiet_NaN());
    } else {
      model.Observe(x, out.observations.col(t));
      out.observations.col(t) += v;
    }
    if (inputs != nullptr) {
      out.inputs.col(t) = inputs->col(t);
    } else {
      scenario.InputInto(t, out.inputs.col(t));
    }
    if (t + 1 < steps) {
      noise.SampleInto(model.process_noise(), t, rng, w);
      model.Propagate(x, out.inputs.col(t), next);
      x = next + w;
    }
  }
  return out;
}

}  // namespace

Trajectory Simulate(const Scenario& scenario, const NoiseGenerator& noise,
                    const SimulationOptions& options, Rng& rng) {
  return SimulateWith(scenario, noise, options, rng, nullptr);
}

Mat InputSchedule(const Scenario& scenario, int steps) {
  if (steps < 0) throw std::invalid_argument("InputSchedule: steps must be >= 0");
  Mat inputs(scenario.model().input_dim(), steps);
  for (int t = 0; t < steps; ++t) scenario.InputInto(t, inputs.col(t));
  return inputs;
}

Trajectory Simulate(const Scenario& scenario, const NoiseGenerator& noise,
                    const SimulationOptions& options, Rng& rng, const Mat& inputs) {
  if (inputs.rows() != scenario.model().input_dim() || inputs.cols() < options.steps) {
    throw std::invalid_argument(
        fmt::format("Simulate: the inputs are {} x {}, expected {} rows and at least {} columns",
                    inputs.rows(), inputs.cols(), scenario.model().input_dim(), options.steps));
  }
  return SimulateWith(scenario, noise, options, rng, &inputs);
}

}  // namespace bb
