// beliefbench train --task T [--task-param k=v ...] [--noise G] [--noise-param k=v ...]
//                   --estimator E [--param k=v ...] --seed K --steps N [--ppo-param k=v ...]
//                   [--eval-every N] [--eval-episodes N] --out policy.json
#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <iostream>

#include "args.h"
#include "bb/core/error.h"
#include "bb/core/number_text.h"
#include "bb/core/quote.h"
#include "bb/policies/policy_file.h"
#include "bb/reports/atomic_file.h"
#include "bb/reports/number_format.h"
#include "bb/reports/output_path.h"
#include "bb/reports/progress.h"
#include "bb/suites/ppo_trainer.h"
#include "closed_loop_options.h"
#include "commands.h"
#include "exit_codes.h"
#include "input_files.h"
#include "param_option.h"
#include "progress_option.h"
#include "signals.h"

namespace bb::cli {
namespace {

constexpr const char* kHelp =
    R"(usage: beliefbench train --task T [--task-param name=value ...]
                         [--noise G] [--noise-param name=value ...]
                         --estimator E [--param name=value ...]
                         --seed K --steps N [--ppo-param name=value ...]
                         [--eval-every N] [--eval-episodes N] --out policy.json [--quiet]

Trains a PPO policy that acts on the estimator's belief (or, with --estimator none, on the raw
observation) and writes it as a policy file, with its learning curve beside it
(policy.curve.csv for policy.json). Defaults follow CleanRL's ppo_continuous_action.py; see
`beliefbench list` for every PPO parameter and docs/ppo.md for the algorithm.

options:
  --task T                   a closed-loop task from `beliefbench list`
  --task-param name=value    a task parameter (repeatable): horizon, flicker, distractors, ...
  --noise G                  generator of the process and observation noise (default uniform)
  --noise-param name=value   a parameter of that generator (repeatable)
  --estimator E              an estimator from `beliefbench list`, or `none`
  --param name=value         an estimator parameter (repeatable)
  --seed K                   0 to 9007199254740991; fixes the weights, the episodes, the actions
                             and the minibatches (the run is deterministic)
  --steps N                  environment steps, rounded down to whole rollouts of
                             num_envs * num_steps
  --ppo-param name=value     a PPO parameter (repeatable): num_envs, num_steps, learning_rate, ...
  --eval-every N             every N steps, evaluate the deterministic policy on episodes of a
                             separate stream (the curve's eval_return column)
  --eval-episodes N          episodes per evaluation (default 10)
  --out policy.json          the policy file (its folder must exist); a symbolic link is written
                             through
  --quiet                    no progress line on stderr
  -h, --help                 show this help

SIGINT (Ctrl-C) or SIGTERM stops after the current update and writes the policy so far, marked
partial, with its curve (exit status 130 or 143).

Exit status: 0 trained; 2 bad input (one error line, nothing written); 1 internal error.
)";

constexpr std::int64_t kMaxSteps = std::int64_t{1} << 40;

// A whole number of steps, by the project's one number parser (bb/core/number_text.h).
std::int64_t ParseSteps(const std::string& option, const std::string& text) {
  return ParseInteger(text, 1, kMaxSteps, "--" + option);
}

// The curve beside the policy: "dir/name.json" -> "dir/name.curve.csv".
std::filesystem::path CurvePath(const std::filesystem::path& policy) {
  std::filesystem::path curve = policy;
  curve.replace_extension(".curve.csv");
  return curve;
}

std::string Field(double value) { return std::isnan(value) ? "" : fmt::format("{}", value); }

std::string CurveCsv(const std::vector<LearningCurveRow>& rows) {
  std::string text =
      "steps,wall_seconds,episodes,mean_return,mean_cost,policy_loss,value_loss,entropy,"
      "approx_kl,clip_fraction,explained_variance,learning_rate,eval_return,eval_cost\n";
  for (const LearningCurveRow& r : rows) {
    text += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", r.steps,
                        Field(r.wall_seconds), r.episodes, Field(r.mean_return), Field(r.mean_cost),
                        Field(r.policy_loss), Field(r.value_loss), Field(r.entropy),
                        Field(r.approx_kl), Field(r.clip_fraction), Field(r.explained_variance),
                        Field(r.learning_rate), Field(r.eval_return), Field(r.eval_cost));
  }
  return text;
}

