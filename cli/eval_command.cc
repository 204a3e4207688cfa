// beliefbench eval --policy policy.json|random|greedy|oracle [--policy-param k=v ...]
//                  [--task T] [--task-param k=v ...] [--noise G] [--noise-param k=v ...]
//                  [--estimator E] [--param k=v ...] [--shield] [--shield-param k=v ...]
//                  --episodes N --seed S [--stochastic] [--threads N] [--json]
#include <fmt/format.h>

#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <thread>

#include "args.h"
#include "bb/core/error.h"
#include "bb/core/quote.h"
#include "bb/estimators/registry.h"
#include "bb/policies/policy_file.h"
#include "bb/policies/registry.h"
#include "bb/suites/closed_loop_episodes.h"
#include "bb/suites/closed_loop_setup.h"
#include "bb/suites/interrupted.h"
#include "bb/suites/suite_file.h"
#include "closed_loop_options.h"
#include "closed_loop_text.h"
#include "commands.h"
#include "exit_codes.h"
#include "param_option.h"
#include "progress_option.h"
#include "signals.h"

namespace bb::cli {
namespace {

constexpr const char* kHelp =
    R"(usage: beliefbench eval --policy policy.json|random|greedy|oracle [--policy-param name=value ...]
                        [--task T] [--task-param name=value ...]
                        [--noise G] [--noise-param name=value ...]
                        [--estimator E] [--param name=value ...]
                        [--shield] [--shield-param name=value ...]
                        --episodes N --seed S [--stochastic] [--threads N] [--json] [--quiet]

Evaluates a policy on closed-loop episodes 0 .. N-1 of stream S: the return's mean, standard
deviation and 95 % interval, the safety cost, the violation episodes and the containment of the
belief along the loop. A trained policy (a policy file from `beliefbench train`) runs on the task,
noise and estimator it was trained with unless the options override them (--task-param values
replace the file's one by one); a scripted policy needs --task and --estimator. The same seed
gives the same episodes to every policy, so two evaluations compare on common random numbers.

options:
  --policy P                 a policy file, or a scripted policy: random, greedy, oracle
  --policy-param name=value  a scripted policy's parameter (repeatable)
  --task T                   the task (default: the policy file's)
  --task-param name=value    a task parameter over the file's (repeatable)
  --noise G                  the noise generator (default: the file's, else uniform)
  --noise-param name=value   a parameter of that generator (repeatable; with --noise, replaces
                             the file's)
  --estimator E              the estimator (default: the file's), or `none`
  --param name=value         an estimator parameter (repeatable; with --estimator, replaces the
                             file's)
  --shield                   wrap the policy in the safety shield
  --shield-param name=value  a shield parameter (repeatable)
  --episodes N               1 to 1000000
  --seed S                   0 to 9007199254740991
  --stochastic               sample the trained policy's Gaussian (default: its mean action)
  --threads N                worker threads (the figures do not depend on it)
  --json                     print one JSON object instead of the text summary
  --quiet                    no progress line on stderr
  -h, --help                 show this help

Exit status: 0 evaluated; 2 bad input (one error line); 130, 143 stopped by a signal.
)";

constexpr int kMaxEpisodes = 1000000;

struct Setup {
  TaskEntry task;
  EstimatorEntry estimator;
  PolicyEntry policy;
  int episodes = 1;
  std::uint64_t seed = 0;
  int threads = 1;
  bool learned = false;
};

// Fills the task and estimator from the policy file where the options leave them open.
void ApplyPolicyFile(const PolicyFile& file, const ParsedArgs& parsed, Setup& s) {
  s.task.type = parsed.has("task") ? parsed.Required("task") : file.task;
  s.task.params = s.task.type == file.task ? file.task_params : RawParams{};
  for (const auto& [key, value] : ParseParamOption(parsed, "task-param")) {
    s.task.params[key] = value;
  }
  if (parsed.has("noise")) {
    s.task.noise = parsed.Required("noise");
    s.task.noise_params = ParseParamOption(parsed, "noise-param");
  } else {
    s.task.noise = file.noise;
    s.task.noise_params = file.noise_params;
    for (const auto& [key, value] : ParseParamOption(parsed, "noise-param")) {
      s.task.noise_params[key] = value;
    }
  }
  if (parsed.has("estimator")) {
    s.estimator.type = parsed.Required("estimator");
    s.estimator.params = ParseParamOption(parsed, "param");
  } else {
    s.estimator.type = file.estimator;
    s.estimator.params = file.estimator_params;
    for (const auto& [key, value] : ParseParamOption(parsed, "param")) {
      s.estimator.params[key] = value;
    }
  }
}

Setup ParseSetup(const ParsedArgs& parsed) {
  Setup s;
  const std::string& policy = parsed.Required("policy");
  const PolicyRegistry& policies = BuiltinPolicyRegistry();
  s.learned = !(policies.Contains(policy) && policy != "file");
  if (s.learned) {
    if (parsed.has("policy-param")) {
      throw InputError("--policy-param", "a policy file takes no parameters (see --stochastic)");
    }
    const PolicyFile file = ReadPolicyFile(policy);
    ApplyPolicyFile(file, parsed, s);
    s.policy.type = "file";
    s.policy.params = {{"path", policy},
                       {"stochastic", parsed.has("stochastic") ? "true" : "false"}};
    s.policy.name = std::filesystem::path(policy).stem().string();
  } else {
    if (parsed.has("stochastic")) throw InputError("--stochastic", "only for a policy file");
    s.task = TaskEntryFromOptions(parsed);
    s.estimator = EstimatorEntryFromOptions(parsed);
    s.policy.type = s.policy.name = policy;
    s.policy.params = ParseParamOption(parsed, "policy-param");
  }
  s.task.name = s.task.type;
  s.task.where = "--task";
  s.estimator.name = s.estimator.type;
  s.estimator.where = "--estimator";
  s.policy.where = "--policy";
  s.policy.shield = parsed.has("shield");
  s.policy.shield_params = ParseParamOption(parsed, "shield-param");
  if (s.policy.shield) s.policy.name += "+shield";
  if (!s.policy.shield && parsed.has("shield-param")) {
    throw InputError("--shield-param", "needs --shield");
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

nlohmann::json JsonSummary(const Setup& s, const ClosedLoopCellSummary& c) {
  nlohmann::json j;
  j["policy"] = s.policy.name;
  j["task"] = s.task.type;
  j["noise"] = s.task.noise;
  j["estimator"] = s.estimator.type;
  j["seed"] = s.seed;
  j["episodes"] = c.episodes;
  j["steps"] = c.steps;
  j["return_mean"] = c.return_mean;
  j["return_std"] = c.return_std;
  j["return_ci95"] = {c.return_ci_low, c.return_ci_high};
  j["cost_mean"] = c.cost_mean;
  j["violation_episodes"] = c.violation_episodes;
  j["violation_steps"] = c.violation_steps;
  j["shield_interventions"] = c.shield_interventions;
  if (c.has_estimator) {
    j["contained_fraction"] = c.containment.containment_rate;
    j["misses"] = c.containment.misses;
  } else {
    j["contained_fraction"] = nullptr;
    j["misses"] = nullptr;
  }
  return j;
}

std::string TextSummary(const Setup& s, const ClosedLoopCellSummary& c) {
  std::string text = fmt::format(
      "eval: policy {} on task {} (noise {}), estimator {}, seed {}, {} episodes ({} steps)\n",
      s.policy.name, s.task.type, s.task.noise, s.estimator.type, s.seed, c.episodes, c.steps);
  text += ClosedLoopOutcomeText(c, s.policy.shield);
  return text;
}

}  // namespace

int EvalCommand(const std::vector<std::string>& args) {
  std::vector<OptionSpec> specs = TaskAndEstimatorOptions();
  specs.insert(specs.end(), {{"policy"},
                             {"policy-param", /*repeatable=*/true},
                             {"shield", /*repeatable=*/false, /*flag=*/true},
                             {"shield-param", /*repeatable=*/true},
                             {"episodes"},
                             {"seed"},
                             {"stochastic", /*repeatable=*/false, /*flag=*/true},
                             {"threads"},
                             {"json", /*repeatable=*/false, /*flag=*/true},
                             kQuietOption});
  const ParsedArgs parsed = ParseArgs(args, specs, "eval");
  if (parsed.help) {
    std::cout << kHelp;
    return kExitOk;
  }
  if (!parsed.positional.empty()) {
    throw InputError("eval",
                     fmt::format("unexpected argument {}", QuoteExcerpt(parsed.positional[0])));
  }
  const Setup setup = ParseSetup(parsed);
  const std::unique_ptr<Task> task = MakeTaskFromEntry(setup.task);
  const ClosedLoopParts check = MakeClosedLoopParts(*task, setup.estimator, setup.policy);
  CellLabels labels;
  labels.scenario = task->name();
  labels.noise = setup.task.noise;
  labels.estimator = setup.estimator.name;
  if (check.estimator != nullptr) {
    labels.guarantee = BuiltinRegistry().Info(setup.estimator.type).guarantee;
    labels.level =
        labels.guarantee == Guarantee::kGuaranteed ? 1.0 : check.estimator->belief().level;
  }
  ClosedLoopRun run;
  try {
    const std::unique_ptr<ProgressReporter> progress =
        MakeProgress(parsed, "eval", "episodes", setup.episodes);
    ClosedLoopRunOptions options;
    options.seed = setup.seed;
    options.episodes = setup.episodes;
    options.threads = setup.threads;
    options.on_progress = [&](std::int64_t done, std::int64_t) { progress->Update(done); };
    options.stop_requested = StopRequested;
    run = RunClosedLoopEpisodes(*task, setup.estimator, setup.policy, options, nullptr, nullptr);
    progress->Finish();
  } catch (const Interrupted&) {
    std::cerr << fmt::format("beliefbench: eval interrupted by {}\n", SignalName(StopSignal()));
    return ExitStatusForSignal(StopSignal());
  }
  const ClosedLoopCellSummary summary =
      run.stats.Finish(labels, setup.policy.name, check.estimator != nullptr);
  if (parsed.has("json")) {
    std::cout << JsonSummary(setup, summary).dump() << '\n';
  } else {
    std::cout << TextSummary(setup, summary);
  }
  return kExitOk;
}

}  // namespace bb::cli
