// beliefbench simulate --task T [--task-param k=v ...] [--noise G] [--noise-param k=v ...]
//                      --estimator E [--param k=v ...] --policy P [--policy-param k=v ...]
//                      [--shield] [--shield-param k=v ...] --episodes N --seed S [--threads N]
//                      --out traj.csv
#include <fmt/format.h>

#include <filesystem>
#include <iostream>
#include <thread>

#include "args.h"
#include "bb/core/error.h"
#include "bb/core/quote.h"
#include "bb/envs/noise.h"
#include "bb/estimators/registry.h"
#include "bb/policies/registry.h"
#include "bb/policies/shield.h"
#include "bb/reports/atomic_file.h"
#include "bb/reports/number_format.h"
#include "bb/reports/output_path.h"
#include "bb/suites/closed_loop_episodes.h"
#include "bb/suites/closed_loop_setup.h"
#include "bb/suites/interrupted.h"
#include "bb/suites/suite_file.h"
#include "closed_loop_options.h"
#include "closed_loop_text.h"
#include "commands.h"
#include "exit_codes.h"
#include "input_files.h"
#include "param_option.h"
#include "progress_option.h"
#include "signals.h"
#include "trajectory_csv.h"

namespace bb::cli {
namespace {

constexpr const char* kHelp =
    R"(usage: beliefbench simulate --task T [--task-param name=value ...]
                            [--noise G] [--noise-param name=value ...]
                            --estimator E [--param name=value ...]
                            --policy P [--policy-param name=value ...]
                            [--shield] [--shield-param name=value ...]
                            --episodes N --seed S [--threads N] --out traj.csv [--quiet]

Runs closed-loop episodes: the policy acts on the task from the estimator's belief, which is
checked against the true state at every step. Writes every step of every episode to the
trajectory CSV and prints the return, the safety cost, the containment of the belief along the
loop, the shield's work and the time per step (docs/closed-loop.md).

options:
  --task T                      a closed-loop task from `beliefbench list`
  --task-param name=value       a task parameter (repeatable): horizon, flicker, relative, ...
  --noise G                     generator of the process and the observation noise (default
                                uniform)
  --noise-param name=value      a parameter of that generator (repeatable)
  --estimator E                 an estimator from `beliefbench list`, or `none`: the policy reads
                                the raw observation
  --param name=value            an estimator parameter (repeatable)
  --policy P                    a policy from `beliefbench list`: random, greedy, oracle, or
                                file with --policy-param path=policy.json (beliefbench train)
  --policy-param name=value     a policy parameter (repeatable)
  --shield                      wrap the policy in the safety shield (needs an estimator)
  --shield-param name=value     a shield parameter (repeatable)
  --episodes N                  episodes 0 .. N-1, 1 to 1000000
  --seed S                      0 to 9007199254740991 (2^53 - 1); with the task, the episode and
                                the parts it fixes every draw
  --threads N                   worker threads, 1 to 1024 (default: one per hardware thread, at
                                most one per episode); the file and the figures do not depend on it
  --out traj.csv                one row per step: episode,t,x..,y..,a..,u..,c..,P..,trace,
                                contained,distance,reward,cost,shielded (docs/file-formats.md);
                                a symbolic link is written through
  --quiet                       no progress line on stderr
  -h, --help                    show this help

SIGINT (Ctrl-C) or SIGTERM stops the episodes: nothing is written (exit status 130 or 143).

Exit status: 0 ran; 2 bad input (one error line, nothing written); 1 internal error.
)";

constexpr int kMaxEpisodes = 1000000;

// What the command line names, checked and built before anything is written.
struct Setup {
  TaskEntry task;
  EstimatorEntry estimator;
  PolicyEntry policy;
  int episodes = 1;
  std::uint64_t seed = 0;
  int threads = 1;
};

Setup ParseSetup(const ParsedArgs& parsed) {
  Setup s;
  s.task = TaskEntryFromOptions(parsed);
  s.estimator = EstimatorEntryFromOptions(parsed);
  s.policy.name = s.policy.type = parsed.Required("policy");
  s.policy.params = ParseParamOption(parsed, "policy-param");
  s.policy.shield = parsed.has("shield");
  s.policy.shield_params = ParseParamOption(parsed, "shield-param");
  s.policy.where = "--policy";
  if (s.policy.shield) s.policy.name += "+shield";
  if (!s.policy.shield && parsed.has("shield-param")) {
    throw InputError("--shield-param", "needs --shield");
  }
  if (s.policy.shield && s.estimator.type == kNoEstimator) {
    throw InputError("--shield",
                     "the shield predicts from the estimator's belief set, and "
                     "--estimator none has none");
  }
  s.episodes = ParseIntOption("episodes", parsed.Required("episodes"), 1, kMaxEpisodes);
  s.seed = ParseSeedOption("seed", parsed.Required("seed"));
  const int hardware = static_cast<int>(std::thread::hardware_concurrency());
  s.threads = parsed.has("threads")
                  ? ParseIntOption("threads", parsed.Required("threads"), 1, kMaxThreads)
                  : hardware;
  s.threads = ClosedLoopThreads(s.threads, s.episodes);
  return s;
}

// The noise generator and the parameters of the estimator, the policy and the shield, checked
// against their declared specs before the parts are built, so that a message names the option as
// the other commands do ("--noise uniform: ...", "--estimator kf: confidence: ...", "--shield:
// grid: ..."); the entries would name them as suite keys (".noise", ".shield") and add the task.
// Unknown estimator and policy names are left to MakeClosedLoopParts, which reports them at the
// option.
void CheckParameters(const Setup& setup) {
  MakeNoiseGenerator(setup.task.noise, setup.task.noise_params, "--noise");
  const EstimatorEntry& estimator = setup.estimator;
  if (estimator.type != kNoEstimator && BuiltinRegistry().Contains(estimator.type)) {
    ParamValues::Parse(BuiltinRegistry().Info(estimator.type).params, estimator.params,
                       "--estimator " + estimator.type);
  }
  const PolicyEntry& policy = setup.policy;
  if (BuiltinPolicyRegistry().Contains(policy.type)) {
    ParamValues::Parse(BuiltinPolicyRegistry().Info(policy.type).params, policy.params,
                       "--policy " + policy.type);
  }
  if (policy.shield) ParamValues::Parse(ShieldParams(), policy.shield_params, "--shield");
}

std::string Summary(const Setup& setup, const ClosedLoopCellSummary& s, const ClosedLoopRun& run,
                    int horizon, const std::string& out_path) {
  std::string text = fmt::format(
      "simulate: task {} (noise {}), estimator {}, policy {}, seed {}\n"
      "episodes {} x {} steps = {} steps\n",
      setup.task.type, setup.task.noise, setup.estimator.type, setup.policy.name, setup.seed,
      s.episodes, horizon, s.steps);
  text += ClosedLoopOutcomeText(s, setup.policy.shield);
  text += fmt::format(
      "time per step: environment {}, estimator {}, policy {} ({:.2f} s on {} thread{})\n",
      FormatDuration(s.environment_ns), FormatDuration(s.estimator_ns), FormatDuration(s.policy_ns),
      run.wall_seconds, run.threads, run.threads == 1 ? "" : "s");
  text += fmt::format("wrote {}\n", out_path);
  return text;
}

}  // namespace