std::string Summary(const PpoTrainer& trainer, const PolicyFile& file,
                    const std::filesystem::path& out, const std::filesystem::path& curve) {
  const PpoTimeSplit& split = trainer.time_split();
  const double steps = static_cast<double>(std::max<std::int64_t>(trainer.steps_done(), 1));
  const LearningCurveRow* last = trainer.curve().empty() ? nullptr : &trainer.curve().back();
  std::string text = fmt::format(
      "train: task {}, estimator {}, seed {}: {} of {} steps in {} updates, {:.1f} s ({:.0f} "
      "steps/s)\n",
      file.task, file.estimator, file.seed, trainer.steps_done(), trainer.total_steps(),
      trainer.updates_done(), file.wall_seconds,
      file.wall_seconds > 0 ? steps / file.wall_seconds : 0.0);
  if (last != nullptr) {
    text += fmt::format("mean return of the last training episodes {:.6g}, cost {:.6g}\n",
                        last->mean_return, last->mean_cost);
    if (!std::isnan(last->eval_return)) {
      text += fmt::format("last evaluation: return {:.6g}, cost {:.6g}\n", last->eval_return,
                          last->eval_cost);
    }
  }
  text += fmt::format(
      "time per step: environment {}, estimator {}, policy {}, update {}; update {:.2f} "
      "GFLOP/s\n",
      FormatDuration(static_cast<double>(split.environment_ns) / steps),
      FormatDuration(static_cast<double>(split.estimator_ns) / steps),
      FormatDuration(static_cast<double>(split.policy_ns) / steps),
      FormatDuration(static_cast<double>(split.update_ns) / steps),
      split.update_ns > 0 ? split.update_flops / static_cast<double>(split.update_ns) : 0.0);
  text += fmt::format("wrote {}{} and {}\n", out.string(), file.partial ? " (partial)" : "",
                      curve.string());
  return text;
}

}  // namespace

int TrainCommand(const std::vector<std::string>& args) {
  std::vector<OptionSpec> specs = TaskAndEstimatorOptions();
  specs.insert(specs.end(), {{"seed"},
                             {"steps"},
                             {"ppo-param", /*repeatable=*/true},
                             {"eval-every"},
                             {"eval-episodes"},
                             {"out"},
                             kQuietOption});
  const ParsedArgs parsed = ParseArgs(args, specs, "train");
  if (parsed.help) {
    std::cout << kHelp;
    return kExitOk;
  }
  if (!parsed.positional.empty()) {
    throw InputError("train",
                     fmt::format("unexpected argument {}", QuoteExcerpt(parsed.positional[0])));
  }
  PpoTrainingSetup setup;
  setup.task = TaskEntryFromOptions(parsed);
  setup.estimator = EstimatorEntryFromOptions(parsed);
  setup.ppo = ParseParamOption(parsed, "ppo-param");
  setup.ppo_where = "--ppo-param";
  setup.seed = ParseSeedOption("seed", parsed.Required("seed"));
  setup.steps = ParseSteps("steps", parsed.Required("steps"));
  if (parsed.has("eval-every")) {
    setup.eval_every = ParseSteps("eval-every", parsed.Required("eval-every"));
  }
  if (parsed.has("eval-episodes")) {
    setup.eval_episodes =
        ParseIntOption("eval-episodes", parsed.Required("eval-episodes"), 1, 100000);
  }
  std::vector<std::filesystem::path> inputs;
  for (const RawParams* params :
       {&setup.task.params, &setup.task.noise_params, &setup.estimator.params}) {
    AddInputFiles(*params, inputs);
  }
  const std::filesystem::path out = CheckOutputFile(parsed.Required("out"), "--out", inputs);
  const std::filesystem::path curve = CurvePath(out);
  CheckOutputFile(curve.string(), "--out (its curve)", inputs);

  PpoTrainer trainer(setup);
  {
    const std::unique_ptr<ProgressReporter> progress =
        MakeProgress(parsed, "train", "steps", trainer.total_steps());
    while (!trainer.finished() && !StopRequested()) {
      const LearningCurveRow& row = trainer.Iterate();
      progress->Update(row.steps, std::isnan(row.mean_return)
                                      ? std::string()
                                      : fmt::format("mean return {:.4g}", row.mean_return));
    }
    progress->Finish();
  }
  const PolicyFile file = trainer.Snapshot();
  WriteFilesAtomically({{out, PolicyFileText(file)}, {curve, CurveCsv(trainer.curve())}});
  std::cout << Summary(trainer, file, out, curve);
  if (!trainer.finished()) {
    std::cerr << fmt::format(
        "beliefbench: interrupted by {} after {} of {} steps; wrote the "
        "policy so far (partial)\n",
        SignalName(StopSignal()), trainer.steps_done(), trainer.total_steps());
    return ExitStatusForSignal(StopSignal());
  }
  return kExitOk;
}

}  // namespace bb::cli
