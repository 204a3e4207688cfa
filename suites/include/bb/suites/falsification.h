// Falsification: searching the admissible noise sequences and initial states of a scenario for the
// one that puts the true state farthest outside an estimator's belief set (docs/falsification.md).
// A value above 1 + kContainmentTol for an estimator that declares a guarantee is a counterexample
// to that guarantee; finding none is evidence, not a proof.
#pragma once

#include <cstdint>
#include <functional>
#include <limits>
#include <string>

#include "bb/core/belief.h"
#include "bb/core/params.h"
#include "bb/core/trajectory.h"
#include "bb/envs/scenario.h"
#include "bb/estimators/registry.h"
#include "bb/suites/falsification_space.h"

namespace bb {

// Limits of the options (what the CLI accepts).
inline constexpr int kMaxFalsifyHorizon = 100'000;
inline constexpr int kMaxFalsifyBudget = 100'000'000;

inline constexpr int kAutoStarts = -1;
inline constexpr int kDefaultStarts = 100;

struct FalsificationOptions {
  int horizon = 20;  // steps T of each candidate trajectory
  // Trajectories evaluated (objective calls), starts included. 20 000 takes ~1 s for sm-ellipsoid
  // on constant-velocity at T = 20 on one core of the reference machine (docs/falsification.md).
  int budget = 20000;
  std::uint64_t seed = 0;  // of the search and of the generator starts
  // Starting points: this many trajectories of the worst-case noise generators (`boundary` and
  // `vertex` in turn: x_0 on the boundary of the initial set, noise on its bound), encoded as
  // decision vectors, so the result is never below what those generators reach. 0: a pure
  // search. kAutoStarts: kDefaultStarts, but at most a tenth of the budget.
  int generator_starts = kAutoStarts;
  // Stop as soon as a value above this is found (+infinity: spend the whole budget).
  double stop_above = std::numeric_limits<double>::infinity();
  // Called after every evaluation with its decision vector and value (progress, the best point so
  // far). An exception it throws stops the search and leaves Falsify (e.g. Interrupted).
  std::function<void(const VecRef& z, double value)> on_evaluation = nullptr;
};

// The objective: one trial of a fresh estimator instance over a trajectory (what `estimate`
// does with the same data), scored by the largest normalised distance of the truth from the belief
// set over the steps.
class FalsificationObjective {
 public:
  struct Outcome {
    // max_t (x_t - c_t)^T P_t^+ (x_t - c_t) (Ellipsoid::NormalizedDistance); a NaN distance (a
    // broken belief) counts as +infinity, as a miss does in verify's MakeRecord. NaN when the
    // trajectory itself is not finite (the scenario overflowed: no information about the
    // estimator).
    double value = 0;
    int step = -1;  // the first step with that value; -1 for NaN
    // What the search maximises: the largest distance over the steps after the first, with step 0
    // counted only where it is a miss (> 1 + kContainmentTol) or the only step. A sound set is
    // tight at step 0 (every boundary start scores exactly 1 there), so `value` is flat at 1 over
    // a whole region of the cube and hides how close later steps come to a miss; this score is
    // not, and it exceeds 1 + kContainmentTol exactly where `value` does. NaN as `value`.
    double search_value = 0;
    double level = 1;  // the belief's coverage level after the trial (1 for guaranteed sets)
  };

  // Validates the estimator name, its parameters and the model like Registry::Create (InputError).
  // Keeps references to the scenario and the registry.
  FalsificationObjective(const Scenario& scenario, const Registry& registry,
                         const std::string& estimator, const RawParams& params, int horizon);

  const FalsificationSpace& space() const { return space_; }
  // The guarantee the estimator declares in the registry.
  Guarantee guarantee() const { return guarantee_; }

  Outcome Evaluate(const VecRef& z) const { return Evaluate(space_.Decode(z)); }
  Outcome Evaluate(const Trajectory& trajectory) const;

 private:
  const SystemModel& model_;
  const EstimatorInfo& info_;
  ParamValues params_;
  Guarantee guarantee_;
  FalsificationSpace space_;
};

struct FalsificationResult {
  // The largest normalised distance J seen at any evaluation (Outcome::value; the search itself
  // maximises Outcome::search_value, which is above 1 + kContainmentTol exactly where J is).
  double value = 0;
  int step = -1;            // the step where it occurs
  Trajectory trajectory;    // the counterexample (or the worst case found): truth included
  Vec point;                // its decision vector
  int evaluations = 0;      // trajectories evaluated by the search (<= budget)
  int nan_evaluations = 0;  // of which not finite (no information: the scenario overflowed)
  int starts = 0;           // generator trajectories the search started from
  int dim = 0;              // decision-space dimension
  // Largest distance (Outcome::value) of the generator starts alone (-infinity without starts,
  // or when none of them is finite).
  double generator_value = -std::numeric_limits<double>::infinity();
  Guarantee guarantee = Guarantee::kGuaranteed;  // declared by the estimator
  double level = 1;  // the belief's coverage level (a confidence set's; 1 for guaranteed sets)
  // The estimator declares a guarantee and value > 1 + kContainmentTol.
  bool guarantee_broken = false;
  double seconds = 0;  // wall time of the search
};

// Maximises FalsificationObjective over FalsificationSpace with verify's MaximizeOnCube, seeded
// with the generator starts. Deterministic for (scenario, estimator, params, options). Throws
// InputError for a bad estimator name or parameter, or when every trajectory evaluated overflowed
// (a scenario that diverges with its parameters: nothing can be judged), and std::invalid_argument
// for invalid options (horizon or budget outside [1, kMax...]). A trajectory that is not finite is
// a counted "no information" point (nan_evaluations), never an error by itself.
FalsificationResult Falsify(const Scenario& scenario, const Registry& registry,
                            const std::string& estimator, const RawParams& params,
                            const FalsificationOptions& options = {});

}  // namespace bb
