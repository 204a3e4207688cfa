#include "bb/suites/falsification.h"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <stdexcept>

#include "bb/core/ellipsoid.h"
#include "bb/core/random.h"
#include "bb/envs/noise.h"
#include "bb/envs/simulate.h"
#include "bb/suites/trial.h"
#include "bb/verify/falsify.h"

namespace bb {
namespace {

// The worst-case generators whose trajectories seed the search.
constexpr const char* kStartGenerators[] = {"boundary", "vertex"};

}  // namespace

FalsificationObjective::FalsificationObjective(const Scenario& scenario, const Registry& registry,
                                               const std::string& estimator,
                                               const RawParams& params, int horizon)
    : model_(scenario.model()),
      info_(registry.Info(estimator)),
      params_(ParamValues::Parse(info_.params, params, fmt::format("estimator {}", estimator))),
      guarantee_(info_.guarantee),
      space_(scenario, horizon) {
  // Create once for its checks (model, nonlinear support); each evaluation then calls the factory
  // directly, which is what Create does after them.
  registry.Create(estimator, model_, params);
}

FalsificationObjective::Outcome FalsificationObjective::Evaluate(
    const Trajectory& trajectory) const {
  Outcome out;
  if (!trajectory.states.allFinite() || !trajectory.observations.allFinite()) {
    out.value = std::numeric_limits<double>::quiet_NaN();
    return out;
  }
  // A fresh instance per trajectory: exactly what `estimate` replays (no state carried over from
  // earlier candidates, the estimator's own seed from its parameters).
  const std::unique_ptr<Estimator> estimator = info_.factory(model_, params_);
  const std::vector<StepRecord> records = RunTrial(*estimator, trajectory, model_.initial_set());
  out.level = estimator->belief().level;
  out.value = -std::numeric_limits<double>::infinity();
  for (const StepRecord& r : records) {
    const double d = std::isnan(r.distance) ? std::numeric_limits<double>::infinity() : r.distance;
    if (d > out.value) {
      out.value = d;
      out.step = r.t;
    }
  }
  return out;
}

FalsificationResult Falsify(const Scenario& scenario, const Registry& registry,
                            const std::string& estimator, const RawParams& params,
                            const FalsificationOptions& options) {
  if (options.horizon < 1 || options.horizon > kMaxFalsifyHorizon) {
    throw std::invalid_argument(
        fmt::format("Falsify: horizon {} outside [1, {}]", options.horizon, kMaxFalsifyHorizon));
  }
  if (options.budget < 1 || options.budget > kMaxFalsifyBudget) {
    throw std::invalid_argument(
        fmt::format("Falsify: budget {} outside [1, {}]", options.budget, kMaxFalsifyBudget));
  }
  if (options.generator_starts < 0) {
    throw std::invalid_argument("Falsify: generator_starts must be >= 0");
  }
  const auto start = std::chrono::steady_clock::now();
  const FalsificationObjective objective(scenario, registry, estimator, params, options.horizon);
  const FalsificationSpace& space = objective.space();

  CubeSearchOptions search;
  search.budget = options.budget;
  search.seed = options.seed;
  search.stop_above = options.stop_above;
  for (const char* name : kStartGenerators) {
    const std::unique_ptr<NoiseGenerator> generator = MakeNoiseGenerator(name, {});
    for (int k = 0; k < options.generator_starts; ++k) {
      Rng rng = MakeRng(options.seed, {StableHash(fmt::format("falsify/{}", name)),
                                       static_cast<std::uint64_t>(k)});
      const Trajectory trajectory = Simulate(scenario, *generator, {.steps = options.horizon}, rng);
      search.starts.push_back(space.Encode(trajectory));
    }
  }

  FalsificationResult result;
  result.dim = space.dim();
  result.guarantee = objective.guarantee();
  if (space.dim() == 0) {
    // A point initial set and zero noise: one trajectory, nothing to search.
    result.point = Vec(0);
    result.evaluations = 1;
  } else {
    const CubeSearchResult found = MaximizeOnCube(
        space.dim(),
        [&](const VecRef& z) {
          const double value = objective.Evaluate(z).value;
          if (options.on_evaluation) options.on_evaluation(z, value);
          return value;
        },
        search);
    result.point = found.point.size() == space.dim() ? found.point : Vec(Vec::Zero(space.dim()));
    result.evaluations = found.evaluations;
    result.generator_value = found.start_value;
  }
  // One more run at the best point for its step and trajectory (deterministic: the same value).
  result.trajectory = space.Decode(result.point);
  const FalsificationObjective::Outcome best = objective.Evaluate(result.trajectory);
  result.value = best.value;
  result.step = best.step;
  result.level = best.level;
  result.guarantee_broken =
      result.guarantee == Guarantee::kGuaranteed && result.value > 1.0 + kContainmentTol;
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace bb
