// beliefbench falsify --scenario S [--scenario-param k=v ...] --estimator NAME [--param k=v ...]
//                     [--horizon T] [--budget N] [--starts N] [--seed K] [--out F.csv]
//                     [--results DIR]
#include <fmt/format.h>

#include <filesystem>
#include <iostream>
#include <limits>
#include <memory>

#include "args.h"
#include "bb/core/ellipsoid.h"
#include "bb/core/error.h"
#include "bb/core/quote.h"
#include "bb/envs/scenario.h"
#include "bb/estimators/registry.h"
#include "bb/reports/atomic_file.h"
#include "bb/reports/host_info.h"
#include "bb/reports/output_path.h"
#include "bb/reports/result_folder.h"
#include "bb/suites/data_file_text.h"
#include "bb/suites/falsification.h"
#include "bb/suites/interrupted.h"
#include "bb/suites/suite_trial.h"
#include "commands.h"
#include "exit_codes.h"
#include "falsify_results.h"
#include "input_files.h"
#include "param_option.h"
#include "plugin_option.h"
#include "progress_option.h"
#include "signals.h"

namespace bb::cli {
namespace {

constexpr const char* kHelp =
    R"(usage: beliefbench falsify --scenario S [--scenario-param name=value ...] --estimator NAME
                           [--param name=value ...] [--horizon T] [--budget N]
                           [--starts N] [--seed K] [--out counterexample.csv]
                           [--results DIR]

Searches the admissible trajectories of a scenario (every noise sequence inside its bounds, every
initial state inside the initial set) for the one that puts the true state farthest outside the
estimator's set: the largest normalised distance (x - c)^T P^+ (x - c) at any step (1 is the
boundary). NLopt's controlled random search, then subplex, seeded with the trajectories of the
`boundary` and `vertex` noise generators (docs/falsification.md).

options:
  --scenario S                  a scenario from `beliefbench list`
  --scenario-param name=value   a scenario parameter (repeatable)
  --estimator NAME              an estimator from `beliefbench list`
  --param name=value            an estimator parameter (repeatable), as in `estimate`
  --horizon T                   steps of each candidate trajectory, 1 to 100000 (default 20)
  --budget N                    trajectories to evaluate, 1 to 100000000 (default 20000)
  --starts N                    trajectories of the `boundary` and `vertex` generators (in turn)
                                to start from, 0 to the budget (default 100, at most a tenth of
                                the budget); they count against the budget
  --seed K                      seed of the search, 0 to 9007199254740991 (2^53 - 1; default 0)
  --out F.csv                   write the worst trajectory found as a data file with the true
                                state (docs/file-formats.md); `beliefbench estimate --scenario S
                                --data F.csv --estimator NAME --out out.csv` replays it (the
                                printed replay command is quoted for the shell)
  --results DIR                 also write the search into the result folder DIR (as `run
                                --out DIR` does: replaced as a whole, locked while in use):
                                DIR/results.sqlite, an experiment of kind falsify with its
                                settings and findings in the `falsification` table, and
                                DIR/counterexample.csv, the worst trajectory found
  --quiet                       no progress line on stderr
  -h, --help                    show this help

SIGINT (Ctrl-C) or SIGTERM stops the search: the largest distance so far is printed and its
trajectory written to --out if given (exit status 130 or 143).

A guaranteed estimator whose set misses the truth by more than the containment tolerance
(distance > 1 + 1e-9) has a counterexample: its guarantee is broken. Finding none is evidence, not
a proof. A confidence set may miss by design; for it the distance says how far.

Exit status: 0 no counterexample found (or the estimator declares no guarantee); 3 the guarantee is
broken (the counterexample is written to --out if given); 2 bad input (one error line, nothing
written); 1 internal error.
)";

// After SIGINT or SIGTERM: the best point so far, printed and written to --out (if given).
int ReportInterruptedSearch(const Scenario& scenario, int horizon, std::int64_t evaluations,
                            double best_value, const Vec& best_point,
                            const std::filesystem::path& out_file) {
  if (best_point.size() == 0) {
    std::cerr << fmt::format(
        "beliefbench: interrupted by {} after {} evaluations; no point "
        "evaluated yet, nothing written\n",
        SignalName(StopSignal()), evaluations);
    return ExitStatusForSignal(StopSignal());
  }
  std::string wrote;
  if (!out_file.empty()) {
    WriteFileAtomically(out_file,
                        DataFileText(FalsificationSpace(scenario, horizon).Decode(best_point)));
    wrote = "; wrote it to " + out_file.string();
  }
  std::cerr << fmt::format(
      "beliefbench: interrupted by {} after {} evaluations; largest normalised distance so far "
      "{:.12g}{}\n",
      SignalName(StopSignal()), evaluations, best_value, wrote);
  return ExitStatusForSignal(StopSignal());
}

}  // namespace

