// beliefbench: verify belief-state estimators under unknown-but-bounded noise.
#include <fmt/format.h>
#include <yaml-cpp/exceptions.h>

#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "bb/core/error.h"
#include "bb/core/instruction_set.h"
#include "bb/core/quote.h"
#include "bb/suites/interrupted.h"
#include "bb/suites/version.h"
#include "commands.h"
#include "exit_codes.h"
#include "plugin_option.h"
#include "signals.h"

namespace bb::cli {
namespace {

constexpr const char* kUsage = R"(usage: beliefbench <command> [options]
       beliefbench --plugin LIB.so [--plugin LIB2.so ...] <command> [options]
       beliefbench --help | --version

Verifies belief-state estimators under unknown-but-bounded noise: does the set contain the truth,
how large is it, how fast is a step.

commands:
  run       run a suite (scenarios x noise x estimators, or closed loop: tasks x estimators x
            policies) and report containment, set sizes, per-step times, and in closed loop
            return and safety cost: beliefbench run suites/default.yaml
  estimate  run one estimator over logged data: beliefbench estimate --model M.yaml --data D.csv
            --estimator sm-ellipsoid --out F.csv
  list      list the estimators, scenarios, noise generators, closed-loop tasks and policies
            with their parameters
  falsify   search the noise inside its bounds for a counterexample to an estimator's guarantee:
            beliefbench falsify --scenario constant-velocity --estimator sm-ellipsoid
  fit-gain  learn a constant gain for the sbm estimator on a scenario: beliefbench fit-gain
            --scenario constant-velocity --out gain.yaml
  simulate  run closed-loop episodes (a policy acting on a task from an estimator's belief) and
            write every step: beliefbench simulate --task mountain-hike --estimator sm-ellipsoid
            --policy greedy --episodes 10 --seed 1 --out traj.csv
  train     train a PPO policy on an estimator's belief and write it as a policy file:
            beliefbench train --task mountain-hike --estimator sm-ellipsoid --seed 1
            --steps 1000000 --out policy.json
  eval      evaluate a trained (or scripted) policy on closed-loop episodes: beliefbench eval
            --policy policy.json --episodes 100 --seed 7
  sparse    run the high-dimensional track (sparse-grid up to n = 10 000, sm-box and
            kf-sparse): beliefbench sparse --side 100 --estimators sm-box,kf-sparse
            --trials 3 --steps 50 --seed 1
  report    write report.html (charts, one self-contained page) and report.md from the results
            of runs; a second results folder is compared with the first:
            beliefbench report results/default [results/other] [--out DIR]

`beliefbench <command> --help` describes a command's options.

--plugin LIB.so (repeatable, before or after the command name) loads the estimators and policies
of a plugin library before the command runs; every command then sees them like the built-ins
(docs/plugins.md).

exit status:
  0  success (inconsistent data in `estimate` is reported as a warning, not an error)
  1  internal error (a bug: please report it)
  2  bad input or usage: one line on stderr names the file, key, row or option; nothing written
  3  `run` finished and wrote its results, but at least one cell failed; `falsify` found a
     counterexample: a guaranteed estimator's set missed the true state
  130, 143  stopped by SIGINT (Ctrl-C) or SIGTERM: nothing written (`falsify` writes its best point
     so far to --out)
)";

// Messages quote user input through QuoteExcerpt; this keeps the promise of one short line per
// error for any message that does not (a library's own text, an internal error).
std::string OneLine(const std::string& text) { return bb::OneLineMessage(text); }

int Dispatch(const std::vector<std::string>& args, WorkGroup* group) {
  if (args.empty()) {
    throw InputError("",
                     "missing command (run, estimate, list, fit-gain, falsify, simulate, train, "
                     "eval, report or sparse; see beliefbench --help)");
  }
  const std::string& command = args[0];
  const std::vector<std::string> rest(args.begin() + 1, args.end());
  if (command == "--help" || command == "-h" || command == "help") {
    std::cout << kUsage;
    return kExitOk;
  }
  if (command == "--version") {
    std::cout << "beliefbench " << Version() << " (commit " << GitCommit() << ")\n"
              << "instruction set: " << InstructionSet() << '\n';
    return kExitOk;
  }
  if (command == "run") return RunCommand(rest, group);
  if (group != nullptr && group->size() > 1) {
    // Only `run` divides its work; K copies of another command would each do all of it.
    if (!group->is_root()) return kExitBadInput;  // rank 0 says why
    throw InputError("mpirun", fmt::format("only `beliefbench run` spreads over MPI ranks; start "
                                           "`beliefbench {}` without mpirun",
                                           bb::QuoteExcerpt(command)));
  }
  if (command == "estimate") return EstimateCommand(rest);
  if (command == "list") return ListCommand(rest);
  if (command == "falsify") return FalsifyCommand(rest);
  if (command == "fit-gain") return FitGainCommand(rest);
  if (command == "simulate") return SimulateCommand(rest);
  if (command == "train") return TrainCommand(rest);
  if (command == "eval") return EvalCommand(rest);
  if (command == "report") return ReportCommand(rest);
  if (command == "sparse") return SparseCommand(rest);
  if (!command.empty() && command[0] == '-') {
    throw InputError(
        "", fmt::format(
                "unknown option {} (valid: --help, --version, or a command: "
                "run, estimate, list, fit-gain, falsify, simulate, train, eval, report, sparse)",
                bb::QuoteExcerpt(command)));
  }
  throw InputError("", fmt::format("unknown command {} (valid: run, estimate, list, fit-gain, "
                                   "falsify, simulate, train, eval, report, sparse)",
                                   bb::QuoteExcerpt(command)));
}

}  // namespace
}  // namespace bb::cli

int main(int argc, char** argv) {
  namespace cli = bb::cli;
  cli::InstallStopHandlers();
  // Joined before anything else and kept until main returns (MPI is finalised with it).
  std::unique_ptr<bb::WorkGroup> group;
  // Errors of a rank other than 0 say which rank they come from.
  std::string who = "beliefbench";
  try {
    group = bb::JoinLaunchedWorkGroup();
    if (group != nullptr && !group->is_root()) {
      who = fmt::format("beliefbench (rank {})", group->rank());
    }
    // Every rank loads the same plugins, so every rank's registry knows their estimators.
    std::vector<std::string> args(argv + 1, argv + argc);
    cli::LoadPlugins(cli::TakePluginOptions(args));
    return cli::Dispatch(args, group.get());
  } catch (const bb::Interrupted&) {
    // Everything staged was removed while the exception unwound.
    std::cerr << who << ": interrupted by " << cli::SignalName(cli::StopSignal())
              << "; nothing written\n";
    return cli::ExitStatusForSignal(cli::StopSignal());
  } catch (const bb::InputError& e) {
    std::cerr << who << ": error: " << cli::OneLine(e.what()) << '\n';
    return cli::kExitBadInput;
  } catch (const YAML::Exception& e) {
    // Readers convert YAML errors into InputError; this is the safety net.
    std::cerr << who << ": error: " << cli::OneLine(e.what()) << '\n';
    return cli::kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << who << ": internal error: " << cli::OneLine(e.what()) << '\n';
    return cli::kExitInternalError;
  } catch (...) {
    std::cerr << who << ": internal error: unknown exception\n";
    return cli::kExitInternalError;
  }
}
