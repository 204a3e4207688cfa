// beliefbench sparse [--side N] [--measured F] [--scenario-param name=value ...]
//                    [--estimators a,b] [--estimator-param estimator:name=value ...]
//                    [--trials T] [--steps T] [--seed K] [--noise N] [--out results.json]
#include <fmt/format.h>

#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "args.h"
#include "bb/core/error.h"
#include "bb/core/number_text.h"
#include "bb/core/quote.h"
#include "bb/envs/sparse_grid.h"
#include "bb/reports/atomic_file.h"
#include "bb/reports/output_path.h"
#include "bb/reports/text_table.h"
#include "bb/sparse/sparse_track.h"
#include "bb/suites/version.h"
#include "commands.h"
#include "exit_codes.h"
#include "param_option.h"

namespace bb::cli {
namespace {

constexpr const char* kHelp =
    R"(usage: beliefbench sparse [--side N] [--measured F] [--scenario-param name=value ...]
                          [--estimators a,b] [--estimator-param estimator:name=value ...]
                          [--trials T] [--steps T] [--seed K] [--noise N] [--out results.json]

Runs the sparse (high-dimensional) track: the sparse-grid heat-diffusion scenario with n = side^2
states (up to 10 000) and estimators that never form an n x n matrix (sm-box: guaranteed
boxes; kf-sparse: a fixed-lag information smoother on CHOLMOD, a confidence set). Every estimator
runs on the same trajectories; the truth is checked against the updated belief at every step.
Prints one row per estimator: n, nnz(A), steps checked, misses (normalised distance above 1),
the largest normalised distance, the mean size (trace of the set's shape; for a box, of its
minimum-trace ellipsoid) and the wall time of a step (update and predict).

options:
  --side N             grid side, 2 to 100 (default 32; n = side^2)
  --measured F         fraction of the nodes with a sensor, in (0, 1] (default 0.25)
  --scenario-param name=value
                       another sparse-grid parameter (repeatable; `beliefbench list` shows
                       them): alpha, placement, seed, process_scale, obs_scale, ...
  --estimators a,b     comma-separated: sm-box, kf-sparse (default: both)
  --estimator-param estimator:name=value
                       an estimator parameter (repeatable), e.g. kf-sparse:window=4
  --trials T           trials, 1 to 100000 (default 3)
  --steps T            steps per trial, 1 to 1000000 (default 50)
  --seed K             seed of the noise, 0 to 9007199254740991 (2^53 - 1; default 1)
  --noise N            uniform, boundary or vertex (default uniform)
  --out F.json         also write the results as JSON (atomically)
  -h, --help           show this help

Exit status: 0 ok, 2 bad input (one error line, nothing written), 1 internal error.
)";

constexpr int kDefaultSide = 32;
constexpr int kDefaultTrials = 3;
constexpr int kDefaultSteps = 50;

std::vector<std::string> SplitNames(const std::string& text) {
  std::vector<std::string> names;
  std::stringstream in(text);
  for (std::string name; std::getline(in, name, ',');) {
    if (name.empty()) {
      throw InputError("--estimators", fmt::format("empty name in {}", QuoteExcerpt(text)));
    }
    if (std::find(names.begin(), names.end(), name) != names.end()) {
      throw InputError("--estimators", fmt::format("{} given twice", QuoteExcerpt(name)));
    }
    names.push_back(name);
  }
  if (names.empty()) throw InputError("--estimators", "no estimator named");
  return names;
}

// "estimator:name=value" values of --estimator-param, by estimator.
std::map<std::string, RawParams, std::less<>> EstimatorParams(
    const ParsedArgs& parsed, const std::vector<std::string>& estimators) {
  std::map<std::string, RawParams, std::less<>> out;
  if (!parsed.has("estimator-param")) return out;
  for (const std::string& value : parsed.values.at("estimator-param")) {
    const auto colon = value.find(':');
    const auto equals = value.find('=');
    if (colon == std::string::npos || colon == 0 || equals == std::string::npos ||
        equals < colon + 2) {
      throw InputError("--estimator-param",
                       fmt::format("{} is not estimator:name=value", QuoteExcerpt(value)));
    }
    const std::string estimator = value.substr(0, colon);
    if (std::find(estimators.begin(), estimators.end(), estimator) == estimators.end()) {
      throw InputError("--estimator-param",
                       fmt::format("{} is not one of --estimators ({})", QuoteExcerpt(estimator),
                                   fmt::join(estimators, ", ")));
    }
    const std::string name = value.substr(colon + 1, equals - colon - 1);
    if (!out[estimator].emplace(name, value.substr(equals + 1)).second) {
      throw InputError("--estimator-param",
                       fmt::format("{}:{} given twice", estimator, QuoteExcerpt(name)));
    }
  }
  return out;
}

std::string Number(double value) { return FormatShort(value); }

nlohmann::json ResultsJson(const ParamValues& scenario, const SparseTrackOptions& options,
                           const std::vector<SparseTrackResult>& results) {
  nlohmann::json j;
  j["command"] = "sparse";
  j["version"] = Version();
  j["commit"] = GitCommit();
  nlohmann::json params;
  for (const auto& [key, value] : scenario.values()) params[key] = value;
  j["scenario"] = {{"name", "sparse-grid"}, {"params", params}};
  j["noise"] = ToString(options.noise);
  j["trials"] = options.trials;
  j["steps"] = options.steps;
  j["seed"] = options.seed;
  nlohmann::json rows = nlohmann::json::array();
  for (const SparseTrackResult& r : results) {
    nlohmann::json row;
    row["estimator"] = r.estimator;
    row["guarantee"] = std::string(ToString(r.guarantee));
    row["level"] = r.level;
    row["params"] = nlohmann::json::object();
    if (const auto found = options.params.find(r.estimator); found != options.params.end()) {
      for (const auto& [key, value] : found->second) row["params"][key] = value;
    }
    row["n"] = r.state_dim;
    row["nnz_a"] = r.nnz_a;
    row["steps"] = r.steps;
    row["misses"] = r.misses;
    row["max_distance"] = r.max_distance;  // NaN is written as null
    row["mean_size"] = r.mean_size;
    row["ns_per_step"] = r.ns_per_step;
    row["inconsistent"] = r.inconsistent;
    row["solver_failed"] = r.solver_failed;
    rows.push_back(row);
  }
  j["results"] = rows;
  return j;
}

}  // namespace