int FalsifyCommand(const std::vector<std::string>& args) {
  const ParsedArgs parsed = ParseArgs(args,
                                      {{"scenario"},
                                       {"scenario-param", /*repeatable=*/true},
                                       {"estimator"},
                                       {"param", /*repeatable=*/true},
                                       {"horizon"},
                                       {"budget"},
                                       {"starts"},
                                       {"seed"},
                                       {"out"},
                                       {"results"},
                                       kQuietOption},
                                      "falsify");
  if (parsed.help) {
    std::cout << kHelp;
    return kExitOk;
  }
  if (!parsed.positional.empty()) {
    throw InputError("falsify",
                     fmt::format("unexpected argument {}", QuoteExcerpt(parsed.positional[0])));
  }
  const std::string& scenario_name = parsed.Required("scenario");
  const std::string& estimator_name = parsed.Required("estimator");
  const RawParams scenario_params = ParseParamOption(parsed, "scenario-param");
  const RawParams estimator_params = ParseParamOption(parsed, "param");
  FalsificationOptions options;
  if (parsed.has("horizon")) {
    options.horizon = ParseIntOption("horizon", parsed.Required("horizon"), 1, kMaxFalsifyHorizon);
  }
  if (parsed.has("budget")) {
    options.budget = ParseIntOption("budget", parsed.Required("budget"), 1, kMaxFalsifyBudget);
  }
  if (parsed.has("starts")) {
    options.generator_starts =
        ParseIntOption("starts", parsed.Required("starts"), 0, options.budget);
  }
  if (parsed.has("seed")) {
    options.seed = ParseSeedOption("seed", parsed.Required("seed"));
  }
  std::string out_path;
  std::filesystem::path out_file;
  if (parsed.has("out")) {
    // Checked before the search, which may take a while.
    out_path = parsed.Required("out");
    std::vector<std::filesystem::path> inputs;
    AddInputFiles(scenario_params, inputs);
    AddInputFiles(estimator_params, inputs);
    out_file = CheckOutputFile(out_path, "--out", inputs);
  }

  const std::unique_ptr<Scenario> scenario =
      MakeScenario(scenario_name, scenario_params, "--scenario");
  // The result folder is locked and checked before the search; a stopped search commits nothing.
  std::unique_ptr<ResultFolder> results;
  if (parsed.has("results")) {
    std::vector<std::filesystem::path> inputs;
    AddInputFiles(scenario_params, inputs);
    AddInputFiles(estimator_params, inputs);
    if (!out_file.empty()) inputs.push_back(out_file);
    results = std::make_unique<ResultFolder>(parsed.Required("results"), FalsifyResultEntries(),
                                             inputs, "--results");
  }
  const std::string started_at = UtcTimestamp();
  // The best point so far, for a search stopped by SIGINT or SIGTERM.
  std::int64_t evaluations = 0;
  double best_value = -std::numeric_limits<double>::infinity();
  Vec best_point;
  const std::unique_ptr<ProgressReporter> progress =
      MakeProgress(parsed, "falsify", "evaluations", options.budget);
  options.on_evaluation = [&](const VecRef& z, double value) {
    ++evaluations;
    if (value > best_value) {  // NaN (no information) never counts
      best_value = value;
      best_point = z;
    }
    progress->Update(evaluations);
    if (StopRequested()) throw Interrupted();
  };
  FalsificationResult r;
  try {
    r = Falsify(*scenario, BuiltinRegistry(), estimator_name, estimator_params, options);
  } catch (const Interrupted&) {
    progress->Finish();
    return ReportInterruptedSearch(*scenario, options.horizon, evaluations, best_value, best_point,
                                   out_file);
  }
  progress->Finish();
  if (!out_path.empty()) WriteFileAtomically(out_file, DataFileText(r.trajectory));
  if (results) {
    WriteFalsifyResults(*results,
                        {.command = args,
                         .scenario = scenario_name,
                         .scenario_params = scenario_params,
                         .estimator = estimator_name,
                         .estimator_params = estimator_params,
                         .options = options,
                         .started_at = started_at},
                        r);
  }

  std::cout << fmt::format(
      "falsify {} on {}: horizon {}, budget {}, seed {}, {} decision variables\n", estimator_name,
      scenario_name, options.horizon, options.budget, options.seed, r.dim);
  std::string generators = "none";
  if (r.generator_value > -std::numeric_limits<double>::infinity()) {
    generators = fmt::format("{:.12g}", r.generator_value);
  }
  std::cout << fmt::format(
      "largest normalised distance {:.12g} at step {} after {} evaluations in {:.3g} s "
      "(boundary and vertex generators alone: {})\n",
      r.value, r.step, r.evaluations, r.seconds, generators);
  if (r.nan_evaluations > 0) {
    std::cout << fmt::format(
        "{} of the {} trajectories overflowed (not finite): no information there\n",
        r.nan_evaluations, r.evaluations);
  }
  if (r.guarantee == Guarantee::kGuaranteed) {
    if (r.guarantee_broken) {
      std::cout << fmt::format(
          "guarantee: guaranteed; BROKEN: the true state is outside the set at step {} (distance "
          "{:.12g} > 1 + {:g})\n",
          r.step, r.value, kContainmentTol);
    } else {
      std::cout << fmt::format(
          "guarantee: guaranteed; no counterexample found (nothing above 1 + {:g}; evidence, not "
          "a proof)\n",
          kContainmentTol);
    }
  } else {
    std::cout << fmt::format(
        "guarantee: confidence {:g}; a confidence set may miss, so this is no counterexample{}\n",
        r.level, r.value > 1 + kContainmentTol ? " (the truth falls outside the set)" : "");
  }
  if (!out_path.empty()) {
    std::cout << fmt::format("wrote {}; replay: {}\n", out_path,
                             ReplayCommand({.scenario = scenario_name,
                                            .scenario_params = scenario_params,
                                            .data = out_path,
                                            .estimator = estimator_name,
                                            .estimator_params = estimator_params,
                                            .plugins = LoadedPluginPaths()}));
  }
  if (results) {
    std::cout << fmt::format(
        "wrote {} and {}\n",
        (std::filesystem::path(parsed.Required("results")) / "results.sqlite").string(),
        (std::filesystem::path(parsed.Required("results")) / "counterexample.csv").string());
  }
  return r.guarantee_broken ? kExitGuaranteeBroken : kExitOk;
}

}  // namespace bb::cli
