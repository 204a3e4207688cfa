// beliefbench estimate (--model M.yaml | --scenario S [--scenario-param k=v ...]) --data D.csv
//                      --estimator NAME [--param k=v ...] --out F.csv
#include <fmt/format.h>

#include <filesystem>
#include <iostream>

#include "args.h"
#include "bb/core/error.h"
#include "bb/core/quote.h"
#include "bb/envs/model_file.h"
#include "bb/envs/scenario.h"
#include "bb/estimators/registry.h"
#include "bb/reports/atomic_file.h"
#include "bb/reports/csv.h"
#include "bb/reports/listing.h"
#include "bb/reports/number_format.h"
#include "bb/reports/output_path.h"
#include "bb/suites/interrupted.h"
#include "bb/suites/trial.h"
#include "bb/verify/noise_check.h"
#include "commands.h"
#include "exit_codes.h"
#include "input_files.h"
#include "param_option.h"
#include "progress_option.h"
#include "signals.h"

namespace bb::cli {
namespace {

constexpr const char* kHelp =
    R"(usage: beliefbench estimate --model M.yaml --data D.csv --estimator NAME
                            [--param name=value ...] --out F.csv
       beliefbench estimate --scenario S [--scenario-param name=value ...] --data D.csv
                            --estimator NAME [--param name=value ...] --out F.csv

Runs one estimator over logged data and writes the set for x_t given y_0..y_t at every row.

options:
  --model M.yaml       the system: A, optional B, C, process_noise, observation_noise,
                       initial_set (docs/file-formats.md)
  --scenario S         or the system of a built-in scenario (`beliefbench list`), e.g. to replay
                       a `beliefbench falsify` counterexample
  --scenario-param name=value
                       a parameter of that scenario (repeatable)
  --data D.csv         header t,u0..u{m-1},y0..y{p-1}[,x0..x{n-1}]; row t holds y_t (all y cells
                       empty: no observation) and the input u_t applied after it; x = ground truth
  --estimator NAME     an estimator from `beliefbench list`
  --param name=value   an estimator parameter (repeatable)
  --out F.csv          output: t,status,c0..c{n-1},P0_0,P0_1,...,P{n-1}_{n-1},trace, plus
                       contained (true, false or unresolved), distance when the data carry
                       ground truth; never one of the input files; a symbolic link is written
                       through
  --quiet              no progress line on stderr
  -h, --help           show this help

Observations that contradict the bounds are not an error: those rows get status `inconsistent`,
a warning names them, and the exit status is 0. Bad input: one error line, exit status 2, no
output file.
)";

std::vector<std::string> Header(int n, bool truth) {
  std::vector<std::string> h = {"t", "status"};
  for (int i = 0; i < n; ++i) h.push_back(fmt::format("c{}", i));
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) h.push_back(fmt::format("P{}_{}", i, j));
  }
  h.push_back("trace");
  if (truth) {
    h.push_back("contained");
    h.push_back("distance");
  }
  return h;
}

}  // namespace

