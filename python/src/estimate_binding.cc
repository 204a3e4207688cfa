// estimate(model, data, estimator, **params): one estimator over a trajectory, exactly the loop of
// `beliefbench estimate` (the suites' RunTrial), with the per-step sets and, with truth, the
// containment verdicts as numpy arrays.
#include <fmt/format.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <optional>
#include <string>
#include <vector>

#include "bb/core/error.h"
#include "bb/envs/model_file.h"
#include "bb/reports/listing.h"
#include "bb/suites/interrupted.h"
#include "bb/suites/trial.h"
#include "bb/verify/noise_check.h"
#include "bindings.h"
#include "estimator_binding.h"
#include "interrupt_guard.h"
#include "python_args.h"
#include "trajectory_arrays.h"

namespace bb::python {

namespace py = pybind11;

namespace {

// A finding about the data, not an error: warned, and the run goes on (as the command line
// warns and goes on).
void WarnInconsistent(const std::string& message) {
  const py::object category =
      py::module_::import("beliefbench._core").attr("InconsistentDataWarning");
  if (PyErr_WarnEx(category.ptr(), message.c_str(), 1) != 0) throw py::error_already_set();
}

py::dict Estimate(const PyModel& model, const py::object& data, const py::object& estimator,
                  const py::kwargs& params) {
  PyEstimator made;
  Estimator* runner = nullptr;
  if (py::isinstance<py::str>(estimator)) {
    const std::string name = estimator.cast<std::string>();
    made = MakeEstimator(name, model, RawParamsFrom(params, "estimator " + name));
    runner = made.estimator.get();
  } else {
    if (!params.empty()) {
      throw InputError("estimate", "parameters go to make_estimator when an Estimator is given");
    }
    PyEstimator& given = estimator.cast<PyEstimator&>();
    if (given.model != model.model) {
      throw InputError("estimate", "the Estimator was made for another Model");
    }
    runner = given.estimator.get();
  }

  Trajectory trajectory;
  if (py::isinstance<py::str>(data) || py::hasattr(data, "__fspath__")) {
    trajectory = ReadDataFile(PathText(data, "data"), *model.model);
  } else if (py::isinstance<py::dict>(data)) {
    trajectory = TrajectoryFromArrays(py::reinterpret_borrow<py::dict>(data), *model.model);
  } else {
    throw InputError("data", "expected a data file's path or a dict of arrays (y, u, x, t)");
  }

  const int steps = trajectory.steps();
  const int n = model.model->state_dim();
  const bool truth = trajectory.has_truth();
  py::array_t<double> center({steps, n});
  py::array_t<double> shape({steps, n, n});
  py::array_t<double> trace(steps);
  py::array_t<double> distance(steps);
  py::array_t<bool> contained(steps);
  py::array_t<bool> unresolved(steps);
  py::array_t<double> nanoseconds(steps);
  std::vector<StepStatus> status(static_cast<std::size_t>(steps));
  {
    auto c = center.mutable_unchecked<2>();
    auto s = shape.mutable_unchecked<3>();
    double* tr = trace.mutable_data();
    double* d = distance.mutable_data();
    bool* in = contained.mutable_data();
    bool* un = unresolved.mutable_data();
    double* ns = nanoseconds.mutable_data();
    const InterruptGuard interrupt;
    // An estimator made here is this call's alone, so other Python threads may run meanwhile;
    // a caller's Estimator object stays under the GIL, which keeps another thread from stepping
    // it during the run.
    std::optional<py::gil_scoped_release> unlocked;
    if (made.estimator) unlocked.emplace();
    ForEachStep(*runner, trajectory, model.model->initial_set(),
                [&](const StepRecord& record, const Estimator& est) {
                  if (interrupt.Requested()) throw Interrupted();
                  const Ellipsoid& set = est.belief().set;
                  const int t = record.t;
                  for (int i = 0; i < n; ++i) {
                    c(t, i) = set.center()(i);
                    for (int j = 0; j < n; ++j) s(t, i, j) = set.shape()(i, j);
                  }
                  tr[t] = record.trace;
                  d[t] = record.distance;
                  in[t] = record.contained;
                  un[t] = record.unresolved;
                  ns[t] = static_cast<double>(record.nanoseconds);
                  status[static_cast<std::size_t>(t)] = record.status;
                });
  }

  py::list status_list;
  std::vector<int> inconsistent;
  for (int t = 0; t < steps; ++t) {
    const StepStatus step = status[static_cast<std::size_t>(t)];
    status_list.append(std::string(ToString(step)));
    if (step == StepStatus::kInconsistent) inconsistent.push_back(t);
  }
  py::dict out;
  py::array_t<double> times(steps);
  std::copy(trajectory.times.begin(), trajectory.times.end(), times.mutable_data());
  out["t"] = times;
  out["status"] = py::module_::import("numpy").attr("array")(status_list);
  out["center"] = center;
  out["shape"] = shape;
  out["trace"] = trace;
  out["ns"] = nanoseconds;
  if (!inconsistent.empty()) {
    WarnInconsistent(fmt::format(
        "{} of {} steps inconsistent with the declared noise bounds (status 'inconsistent'): t "
        "= {}",
        inconsistent.size(), steps, ListFirst(inconsistent.size(), [&](std::size_t i) {
          return std::to_string(inconsistent[i]);
        })));
  }
  if (truth) {
    out["contained"] = contained;
    out["unresolved"] = unresolved;
    out["distance"] = distance;
    // A guaranteed set is only promised to contain a truth that respects the bounds: the steps
    // where it does not are reported, as the command line reports them.
    const std::vector<NoiseViolation> violations =
        CheckNoiseAgainstBounds(*model.model, trajectory);
    py::list rows;
    for (const NoiseViolation& v : violations) {
      rows.append(py::dict(py::arg("term") = std::string(ToString(v.term)), py::arg("t") = v.t,
                           py::arg("gauge") = v.gauge));
    }
    out["bound_violations"] = rows;
    if (!violations.empty()) {
      WarnInconsistent(fmt::format(
          "the ground truth violates the declared bounds {} time{} (no estimator is promised to "
          "contain it after that): {}",
          violations.size(), violations.size() == 1 ? "" : "s",
          ListFirst(violations.size(), [&](std::size_t i) {
            return fmt::format("{} at t = {} (gauge {:.6g})", ToString(violations[i].term),
                               violations[i].t, violations[i].gauge);
          })));
    }
  }
  return out;
}

}  // namespace

void BindEstimate(py::module_& module) {
  module.attr("InconsistentDataWarning") =
      py::reinterpret_steal<py::object>(PyErr_NewExceptionWithDoc(
          "beliefbench.InconsistentDataWarning",
          "Data that contradict the declared noise bounds: observations no state explains "
          "(the steps are flagged 'inconsistent') or a ground truth outside the bounds "
          "(listed in bound_violations); the run goes on.",
          PyExc_UserWarning, nullptr));
  module.def("estimate", &Estimate, py::arg("model"), py::arg("data"), py::arg("estimator"),
             R"(Runs an estimator over a trajectory, as `beliefbench estimate` does.

data: a data file's path (docs/file-formats.md) or a dict of arrays: y (T x p; a row of NaN is a
missing observation), u (T x m; optional without inputs), x (T x n; optional truth), t (optional).
estimator: a name (with its parameters as keywords) or an Estimator made for this model.
Returns a dict: t, status (T strings), center (T x n), shape (T x n x n), trace, ns (the step's
wall time), and with truth contained, unresolved (bool arrays), distance and bound_violations
(each {term: "initial state", "process noise" or "observation noise", t, gauge}: where the
truth leaves the declared bounds). Row t holds the set for x_t given y_0..y_t. Inconsistent
steps and bound violations raise an InconsistentDataWarning, not an error.)");
}

}  // namespace bb::python
