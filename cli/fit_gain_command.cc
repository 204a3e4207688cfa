// beliefbench fit-gain --scenario S [--scenario-param k=v ...] [--noise N] [--trials T] [--steps T]
//                      [--eta E] [--seed K] [--evaluations N] --out gain.yaml
#include <fmt/format.h>
#include <unistd.h>

#include <filesystem>
#include <iostream>

#include "args.h"
#include "bb/core/error.h"
#include "bb/core/number_text.h"
#include "bb/core/quote.h"
#include "bb/core/random.h"
#include "bb/envs/noise.h"
#include "bb/envs/scenario.h"
#include "bb/envs/simulate.h"
#include "bb/estimators/set_membership/sbm.h"
#include "bb/estimators/set_membership/sbm_gain.h"
#include "bb/reports/atomic_file.h"
#include "bb/reports/output_path.h"
#include "bb/suites/interrupted.h"
#include "bb/suites/version.h"
#include "commands.h"
#include "exit_codes.h"
#include "input_files.h"
#include "param_option.h"
#include "progress_option.h"
#include "signals.h"

namespace bb::cli {
namespace {

constexpr const char* kHelp =
    R"(usage: beliefbench fit-gain --scenario S [--scenario-param name=value ...]
                            [--noise N] [--trials T] [--steps T] [--eta E] [--seed K]
                            [--evaluations N] --out gain.yaml

Learns one constant gain K (state_dim x obs_dim) for the sbm estimator: simulates T training
trajectories of the scenario, then NLopt (LN_BOBYQA, derivative-free; LN_SBPLX for a 1 x 1 gain)
minimises the mean trace of the sbm set over every step of them, starting from the average of
sbm's per-step optimal gains. Writes the gain file (docs/file-formats.md) atomically. Any gain
keeps sbm's guarantee; learning only makes the sets smaller. Use the file with
  beliefbench estimate ... --estimator sbm --param gain=learned --param gain_file=gain.yaml
  or, in a suite: {type: sbm, params: {gain: learned, gain_file: gain.yaml}}

options:
  --scenario S         a scenario from `beliefbench list`
  --scenario-param name=value
                       a scenario parameter (repeatable)
  --noise N            noise generator of the training data, default parameters (default:
                       uniform)
  --trials T           training trajectories, 1 to 100000 (default 20)
  --steps T            steps per trajectory, 1 to 1000000 (default 100)
  --eta E              eta of the sbm update during training and in the file: `optimal` (the
                       per-step minimum-trace eta, also written 0; default) or a number in
                       [1e-06, 0.999999], as sbm's --param eta
  --seed K             seed of the training data and of NLopt, 0 to 9007199254740991 (2^53 - 1;
                       default 1)
  --evaluations N      NLopt budget in objective evaluations (one sbm run over all trajectories
                       each), 1 to 1000000 (default 400)
  --out F.yaml         the gain file to write (a symbolic link is written through)
  --quiet              no progress on stderr
  -h, --help           show this help

Exit status: 0 ok, 2 bad input (one error line, nothing written), 1 internal error.
)";

constexpr int kDefaultTrials = 20;
constexpr int kDefaultSteps = 100;
constexpr std::uint64_t kDefaultSeed = 1;

double ParseEta(const std::string& text) {
  if (text == "optimal") return kSbmOptimalEta;
  // What sbm's `eta` parameter accepts: 0 (also optimal) or [kSbmMinEta, kSbmMaxEta].
  const double eta = ParseDouble(text, "--eta");
  if (!IsAcceptedSbmEta(eta)) {
    throw InputError("--eta", fmt::format("{} is not `optimal` (also written 0) or a number in "
                                          "[{}, {}]",
                                          QuoteExcerpt(text), kSbmMinEta, kSbmMaxEta));
  }
  return eta;
}

// The canonical values (defaults included) of `raw` for the named catalog entry, for the record.
template <typename Info>
std::map<std::string, std::string> Canonical(const std::vector<Info>& infos,
                                             const std::string& name, const RawParams& raw) {
  std::map<std::string, std::string> out;
  for (const Info& info : infos) {
    if (info.name != name) continue;
    const ParamValues values = ParamValues::Parse(info.params, raw, name);
    for (const auto& [key, value] : values.values()) out.emplace(key, value);
  }
  return out;
}

}  // namespace

