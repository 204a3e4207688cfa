// falsify(scenario, estimator, *, horizon, budget, starts, seed, scenario_params, **params): the
// search of `beliefbench falsify` (suites/falsification.h), its options checked with the command
// line's limits and messages, the GIL released while it runs and Ctrl-C stopping it.
#include <fmt/format.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <memory>
#include <string>

#include "array_convert.h"
#include "bb/core/error.h"
#include "bb/envs/scenario.h"
#include "bb/estimators/registry.h"
#include "bb/suites/falsification.h"
#include "bb/suites/interrupted.h"
#include "bindings.h"
#include "interrupt_guard.h"
#include "model_binding.h"
#include "python_args.h"
#include "trajectory_arrays.h"

namespace bb::python {

namespace py = pybind11;

namespace {

py::dict ResultDict(const FalsificationResult& r) {
  py::dict out;
  out["value"] = r.value;
  out["step"] = r.step;
  out["guarantee"] = std::string(ToString(r.guarantee));
  out["level"] = r.level;
  out["guarantee_broken"] = r.guarantee_broken;
  out["evaluations"] = r.evaluations;
  out["nan_evaluations"] = r.nan_evaluations;
  out["starts"] = r.starts;
  out["dim"] = r.dim;
  out["generator_value"] = r.generator_value;
  out["seconds"] = r.seconds;
  out["point"] = CopyToArray(r.point);
  out["trajectory"] = TrajectoryToArrays(r.trajectory);
  return out;
}

py::dict FalsifyCall(const std::string& scenario_name, const std::string& estimator,
                     const py::object& horizon, const py::object& budget, const py::object& starts,
                     const py::object& seed, const py::object& scenario_params,
                     const py::kwargs& params) {
  // In the command line's order, with its limits (cli/falsify_command.cc).
  FalsificationOptions options;
  options.horizon = static_cast<int>(WholeNumber(horizon, 1, kMaxFalsifyHorizon, "horizon"));
  options.budget = static_cast<int>(WholeNumber(budget, 1, kMaxFalsifyBudget, "budget"));
  if (!starts.is_none()) {
    options.generator_starts = static_cast<int>(WholeNumber(starts, 0, options.budget, "starts"));
  }
  options.seed = SeedNumber(seed, "seed");
  const RawParams estimator_params = RawParamsFrom(params, "estimator " + estimator);
  const std::unique_ptr<Scenario> scenario = MakeScenario(
      scenario_name,
      ParamsFromDict(scenario_params, "scenario_params", "scenario " + scenario_name), "scenario");

  FalsificationResult result;
  {
    const InterruptGuard interrupt;
    options.on_evaluation = [&interrupt](const VecRef& /*z*/, double /*value*/) {
      if (interrupt.Requested()) throw Interrupted();
    };
    const py::gil_scoped_release unlocked;
    result = Falsify(*scenario, BuiltinRegistry(), estimator, estimator_params, options);
  }
  return ResultDict(result);
}

}  // namespace

void BindFalsify(py::module_& module) {
  module.def(
      "falsify", &FalsifyCall, py::arg("scenario"), py::arg("estimator"), py::kw_only(),
      py::arg("horizon") = 20, py::arg("budget") = 20000, py::arg("starts") = py::none(),
      py::arg("seed") = 0, py::arg("scenario_params") = py::none(),
      R"(Searches a scenario's admissible trajectories for a counterexample, as `beliefbench falsify` does.

Every noise sequence inside the scenario's bounds and every initial state inside its initial set
is a candidate; the search maximises the largest normalised distance (x - c)^T P^+ (x - c) of the
truth from the estimator's set over the steps (1: the boundary). horizon: steps per candidate
(1..100000); budget: candidates evaluated (1..100000000); starts: trajectories of the boundary
and vertex generators to start from (0..budget; None: 100, at most a tenth of the budget); seed:
of the search. The estimator's parameters are keywords, the scenario's a dict.

Returns a dict: value, step (where it occurs), guarantee ("guaranteed" or "confidence"), level,
guarantee_broken (a guaranteed estimator and value > 1 + 1e-9), evaluations, nan_evaluations,
starts, dim (decision variables), generator_value (the starts alone; -inf without), seconds,
point (the decision vector) and trajectory (t, u, y, x: the worst case found, for estimate()
with Model.from_scenario). The GIL is released while it runs; Ctrl-C raises KeyboardInterrupt.)");
}

}  // namespace bb::python