int SimulateCommand(const std::vector<std::string>& args) {
  std::vector<OptionSpec> specs = TaskAndEstimatorOptions();
  specs.insert(specs.end(), {{"policy"},
                             {"policy-param", /*repeatable=*/true},
                             {"shield", /*repeatable=*/false, /*flag=*/true},
                             {"shield-param", /*repeatable=*/true},
                             {"episodes"},
                             {"seed"},
                             {"threads"},
                             {"out"},
                             kQuietOption});
  const ParsedArgs parsed = ParseArgs(args, specs, "simulate");
  if (parsed.help) {
    std::cout << kHelp;
    return kExitOk;
  }
  if (!parsed.positional.empty()) {
    throw InputError("simulate",
                     fmt::format("unexpected argument {}", QuoteExcerpt(parsed.positional[0])));
  }
  const Setup setup = ParseSetup(parsed);
  const std::string& out_path = parsed.Required("out");
  std::vector<std::filesystem::path> inputs;
  for (const RawParams* params :
       {&setup.task.params, &setup.task.noise_params, &setup.estimator.params, &setup.policy.params,
        &setup.policy.shield_params}) {
    AddInputFiles(*params, inputs);
  }
  const std::filesystem::path out_file = CheckOutputFile(out_path, "--out", inputs);

  CheckParameters(setup);
  const std::unique_ptr<Task> task = MakeTaskFromEntry(setup.task);
  // Built once here so that a combination that does not fit is refused before the file is
  // opened; the workers build their own.
  const ClosedLoopParts check = MakeClosedLoopParts(*task, setup.estimator, setup.policy);
  const bool has_estimator = check.estimator != nullptr;
  CellLabels labels;
  labels.scenario = task->name();
  labels.noise = setup.task.noise;
  labels.estimator = setup.estimator.name;
  if (has_estimator) {
    labels.guarantee = BuiltinRegistry().Info(setup.estimator.type).guarantee;
    labels.level =
        labels.guarantee == Guarantee::kGuaranteed ? 1.0 : check.estimator->belief().level;
  }

  const TrajectoryLayout layout = LayoutOf(*task);
  int written = 0;  // episodes in the temporary file so far
  ClosedLoopRun run;
  try {
    AtomicFileWriter writer(out_file);
    writer.Append(TrajectoryHeader(layout));
    const std::unique_ptr<ProgressReporter> progress =
        MakeProgress(parsed, "simulate", "episodes", setup.episodes);
    ClosedLoopRunOptions options;
    options.seed = setup.seed;
    options.episodes = setup.episodes;
    options.threads = setup.threads;
    options.on_progress = [&](std::int64_t done, std::int64_t) { progress->Update(done); };
    options.stop_requested = StopRequested;
    run = RunClosedLoopEpisodes(
        *task, setup.estimator, setup.policy, options,
        [&](int episode, const ClosedLoopStep& step, std::string& text) {
          AppendTrajectoryRow(layout, episode, step, text);
        },
        [&](int, const std::string& text) {
          writer.Append(text);
          ++written;
        });
    progress->Finish();
    // A stop that arrives after the last episode still leaves nothing written, as in `run`.
    if (StopRequested()) throw Interrupted();
    writer.Commit();
  } catch (const Interrupted&) {
    // The writer removed its temporary and the progress line was cleared while this unwound.
    std::cerr << fmt::format(
        "beliefbench: interrupted by {} with {} of {} episodes done; nothing written\n",
        SignalName(StopSignal()), written, setup.episodes);
    return ExitStatusForSignal(StopSignal());
  }

  const ClosedLoopCellSummary summary = run.stats.Finish(labels, setup.policy.name, has_estimator);
  std::cout << Summary(setup, summary, run, task->horizon(), out_path);
  return kExitOk;
}

}  // namespace bb::cli
