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

// A field of the record arrays: one figure of a trial's or a step's row.
template <typename Row>
struct Field {
  const char* name;
  bool integer;           // an int64 column (whole figures, all below 2^53), else float64
  bool closed_loop_only;  // the return and safety figures
  double (*value)(const Row& row);
};

// In the rows' declaration order (core/include/bb/core/trial_records.h).
const Field<TrialFigures> kTrialFields[] = {
    {"trial", true, false, [](const TrialFigures& r) { return static_cast<double>(r.trial); }},
    {"steps", true, false, [](const TrialFigures& r) { return static_cast<double>(r.steps); }},
    {"misses", true, false, [](const TrialFigures& r) { return static_cast<double>(r.misses); }},
    {"inconsistent_steps", true, false,
     [](const TrialFigures& r) { return static_cast<double>(r.inconsistent_steps); }},
    {"unresolved_steps", true, false,
     [](const TrialFigures& r) { return static_cast<double>(r.unresolved_steps); }},
    {"diverged_steps", true, false,
     [](const TrialFigures& r) { return static_cast<double>(r.diverged_steps); }},
    {"max_distance", false, false, [](const TrialFigures& r) { return r.max_distance; }},
    {"mean_trace", false, false, [](const TrialFigures& r) { return r.mean_trace; }},
    {"rmse", false, false, [](const TrialFigures& r) { return r.rmse; }},
    {"ns_mean", false, false, [](const TrialFigures& r) { return r.ns_mean; }},
    {"total_return", false, true, [](const TrialFigures& r) { return r.total_return; }},
    {"cost", false, true, [](const TrialFigures& r) { return r.cost; }},
    {"violation_steps", true, true,
     [](const TrialFigures& r) { return static_cast<double>(r.violation_steps); }},
    {"shield_interventions", true, true,
     [](const TrialFigures& r) { return static_cast<double>(r.shield_interventions); }},
};

const Field<StepFigures> kStepFields[] = {
    {"trial", true, false, [](const StepFigures& r) { return static_cast<double>(r.trial); }},
    {"t", true, false, [](const StepFigures& r) { return static_cast<double>(r.t); }},
    {"trace", false, false, [](const StepFigures& r) { return r.trace; }},
    {"distance", false, false, [](const StepFigures& r) { return r.distance; }},
    {"contained", true, false,
     [](const StepFigures& r) { return static_cast<double>(r.contained); }},
    {"error_norm", false, false, [](const StepFigures& r) { return r.error_norm; }},
    {"ns", false, false, [](const StepFigures& r) { return r.ns; }},
    {"reward", false, true, [](const StepFigures& r) { return r.reward; }},
    {"cost", false, true, [](const StepFigures& r) { return r.cost; }},
};

// The columns of one record array: the cell's index and labels (label_names, one list of str
// each), then every field, present also when there are no rows.
template <typename Row, std::size_t kFields>
py::dict RecordColumns(const std::vector<std::pair<int, const Row*>>& rows,
                       const std::vector<std::vector<std::string>>& cell_labels,
                       const std::vector<std::string>& label_names,
                       const Field<Row> (&fields)[kFields], bool closed_loop) {
  const auto count = static_cast<py::ssize_t>(rows.size());
  py::dict out;
  py::array_t<int> cell(count);
  for (py::ssize_t i = 0; i < count; ++i) cell.mutable_data()[i] = rows[i].first;
  out["cell"] = cell;
  for (std::size_t k = 0; k < label_names.size(); ++k) {
    py::list column;
    for (const auto& row : rows) column.append(cell_labels[row.first][k]);
    out[py::str(label_names[k])] = column;
  }
  for (const Field<Row>& field : fields) {
    if (field.closed_loop_only && !closed_loop) continue;
    if (field.integer) {
      py::array_t<std::int64_t> column(count);
      for (py::ssize_t i = 0; i < count; ++i) {
        column.mutable_data()[i] = static_cast<std::int64_t>(field.value(*rows[i].second));
      }
      out[field.name] = column;
    } else {
      py::array_t<double> column(count);
      for (py::ssize_t i = 0; i < count; ++i) {
        column.mutable_data()[i] = field.value(*rows[i].second);
      }
      out[field.name] = column;
    }
  }
  return out;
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

  const bool closed_loop = !suite.tasks.empty();
  // Every cell's records and labels, in table order.
  std::vector<const CellRecords*> records;
  std::vector<std::vector<std::string>> cell_labels;
  std::vector<std::string> label_names;
  if (closed_loop) {
    label_names = {"task", "estimator", "policy"};
    for (const ClosedLoopCellResult& cell : run.closed_loop_cells) {
      records.push_back(&cell.records);
      cell_labels.push_back({suite.tasks[cell.cell.task].name,
                             suite.estimators[cell.cell.estimator].name,
                             suite.policies[cell.cell.policy].name});
    }
  } else {
    label_names = {"scenario", "noise", "estimator"};
    for (const CellResult& cell : run.cells) {
      const ScenarioEntry& scenario = suite.scenarios[cell.cell.scenario];
      records.push_back(&cell.records);
      cell_labels.push_back(
          {scenario.name, scenario.noise, suite.estimators[cell.cell.estimator].name});
    }
  }
  std::vector<std::pair<int, const TrialFigures*>> trial_rows;
  std::vector<std::pair<int, const StepFigures*>> step_rows;
  for (std::size_t i = 0; i < records.size(); ++i) {
    const int cell = static_cast<int>(i);
    for (const TrialFigures& row : records[i]->trials) trial_rows.emplace_back(cell, &row);
    for (const StepFigures& row : records[i]->steps) step_rows.emplace_back(cell, &row);
  }
  py::dict out;
  out["results"] = py::module_::import("json").attr("loads")(FormatResultsJson(report));
  out["trials"] = RecordColumns(trial_rows, cell_labels, label_names, kTrialFields, closed_loop);
  out["steps"] = RecordColumns(step_rows, cell_labels, label_names, kStepFields, closed_loop);
  return out;
}

}  // namespace

void BindSuite(py::module_& module) {
  module.def("_run_suite", &RunSuiteBinding, py::arg("suite"), py::arg("threads") = py::none());
}

}  // namespace bb::python
