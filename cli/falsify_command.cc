// beliefbench falsify --scenario S [--scenario-param k=v ...] --estimator NAME [--param k=v ...]
//                     [--horizon T] [--budget N] [--starts N] [--seed K] [--out F.csv]
#include <fmt/format.h>

#include <filesystem>
#include <iostream>
#include <limits>

#include "args.h"
#include "bb/core/ellipsoid.h"
#include "bb/core/error.h"
#include "bb/core/quote.h"
#include "bb/envs/scenario.h"
#include "bb/estimators/registry.h"
#include "bb/reports/atomic_file.h"
#include "bb/suites/data_file_text.h"
#include "bb/suites/falsification.h"
#include "commands.h"
#include "exit_codes.h"
#include "param_option.h"

namespace bb::cli {
namespace {

constexpr const char* kHelp =
    R"(usage: beliefbench falsify --scenario S [--scenario-param name=value ...] --estimator NAME
                           [--param name=value ...] [--horizon T] [--budget N]
                           [--starts N] [--seed K] [--out counterexample.csv]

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
                                --data F.csv --estimator NAME --out out.csv` replays it
  -h, --help                    show this help

A guaranteed estimator whose set misses the truth by more than the containment tolerance
(distance > 1 + 1e-9) has a counterexample: its guarantee is broken. Finding none is evidence, not
a proof. A confidence set may miss by design; for it the distance says how far.

Exit status: 0 no counterexample found (or the estimator declares no guarantee); 3 the guarantee is
broken (the counterexample is written to --out if given); 2 bad input (one error line, nothing
written); 1 internal error.
)";

// " --flag k=v" for every parameter, for the replay command line.
std::string ParamFlags(const std::string& flag, const RawParams& params) {
  std::string out;
  for (const auto& [name, value] : params) out += fmt::format(" {} {}={}", flag, name, value);
  return out;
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
                                       {"out"}},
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
  if (parsed.has("out")) {
    out_path = parsed.Required("out");
    // Checked before the search, which may take a while: the file goes into an existing folder.
    const std::filesystem::path parent = std::filesystem::path(out_path).parent_path();
    std::error_code ec;
    if (out_path.empty() || std::filesystem::is_directory(out_path, ec) ||
        (!parent.empty() && !std::filesystem::is_directory(parent, ec))) {
      throw InputError("--out " + out_path, "is not a file path in an existing folder");
    }
  }

  const std::unique_ptr<Scenario> scenario =
      MakeScenario(scenario_name, scenario_params, "--scenario");
  const FalsificationResult r =
      Falsify(*scenario, BuiltinRegistry(), estimator_name, estimator_params, options);
  if (!out_path.empty()) WriteFileAtomically(out_path, DataFileText(r.trajectory));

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
    std::cout << fmt::format(
        "wrote {}; replay: beliefbench estimate --scenario {}{} --data {} --estimator {}{} --out "
        "out.csv\n",
        out_path, scenario_name, ParamFlags("--scenario-param", scenario_params), out_path,
        estimator_name, ParamFlags("--param", estimator_params));
  }
  return r.guarantee_broken ? kExitGuaranteeBroken : kExitOk;
}

}  // namespace bb::cli