int FitGainCommand(const std::vector<std::string>& args) {
  const ParsedArgs parsed = ParseArgs(args,
                                      {{"scenario"},
                                       {"scenario-param", /*repeatable=*/true},
                                       {"noise"},
                                       {"trials"},
                                       {"steps"},
                                       {"eta"},
                                       {"seed"},
                                       {"evaluations"},
                                       {"out"},
                                       kQuietOption},
                                      "fit-gain");
  if (parsed.help) {
    std::cout << kHelp;
    return kExitOk;
  }
  if (!parsed.positional.empty()) {
    throw InputError("fit-gain",
                     fmt::format("unexpected argument {}", QuoteExcerpt(parsed.positional[0])));
  }
  const std::string& scenario_name = parsed.Required("scenario");
  const std::string& out_text = parsed.Required("out");
  const std::string noise_name = parsed.has("noise") ? parsed.Required("noise") : "uniform";
  const int trials = parsed.has("trials")
                         ? ParseIntOption("trials", parsed.Required("trials"), 1, 100000)
                         : kDefaultTrials;
  const int steps = parsed.has("steps")
                        ? ParseIntOption("steps", parsed.Required("steps"), 1, 1000000)
                        : kDefaultSteps;
  GainFitOptions options;
  options.seed =
      parsed.has("seed") ? ParseSeedOption("seed", parsed.Required("seed")) : kDefaultSeed;
  if (parsed.has("eta")) options.eta = ParseEta(parsed.Required("eta"));
  if (parsed.has("evaluations")) {
    options.max_evaluations =
        ParseIntOption("evaluations", parsed.Required("evaluations"), 1, 1000000);
  }
  const RawParams scenario_params = ParseParamOption(parsed, "scenario-param");

  // Everything the user typed is checked before the (long) fit starts.
  const auto scenario = MakeScenario(scenario_name, scenario_params, "--scenario " + scenario_name);
  const auto noise = MakeNoiseGenerator(noise_name, {}, "--noise " + noise_name);
  std::vector<std::filesystem::path> inputs;
  AddInputFiles(scenario_params, inputs);
  const std::filesystem::path out = CheckOutputFile(out_text, "--out", inputs);

  std::vector<Trajectory> training;
  training.reserve(static_cast<std::size_t>(trials));
  const std::uint64_t stream = StableHash("fit-gain/" + scenario_name + "/" + noise_name);
  {
    const std::unique_ptr<ProgressReporter> progress =
        MakeProgress(parsed, "fit-gain: simulating", "trajectories", trials);
    for (int trial = 0; trial < trials; ++trial) {
      if (StopRequested()) throw Interrupted();
      Rng rng = MakeRng(options.seed, {stream, static_cast<std::uint64_t>(trial)});
      training.push_back(Simulate(*scenario, *noise, {.steps = steps}, rng));
      progress->Update(trial + 1);
      // A scenario that diverges (in-range parameters can make it explode) gives no data to learn
      // from: say where, rather than failing inside the estimator.
      const Trajectory& simulated = training.back();
      for (int t = 0; t < steps; ++t) {
        if (!simulated.states.col(t).allFinite() || !simulated.observations.col(t).allFinite()) {
          throw InputError("--scenario " + scenario_name,
                           fmt::format("trial {} overflowed at step {} (the state is not finite): "
                                       "the scenario diverges with these parameters; use fewer "
                                       "--steps or other --scenario-param values",
                                       trial, t));
        }
      }
    }
  }
  GainFitResult fit;
  {
    // NLopt's search offers no hook to poll; nothing is staged yet, so a stop ends it at once.
    const ExitAtOnceOnStop exit_at_once;
    // On a terminal, say what the silence is; a log gets nothing (short fits stay quiet).
    if (!parsed.has("quiet") && ::isatty(STDERR_FILENO) == 1) {
      std::cerr << fmt::format("fit-gain: fitting the gain (at most {} evaluations)...\n",
                               options.max_evaluations);
    }
    fit = FitGain(scenario->model(), training, options);
  }
  if (StopRequested()) throw Interrupted();

  GainFile file;
  file.gain = fit.gain;
  file.eta = fit.eta;
  GainTraining record;
  record.generator = fmt::format("beliefbench {} fit-gain", Version());
  record.scenario = scenario_name;
  record.scenario_params = Canonical(Scenarios(), scenario_name, scenario_params);
  record.noise = noise_name;
  record.noise_params = Canonical(NoiseGenerators(), noise_name, {});
  record.trials = trials;
  record.steps = steps;
  record.seed = options.seed;
  record.algorithm = fit.algorithm;
  record.max_evaluations = options.max_evaluations;
  record.evaluations = fit.evaluations;
  record.initial_objective = fit.initial_objective;
  record.objective = fit.objective;
  record.optimal_objective = fit.optimal_objective;
  file.training = std::move(record);
  WriteFileAtomically(out, FormatGainFile(file));

  const std::string eta_text =
      fit.eta == kSbmOptimalEta ? std::string("optimal") : fmt::format("{}", fit.eta);
  std::cout << fmt::format(
      "fit-gain: {} ({} noise), {} trials x {} steps, eta {}: {} x {} gain, {}, {} evaluations "
      "({})\n"
      "  mean trace: start {:.6g} (averaged per-step optimal gain), learned {:.6g}, per-step "
      "optimal gain {:.6g}\n"
      "wrote {}\n",
      scenario_name, noise_name, trials, steps, eta_text, fit.gain.rows(), fit.gain.cols(),
      fit.algorithm, fit.evaluations, fit.termination, fit.initial_objective, fit.objective,
      fit.optimal_objective, out.string());
  return kExitOk;
}

}  // namespace bb::cli
