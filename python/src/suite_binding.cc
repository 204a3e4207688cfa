// _run_suite(path_or_dict, threads): a suite run as `beliefbench run` runs it, returning the
// results.json document and the per-trial and per-step figures as columns (beliefbench/__init__.py
// turns them into numpy structured arrays). The GIL is released during the run; Ctrl-C stops it.
#include <fmt/format.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <optional>
#include <string>
#include <vector>

#include "bb/core/error.h"
#include "bb/reports/json_report.h"
#include "bb/suites/runner.h"
#include "bb/suites/suite_file.h"
#include "bb/suites/suite_report.h"
#include "bb/suites/validate.h"
#include "bindings.h"
#include "interrupt_guard.h"
#include "python_args.h"
#include "python_yaml.h"

namespace bb::python {

namespace py = pybind11;

namespace {

// Where messages about a suite given as a dict point.
constexpr const char* kSuiteWhere = "suite";

// One column per field; `labels` are the cell's row labels (scenario, noise, estimator or task,
// estimator, policy).
struct Columns {
  std::vector<int> cell;
  std::vector<std::vector<std::string>> labels;
  std::map<std::string, std::vector<double>> numbers;
  std::map<std::string, std::vector<std::int64_t>> counts;

  py::dict ToPython(const std::vector<std::string>& label_names) const {
    py::dict out;
    out["cell"] = py::array_t<int>(static_cast<py::ssize_t>(cell.size()), cell.data());
    for (std::size_t k = 0; k < label_names.size(); ++k) {
      py::list column;
      for (const std::vector<std::string>& row : labels) column.append(row[k]);
      out[py::str(label_names[k])] = column;
    }
    for (const auto& [name, values] : counts) {
      out[py::str(name)] =
          py::array_t<std::int64_t>(static_cast<py::ssize_t>(values.size()), values.data());
    }
    for (const auto& [name, values] : numbers) {
      out[py::str(name)] =
          py::array_t<double>(static_cast<py::ssize_t>(values.size()), values.data());
    }
    return out;
  }
};

void AddTrialRows(const CellRecords& records, int cell, const std::vector<std::string>& labels,
                  bool closed_loop, Columns& trials, Columns& steps) {
  for (const TrialFigures& row : records.trials) {
    trials.cell.push_back(cell);
    trials.labels.push_back(labels);
    trials.counts["trial"].push_back(row.trial);
    trials.counts["steps"].push_back(row.steps);
    trials.counts["misses"].push_back(row.misses);
    trials.counts["inconsistent_steps"].push_back(row.inconsistent_steps);
    trials.counts["unresolved_steps"].push_back(row.unresolved_steps);
    trials.counts["diverged_steps"].push_back(row.diverged_steps);
    trials.numbers["max_distance"].push_back(row.max_distance);
    trials.numbers["mean_trace"].push_back(row.mean_trace);
    trials.numbers["rmse"].push_back(row.rmse);
    trials.numbers["ns_mean"].push_back(row.ns_mean);
    if (closed_loop) {
      trials.numbers["total_return"].push_back(row.total_return);
      trials.numbers["cost"].push_back(row.cost);
      trials.counts["violation_steps"].push_back(row.violation_steps);
      trials.counts["shield_interventions"].push_back(row.shield_interventions);
    }
  }
  for (const StepFigures& row : records.steps) {
    steps.cell.push_back(cell);
    steps.labels.push_back(labels);
    steps.counts["trial"].push_back(row.trial);
    steps.counts["t"].push_back(row.t);
    steps.counts["contained"].push_back(row.contained);
    steps.numbers["trace"].push_back(row.trace);
    steps.numbers["distance"].push_back(row.distance);
    steps.numbers["error_norm"].push_back(row.error_norm);
    steps.numbers["ns"].push_back(row.ns);
    if (closed_loop) {
      steps.numbers["reward"].push_back(row.reward);
      steps.numbers["cost"].push_back(row.cost);
    }
  }
}

Suite LoadSuite(const py::object& suite) {
  if (py::isinstance<py::dict>(suite)) {
    Suite parsed = SuiteFromNode(ToYamlNode(suite, kSuiteWhere), kSuiteWhere);
    ValidateSuite(parsed, BuiltinRegistry());
    return parsed;
  }
  if (py::isinstance<py::str>(suite) || py::hasattr(suite, "__fspath__")) {
    return ReadSuiteFile(PathText(suite, kSuiteWhere));
  }
  throw InputError(kSuiteWhere, "expected a suite file's path or a dict (the suite file's keys)");
}

py::dict RunSuiteBinding(const py::object& suite_argument, std::optional<int> threads) {
  const Suite suite = LoadSuite(suite_argument);
  RunOptions options;
  if (threads) {
    if (*threads < 1 || *threads > kMaxThreads) {
      throw InputError("threads", fmt::format("expected 1 to {}, got {}", kMaxThreads, *threads));
    }
    options.threads = *threads;
  }
  SuiteRun run;
  {
    const InterruptGuard interrupt;
    options.stop_requested = [&interrupt] { return interrupt.Requested(); };
    const py::gil_scoped_release unlocked;
    run = suite.tasks.empty() ? RunSuite(suite, options) : RunClosedLoopSuite(suite, options);
  }
  const Report report = MakeSuiteReport(suite, run);

  Columns trials, steps;
  const bool closed_loop = !suite.tasks.empty();
  std::vector<std::string> label_names;
  if (closed_loop) {
    label_names = {"task", "estimator", "policy"};
    for (std::size_t i = 0; i < run.closed_loop_cells.size(); ++i) {
      const ClosedLoopCellResult& cell = run.closed_loop_cells[i];
      const std::vector<std::string> labels = {suite.tasks[cell.cell.task].name,
                                               suite.estimators[cell.cell.estimator].name,
                                               suite.policies[cell.cell.policy].name};
      AddTrialRows(cell.records, static_cast<int>(i), labels, true, trials, steps);
    }
  } else {
    label_names = {"scenario", "noise", "estimator"};
    for (std::size_t i = 0; i < run.cells.size(); ++i) {
      const CellResult& cell = run.cells[i];
      const ScenarioEntry& scenario = suite.scenarios[cell.cell.scenario];
      const std::vector<std::string> labels = {scenario.name, scenario.noise,
                                               suite.estimators[cell.cell.estimator].name};
      AddTrialRows(cell.records, static_cast<int>(i), labels, false, trials, steps);
    }
  }
  py::dict out;
  out["results"] = py::module_::import("json").attr("loads")(FormatResultsJson(report));
  out["trials"] = trials.ToPython(label_names);
  out["steps"] = steps.ToPython(label_names);
  return out;
}

}  // namespace

void BindSuite(py::module_& module) {
  module.def("_run_suite", &RunSuiteBinding, py::arg("suite"), py::arg("threads") = py::none());
}

}  // namespace bb::python