int EstimateCommand(const std::vector<std::string>& args) {
  const ParsedArgs parsed = ParseArgs(args,
                                      {{"model"},
                                       {"scenario"},
                                       {"scenario-param", /*repeatable=*/true},
                                       {"data"},
                                       {"estimator"},
                                       {"param", /*repeatable=*/true},
                                       {"out"},
                                       kQuietOption},
                                      "estimate");
  if (parsed.help) {
    std::cout << kHelp;
    return kExitOk;
  }
  if (!parsed.positional.empty()) {
    throw InputError("estimate",
                     fmt::format("unexpected argument {}", QuoteExcerpt(parsed.positional[0])));
  }
  if (parsed.has("model") == parsed.has("scenario")) {
    throw InputError(parsed.has("model") ? "--scenario" : "--model",
                     parsed.has("model") ? "is an alternative to --model; give one of them"
                                         : "missing (required, or --scenario S)");
  }
  if (parsed.has("scenario-param") && !parsed.has("scenario")) {
    throw InputError("--scenario-param", "needs --scenario");
  }
  const std::string& data_path = parsed.Required("data");
  const std::string& name = parsed.Required("estimator");
  const std::string& out_path = parsed.Required("out");
  const RawParams params = ParseParamOption(parsed, "param");
  // Every file this command reads is protected, and the output is checked before any work.
  std::vector<std::filesystem::path> inputs = {data_path};
  if (parsed.has("model")) inputs.emplace_back(parsed.Required("model"));
  AddInputFiles(params, inputs);
  AddInputFiles(ParseParamOption(parsed, "scenario-param"), inputs);
  const std::filesystem::path out_file = CheckOutputFile(out_path, "--out", inputs);

  SystemModel model;
  if (parsed.has("scenario")) {
    const std::string& scenario_name = parsed.Required("scenario");
    const std::unique_ptr<Scenario> scenario =
        MakeScenario(scenario_name, ParseParamOption(parsed, "scenario-param"), "--scenario");
    model = scenario->model();
  } else {
    model = ReadModelFile(parsed.Required("model"));
  }
  std::vector<int> data_lines;  // the file line of each step, as in ReadDataFile's errors
  const Trajectory data = ReadDataFile(data_path, model, &data_lines);
  const std::unique_ptr<Estimator> estimator = BuiltinRegistry().Create(name, model, params);

  const int n = model.state_dim();
  const bool truth = data.has_truth();
  std::string csv = CsvLine(Header(n, truth));
  std::vector<int> inconsistent;
  std::int64_t misses = 0;
  std::int64_t degenerate = 0;
  std::int64_t solver_failed = 0;
  std::int64_t diverged = 0;
  std::int64_t unresolved = 0;
  double trace_sum = 0;
  std::vector<std::string> row;
  const auto write_row = [&](const StepRecord& record, const Estimator& est) {
    const Ellipsoid& set = est.belief().set;
    row.clear();
    row.push_back(FormatNumber(data.times[static_cast<std::size_t>(record.t)]));
    row.emplace_back(ToString(record.status));
    for (int i = 0; i < n; ++i) row.push_back(FormatNumber(set.center()(i)));
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) row.push_back(FormatNumber(set.shape()(i, j)));
    }
    row.push_back(FormatNumber(record.trace));
    if (truth) {
      row.emplace_back(record.contained ? "true" : record.unresolved ? "unresolved" : "false");
      row.push_back(FormatNumber(record.distance));
    }
    csv += CsvLine(row);
    switch (record.status) {
      case StepStatus::kOk:
        break;
      case StepStatus::kInconsistent:
        inconsistent.push_back(record.t);
        break;
      case StepStatus::kDegenerate:
        ++degenerate;
        break;
      case StepStatus::kSolverFailed:
        ++solver_failed;
        break;
      case StepStatus::kDiverged:
        ++diverged;
        break;
    }
    if (record.unresolved) ++unresolved;
    if (!record.contained && !record.unresolved && record.status != StepStatus::kDiverged) {
      ++misses;
    }
    // A diverged belief has no trace: the mean is over the finite ones.
    if (record.status != StepStatus::kDiverged) trace_sum += record.trace;
  };
  const std::unique_ptr<ProgressReporter> progress =
      MakeProgress(parsed, "estimate", "rows", data.steps());
  RunTrial(*estimator, data, model.initial_set(),
           [&](const StepRecord& record, const Estimator& est) {
             if (StopRequested()) throw Interrupted();
             write_row(record, est);
             progress->Update(record.t + 1);
           });
  progress->Finish();
  WriteFileAtomically(out_file, csv);

  const int steps = data.steps();
  std::string summary = fmt::format("{} steps, {} inconsistent", steps, inconsistent.size());
  if (degenerate > 0) summary += fmt::format(", {} degenerate", degenerate);
  if (solver_failed > 0) summary += fmt::format(", {} solver-failed", solver_failed);
  if (diverged > 0) summary += fmt::format(", {} diverged", diverged);
  if (truth) summary += fmt::format(", {} misses", misses);
  if (unresolved > 0) summary += fmt::format(", {} unresolved", unresolved);
  const std::int64_t finite = steps - diverged;
  summary += fmt::format(", mean trace {}; wrote {}",
                         finite > 0 ? fmt::format("{:.6g}", trace_sum / static_cast<double>(finite))
                                    : std::string("nan"),
                         out_path);
  std::cout << summary << '\n';

  if (!inconsistent.empty()) {
    const std::string listed = ListFirst(inconsistent.size(), [&](std::size_t i) {
      const auto t = static_cast<std::size_t>(inconsistent[i]);
      return fmt::format("{}:{} (t = {})", data_path, data_lines[t], FormatNumber(data.times[t]));
    });
    std::cerr << fmt::format(
        "beliefbench: warning: {}: {} inconsistent step{} (observations contradict the declared "
        "bounds; see the estimator's docs for how it recovers): {}\n",
        data_path, inconsistent.size(), inconsistent.size() == 1 ? "" : "s", listed);
  }
  if (truth) {
    const std::vector<NoiseViolation> violations = CheckNoiseAgainstBounds(model, data);
    if (!violations.empty()) {
      const std::string listed = ListFirst(violations.size(), [&](std::size_t i) {
        const NoiseViolation& v = violations[i];
        const auto t = static_cast<std::size_t>(v.t);
        return fmt::format("{} at {}:{} (t = {}, gauge {:.6g})", ToString(v.term), data_path,
                           data_lines[t], FormatNumber(data.times[t]), v.gauge);
      });
      std::cerr << fmt::format(
          "beliefbench: warning: {}: the ground truth violates the declared bounds {} time{} "
          "(no estimator is promised to contain it after that): {}\n",
          data_path, violations.size(), violations.size() == 1 ? "" : "s", listed);
    }
  }
  return kExitOk;
}

}  // namespace bb::cli