int SparseCommand(const std::vector<std::string>& args) {
  const ParsedArgs parsed = ParseArgs(args,
                                      {{"side"},
                                       {"measured"},
                                       {"scenario-param", /*repeatable=*/true},
                                       {"estimators"},
                                       {"estimator-param", /*repeatable=*/true},
                                       {"trials"},
                                       {"steps"},
                                       {"seed"},
                                       {"noise"},
                                       {"out"}},
                                      "sparse");
  if (parsed.help) {
    std::cout << kHelp;
    return kExitOk;
  }
  if (!parsed.positional.empty()) {
    throw InputError("sparse",
                     fmt::format("unexpected argument {}", QuoteExcerpt(parsed.positional[0])));
  }
  RawParams scenario_raw = ParseParamOption(parsed, "scenario-param");
  for (const char* key : {"side", "measured"}) {
    if (scenario_raw.contains(key)) {
      throw InputError("--scenario-param",
                       fmt::format("{} has its own option: use --{}", key, key));
    }
  }
  const int side = parsed.has("side")
                       ? ParseIntOption("side", parsed.Required("side"), 2, kSparseGridMaxSide)
                       : kDefaultSide;
  scenario_raw["side"] = std::to_string(side);
  if (parsed.has("measured")) {
    const double measured = ParseDouble(parsed.Required("measured"), "--measured");
    if (!(measured > 0 && measured <= 1)) {
      throw InputError("--measured", fmt::format("{} is not in (0, 1]",
                                                 QuoteExcerpt(parsed.Required("measured"))));
    }
    scenario_raw["measured"] = parsed.Required("measured");
  }
  SparseTrackOptions options;
  options.trials = parsed.has("trials")
                       ? ParseIntOption("trials", parsed.Required("trials"), 1, 100000)
                       : kDefaultTrials;
  options.steps = parsed.has("steps")
                      ? ParseIntOption("steps", parsed.Required("steps"), 1, 1000000)
                      : kDefaultSteps;
  options.seed = parsed.has("seed") ? ParseSeedOption("seed", parsed.Required("seed")) : 1;
  if (parsed.has("noise")) options.noise = ParseBoxNoise(parsed.Required("noise"), "--noise");
  const std::vector<std::string> estimators = parsed.has("estimators")
                                                  ? SplitNames(parsed.Required("estimators"))
                                                  : std::vector<std::string>{"sm-box", "kf-sparse"};
  const SparseRegistry& registry = BuiltinSparseRegistry();
  for (const std::string& name : estimators) {
    InputErrorAt("--estimators", [&] { return registry.Info(name).name; });
  }
  options.params = EstimatorParams(parsed, estimators);
  std::filesystem::path out;
  if (parsed.has("out")) out = CheckOutputFile(parsed.Required("out"), "--out", {});

  // The scenario is checked here; the estimators' parameters (and kf-sparse's need of nonzero
  // half-widths) when the run creates every estimator, before any step.
  const ParamValues scenario_values =
      ParamValues::Parse(SparseGridParams(), scenario_raw, "sparse-grid");
  const SparseGrid grid = MakeSparseGrid(scenario_values, "sparse-grid");

  const std::vector<SparseTrackResult> results = RunSparseTrack(
      grid.model, [&](int t, Eigen::Ref<Vec> u) { grid.InputInto(t, u); }, estimators, registry,
      options);

  std::cout << fmt::format(
      "sparse: sparse-grid side {} (n = {}, p = {}), noise {}, {} trials x {} "
      "steps, seed {}\n",
      side, grid.model.state_dim(), grid.model.obs_dim(), ToString(options.noise), options.trials,
      options.steps, options.seed);
  std::vector<std::vector<std::string>> rows;
  rows.reserve(results.size());
  for (const SparseTrackResult& r : results) {
    rows.push_back({r.estimator, std::to_string(r.state_dim), std::to_string(r.nnz_a),
                    std::to_string(r.steps), std::to_string(r.misses), Number(r.max_distance),
                    Number(r.mean_size), Number(r.ns_per_step)});
  }
  std::cout << FormatTextTable({{"estimator", Align::kLeft},
                                {"n", Align::kRight},
                                {"nnz(A)", Align::kRight},
                                {"steps", Align::kRight},
                                {"misses", Align::kRight},
                                {"max dist", Align::kRight},
                                {"mean size", Align::kRight},
                                {"ns/step", Align::kRight}},
                               rows, 1);
  if (!out.empty()) {
    WriteFileAtomically(out, ResultsJson(scenario_values, options, results).dump(2) + "\n");
    std::cout << "wrote " << out.string() << '\n';
  }
  return kExitOk;
}

}  // namespace bb::cli
