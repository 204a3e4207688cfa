#include "bb/suites/falsification.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iterator>
#include <limits>
#include <stdexcept>

#include "bb/core/ellipsoid.h"
#include "bb/core/error.h"
#include "bb/core/random.h"
#include "bb/envs/noise.h"
#include "bb/envs/simulate.h"
#include "bb/suites/trial.h"
#include "bb/verify/falsify.h"

namespace bb {
namespace {

// The worst-case generators whose trajectories seed the search.
constexpr const char* kStartGenerators[] = {"boundary", "vertex"};
// kAutoStarts: at most one evaluation in this many goes to the generator starts, so a small
// budget (a slow estimator) is still mostly search.
constexpr int kAutoStartsBudgetShare = 10;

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
    out.search_value = out.value;
    return out;
  }
  // A fresh instance per trajectory: exactly what `estimate` replays (no state carried over from
  // earlier candidates, the estimator's own seed from its parameters).
  const std::unique_ptr<Estimator> estimator = info_.factory(model_, params_);
  const std::vector<StepRecord> records = RunTrial(*estimator, trajectory, model_.initial_set());
  out.level = estimator->belief().level;
  out.value = -std::numeric_limits<double>::infinity();
  out.search_value = -std::numeric_limits<double>::infinity();
  const bool one_step = records.size() == 1;
  for (const StepRecord& r : records) {
    double d = std::isnan(r.distance) ? std::numeric_limits<double>::infinity() : r.distance;
    // A step the containment check admits (within its position resolution) is no counterexample.
    if (r.contained) d = std::min(d, 1.0 + kContainmentTol);
    if (d > out.value) {
      out.value = d;
      out.step = r.t;
    }
    if (r.t > 0 || one_step || d > 1 + kContainmentTol) {
      out.search_value = std::max(out.search_value, d);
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
  if (options.generator_starts < 0 && options.generator_starts != kAutoStarts) {
    throw std::invalid_argument("Falsify: generator_starts must be >= 0 or kAutoStarts");
  }
  const int starts = options.generator_starts == kAutoStarts
                         ? std::min(kDefaultStarts, options.budget / kAutoStartsBudgetShare)
                         : options.generator_starts;
  const auto start = std::chrono::steady_clock::now();
  const FalsificationObjective objective(scenario, registry, estimator, params, options.horizon);
  const FalsificationSpace& space = objective.space();

  FalsificationResult result;
  result.dim = space.dim();
  result.guarantee = objective.guarantee();

  CubeSearchOptions search;
  search.seed = options.seed;
  search.stop_above = options.stop_above;
  search.blocks = space.Blocks();
  // The generators in turn, each with its own stream: start k of `boundary` is the same
  // trajectory whatever the number of starts.
  constexpr int kGenerators = std::size(kStartGenerators);
  std::unique_ptr<NoiseGenerator> generators[kGenerators];
  for (int g = 0; g < kGenerators; ++g) generators[g] = MakeNoiseGenerator(kStartGenerators[g], {});
  for (int k = 0; k < starts && k < options.budget && space.dim() > 0; ++k) {
    const int g = k % kGenerators;
    Rng rng = MakeRng(options.seed, {StableHash(fmt::format("falsify/{}", kStartGenerators[g])),
                                     static_cast<std::uint64_t>(k / kGenerators)});
    const Trajectory trajectory =
        Simulate(scenario, *generators[g], {.steps = options.horizon}, rng);
    ++result.starts;
    if (!trajectory.states.allFinite() || !trajectory.observations.allFinite()) {
      // The scenario overflowed on this start: no information, counted like a NaN evaluation.
      ++result.evaluations;
      ++result.nan_evaluations;
      continue;
    }
    search.starts.push_back(space.Encode(trajectory));
  }
  search.budget = options.budget - result.evaluations;
  if (space.dim() == 0) {
    // A point initial set and zero noise: one trajectory, nothing to search.
    result.point = Vec(0);
    result.evaluations = 1;
  } else if (search.budget > 0) {
    // The search is steered by the plateau-free score; the result is the largest distance J seen
    // at any evaluation (at least J at the best-scored point, and above 1 + kContainmentTol
    // exactly where the score is).
    const int start_count = static_cast<int>(search.starts.size());
    int calls = 0;
    double best_value = -std::numeric_limits<double>::infinity();
    Vec best_point;
    const CubeSearchResult found = MaximizeOnCube(
        space.dim(),
        [&](const VecRef& z) {
          const FalsificationObjective::Outcome o = objective.Evaluate(z);
          if (options.on_evaluation) options.on_evaluation(z, o.value);
          if (o.value > best_value) {
            best_value = o.value;
            best_point = z;
          }
          if (++calls == start_count) result.generator_value = best_value;
          return o.search_value;
        },
        search);
    if (calls < start_count) result.generator_value = best_value;  // stopped among the starts
    result.point = best_point.size() == space.dim() ? best_point : Vec(Vec::Zero(space.dim()));
    result.evaluations += found.evaluations;
    result.nan_evaluations += found.nan_evaluations;
  } else {
    result.point = Vec::Zero(space.dim());
  }
  if (result.evaluations > 0 && result.nan_evaluations == result.evaluations) {
    // Nothing to report: every trajectory overflowed before the estimator could be judged.
    throw InputError(
        "falsify",
        fmt::format("all {} trajectories of horizon {} overflowed (not finite): the scenario "
                    "diverges with these parameters; try a shorter --horizon or other "
                    "--scenario-param values",
                    result.evaluations, options.horizon));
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
