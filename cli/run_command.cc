// beliefbench run SUITE.yaml [--out DIR] [--threads N]
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <exception>
#include <filesystem>
#include <iostream>
#include <optional>
#include <sstream>

#include "args.h"
#include "bb/core/error.h"
#include "bb/core/quote.h"
#include "bb/core/text_file.h"
#include "bb/reports/closed_loop_table.h"
#include "bb/reports/console_table.h"
#include "bb/reports/csv_report.h"
#include "bb/reports/host_info.h"
#include "bb/reports/json_report.h"
#include "bb/reports/result_folder.h"
#include "bb/reports/results_store.h"
#include "bb/reports/shell_quote.h"
#include "bb/suites/data_file_text.h"
#include "bb/suites/interrupted.h"
#include "bb/suites/memory_estimate.h"
#include "bb/suites/runner.h"
#include "bb/suites/suite_file.h"
#include "bb/suites/suite_report.h"
#include "bb/suites/suite_trial.h"
#include "bb/suites/version.h"
#include "commands.h"
#include "exit_codes.h"
#include "input_files.h"
#include "plugin_option.h"
#include "progress_option.h"
#include "resume_plan.h"
#include "signals.h"

namespace bb::cli {
namespace {

constexpr const char* kHelp =
    R"(usage: beliefbench run SUITE.yaml [--out DIR] [--threads N] [--quiet] [--resume]

Runs every cell of a suite (each scenario entry x each estimator entry) for the suite's trials and
steps, prints one table row per scenario x noise x estimator, and writes results.json,
summary.csv and the results database results.sqlite under DIR. Every estimator of a trial sees the same simulated data, and the results
(timings aside) do not depend on the number of threads. For each cell whose verdict is "held NO"
it prints the first miss and a command that replays that trial, whose data it writes to
DIR/replays/.

A closed-loop suite (tasks, estimators, policies) runs every task x estimator x policy cell for
`trials` episodes, each estimator and policy on the same noise, and prints the return, the safety
cost, the shield's work and the belief's containment along the loop; for a cell held NO it prints
the `beliefbench simulate` command that reruns the failing episode.

options:
  --out DIR      output folder (default: results/<suite name>): a new or empty folder, or one an
                 earlier run wrote, which is replaced as a whole once every file is ready; a
                 symbolic link to a folder is written through. A second run into the same folder
                 is refused while the first one runs.
  --threads N    worker threads, 1 to 1024 (default: the suite's `threads`, else one per
                 hardware thread)
  --quiet        no progress line on stderr
  --resume       continue the interrupted (or killed) run of this suite into DIR: the cells it
                 finished are kept, the rest run, and the files come out as an uninterrupted
                 run's (timings aside); refused when there is none or the suite file changed
  -h, --help     show this help

A run that would not fit in memory is refused before it starts. SIGINT (Ctrl-C) or SIGTERM stops
the workers and leaves DIR as it was (exit status 130 or 143); the cells finished so far stay in
the staging folder's results.sqlite beside DIR, for --resume. A run without --resume deletes what
interrupted runs left.

Suite format: suites/default.yaml and docs/file-formats.md. Exit status: 0 ok, 2 bad input
(nothing written), 3 some cells failed (results written, errors in the table), 1 internal error.
)";

constexpr const char* kDatabaseName = "results.sqlite";

// The top-level entries of a result folder: what a run writes, and all it may find there (with
// what `beliefbench report` writes into it by default, which a new run replaces with the rest).
const std::vector<ResultFolder::Entry> kResultEntries = {
    {"results.json", false}, {"summary.csv", false}, {"results.sqlite", false},
    {"replays", true},       {"report.html", false}, {"report.md", false}};

// Refuses, before anything runs, a problem that will not fit in memory.
void CheckMemory(const Suite& suite, int threads) {
  const MemoryEstimate needed = EstimateRunMemory(suite, threads, BuiltinRegistry());
  const std::optional<std::uint64_t> available = AvailableMemory();
  if (available && needed.bytes > *available) {
    throw InputError(
        "run", fmt::format("needs about {} of memory ({}), but {} is available; use "
                           "fewer --threads, fewer steps or smaller models",
                           FormatBytes(needed.bytes), needed.breakdown, FormatBytes(*available)));
  }
}

// The line that locates a failed cell's first miss and replays it; writes the trial's data into
// the result folder. `out` is the folder as the user named it.
std::string ReplayLine(const Suite& suite, const CellResult& cell, const MissLocation& miss,
                       std::size_t cell_index, const std::filesystem::path& out,
                       ResultFolder& folder) {
  const ScenarioEntry& scenario = suite.scenarios[static_cast<std::size_t>(cell.cell.scenario)];
  const EstimatorEntry& estimator = suite.estimators[static_cast<std::size_t>(cell.cell.estimator)];
  const std::filesystem::path file = std::filesystem::path("replays") /
                                     fmt::format("cell-{}-trial-{}.csv", cell_index, miss.trial);
  folder.Write(file, DataFileText(SimulateSuiteTrial(
                         suite, static_cast<std::size_t>(cell.cell.scenario), miss.trial)));
  const std::string command = ReplayCommand({.scenario = scenario.type,
                                             .scenario_params = scenario.params,
                                             .data = (out / file).string(),
                                             .estimator = estimator.type,
                                             .estimator_params = estimator.params,
                                             .plugins = LoadedPluginPaths()});
  // A cell can fail without a miss (a guaranteed estimator's inconsistent, unresolved or diverged
  // step): the line then names that step's kind.
  const std::string what =
      miss.reason == "miss" ? "first miss" : fmt::format("first {} step", miss.reason);
  return fmt::format("{} / {} / {}: {}: trial {}, t = {}, distance {:.6g}; replay: {}",
                     scenario.name, scenario.noise, estimator.name, what, miss.trial, miss.t,
                     miss.distance, command);
}

// The line that locates a closed-loop cell's first miss, with the simulate command whose last
// episode is that one (simulate runs episodes 0 .. N-1 of the same seed with the same streams).
std::string ClosedLoopMissLine(const Suite& suite, const ClosedLoopCellResult& cell,
                               const MissLocation& miss) {
  const TaskEntry& task = suite.tasks[static_cast<std::size_t>(cell.cell.task)];
  const EstimatorEntry& estimator = suite.estimators[static_cast<std::size_t>(cell.cell.estimator)];
  const PolicyEntry& policy = suite.policies[static_cast<std::size_t>(cell.cell.policy)];
  std::vector<std::string> words = {"beliefbench"};
  for (const std::string& plugin : LoadedPluginPaths()) {
    words.insert(words.end(), {"--plugin", plugin});
  }
  words.insert(words.end(), {"simulate", "--task", task.type});
  const auto add = [&](const char* option, const RawParams& params) {
    for (const auto& [name, value] : params) {
      words.insert(words.end(), {option, fmt::format("{}={}", name, value)});
    }
  };
  add("--task-param", task.params);
  words.insert(words.end(), {"--noise", task.noise});
  add("--noise-param", task.noise_params);
  words.insert(words.end(), {"--estimator", estimator.type});
  add("--param", estimator.params);
  words.insert(words.end(), {"--policy", policy.type});
  add("--policy-param", policy.params);
  if (policy.shield) words.emplace_back("--shield");
  add("--shield-param", policy.shield_params);
  words.insert(words.end(), {"--episodes", fmt::format("{}", miss.trial + 1), "--seed",
                             fmt::format("{}", suite.seed), "--out", "episode.csv"});
  const std::string what =
      miss.reason == "miss" ? "first miss" : fmt::format("first {} step", miss.reason);
  return fmt::format("{} / {} / {} / {}: {}: episode {}, t = {}, distance {:.6g}; rerun: {}",
                     task.name, task.noise, estimator.name, policy.name, what, miss.trial, miss.t,
                     miss.distance, ShellCommand(words));
}

// "2 threads", or "3 ranks x 2 threads" for a run spread over MPI ranks.
std::string WorkersText(int ranks, int threads) {
  return ranks > 1 ? fmt::format("{} ranks x {} threads", ranks, threads)
                   : fmt::format("{} threads", threads);
}

// The heading line: what is about to run.
std::string Heading(const Suite& suite, int ranks, int threads) {
  if (!suite.tasks.empty()) {
    return fmt::format(
        "beliefbench {}: suite '{}' ({}): closed loop, {} task entries x {} estimators x {} "
        "policies = {} cells, {} episodes, seed {}, {}\n\n",
        Version(), suite.name, suite.file, suite.tasks.size(), suite.estimators.size(),
        suite.policies.size(), ExpandClosedLoopCells(suite).size(), suite.trials, suite.seed,
        WorkersText(ranks, threads));
  }
  return fmt::format(
      "beliefbench {}: suite '{}' ({}): {} scenario entries x {} estimators = {} cells, {} trials "
      "x {} steps, seed {}, {}\n\n",
      Version(), suite.name, suite.file, suite.scenarios.size(), suite.estimators.size(),
      suite.scenarios.size() * suite.estimators.size(), suite.trials, suite.steps, suite.seed,
      WorkersText(ranks, threads));
}

ParsedArgs ParseRunArgs(const std::vector<std::string>& args) {
  ParsedArgs parsed = ParseArgs(
      args, {{"out"}, {"threads"}, kQuietOption, {"resume", false, /*flag=*/true}}, "run");
  if (parsed.help) return parsed;
  if (parsed.positional.empty()) throw InputError("run", "missing the suite file (run SUITE.yaml)");
  if (parsed.positional.size() > 1) {
    throw InputError("run", fmt::format("unexpected argument {} (one suite file per run)",
                                        QuoteExcerpt(parsed.positional[1])));
  }
  return parsed;
}

RunOptions ThreadOptions(const ParsedArgs& parsed) {
  RunOptions options;
  if (parsed.has("threads")) {
    options.threads = ParseIntOption("threads", parsed.Required("threads"), 1, kMaxThreads);
  }
  return options;
}

// How the set-up of a run spread over MPI ranks ended, agreed on by every rank before any work:
// each rank reads the suite and checks its memory, and rank 0 also takes the output folder and
// the database. A rank that failed prints its own error; the others then exit 2 quietly, so one
// message is printed whatever the number of ranks (the arguments are the same on every rank, so
// a bad argument fails everywhere, and rank 0 alone reports it).
enum SetUp { kSetUp = 0, kFailedOffRoot = 1, kFailedOnRoot = 2 };

// Rank 0's side of the agreement: Agree() after its set-up, or, if the set-up throws, the
// destructor tells the other ranks while the exception unwinds. Without a group, nothing.
class RootSetUpAgreement {
 public:
  explicit RootSetUpAgreement(WorkGroup* group)
      : group_(group), exceptions_(std::uncaught_exceptions()) {}
  ~RootSetUpAgreement() {
    if (group_ == nullptr || agreed_ || std::uncaught_exceptions() == exceptions_) return;
    try {
      group_->MaxOverRanks(kFailedOnRoot);
    } catch (...) {  // NOLINT(bugprone-empty-catch): already unwinding from the set-up's error
    }
  }
  RootSetUpAgreement(const RootSetUpAgreement&) = delete;
  RootSetUpAgreement& operator=(const RootSetUpAgreement&) = delete;

  void Agree() {
    if (group_ == nullptr) return;
    agreed_ = true;
    if (group_->MaxOverRanks(kSetUp) != kSetUp) {
      throw InputError("mpirun", "another rank could not set up the run (its error is above)");
    }
  }

 private:
  WorkGroup* group_;
  int exceptions_;
  bool agreed_ = false;
};

// The resumed cells' indices, which the ranks other than 0 need to skip the same entries.
std::string ResumedIndicesText(const RunOptions& options) {
  std::string text;
  for (const auto& [index, cell] : options.resumed_cells) text += fmt::format("o{} ", index);
  for (const auto& [index, cell] : options.resumed_closed_loop_cells) {
    text += fmt::format("c{} ", index);
  }
  return text;
}

void AdoptResumedIndices(const std::string& text, RunOptions& options) {
  std::istringstream words(text);
  std::string word;
  while (words >> word) {
    const std::size_t index = std::stoull(word.substr(1));
    if (word[0] == 'o') options.resumed_cells[index] = CellResult();
    if (word[0] == 'c') options.resumed_closed_loop_cells[index] = ClosedLoopCellResult();
  }
}

// A rank other than 0: its share of every block, nothing printed or written (rank 0 does that).
int RunOffRoot(const std::vector<std::string>& args, WorkGroup& group) {
  ParsedArgs parsed;
  try {
    parsed = ParseRunArgs(args);
  } catch (const InputError&) {
    return kExitBadInput;  // the same arguments fail on rank 0, which says so
  }
  if (parsed.help) return kExitOk;
  RunOptions options;
  Suite suite;
  std::exception_ptr error;
  try {
    options = ThreadOptions(parsed);
    suite = ReadSuiteFile(parsed.positional[0]);
    CheckMemory(suite, ResolveThreads(suite, options));
  } catch (...) {
    error = std::current_exception();
  }
  const int worst = group.MaxOverRanks(error ? kFailedOffRoot : kSetUp);
  if (worst == kFailedOnRoot) return kExitBadInput;  // rank 0 says why
  if (error) std::rethrow_exception(error);
  if (worst != kSetUp) return kExitBadInput;  // another rank says why
  AdoptResumedIndices(group.BroadcastFromRoot(""), options);
  options.group = &group;
  options.stop_requested = StopRequested;
  try {
    RunSuite(suite, options);
  } catch (const Interrupted&) {
    // Every rank stops at the same block; the one that got no signal reports rank 0's kind.
    return ExitStatusForSignal(StopSignal() != 0 ? StopSignal() : SIGTERM);
  }
  return kExitOk;
}

}  // namespace

int RunCommand(const std::vector<std::string>& args, WorkGroup* group) {
  if (group != nullptr && !group->is_root()) return RunOffRoot(args, *group);
  const ParsedArgs parsed = ParseRunArgs(args);
  if (parsed.help) {
    std::cout << kHelp;
    return kExitOk;
  }
  RootSetUpAgreement agreement(group);
  RunOptions options = ThreadOptions(parsed);
  const bool resume = parsed.has("resume");
  const int ranks = group != nullptr ? group->size() : 1;

  // Everything that can be wrong with the input or the output folder is checked, and the folder
  // locked, before anything runs.
  const Suite suite = ReadSuiteFile(parsed.positional[0]);
  const std::string suite_text = ReadTextFile(suite.file);
  const std::filesystem::path out = parsed.has("out")
                                        ? std::filesystem::path(parsed.Required("out"))
                                        : std::filesystem::path("results") / suite.name;
  const int threads = ResolveThreads(suite, options);
  CheckMemory(suite, threads);
  ResultFolder folder(out, kResultEntries, SuiteInputFiles(suite), "--out",
                      resume ? ResultFolder::Leftovers::kAdopt : ResultFolder::Leftovers::kDelete,
                      kDatabaseName);
  if (resume && !folder.adopted()) {
    throw InputError("--resume", fmt::format("no interrupted run of suite '{}' in {} (no "
                                             "leftover {} beside it); run without --resume",
                                             suite.name, out.string(), kDatabaseName));
  }
  const std::filesystem::path database = folder.staging() / kDatabaseName;
  // The database lives in the staging folder with the other files, so that it is committed (or
  // dropped) with them; its experiment row says "running" until the cells are in. A resumed run
  // reads what the interrupted one stored (refusing a database of another suite, version or
  // schema before anything changes) and continues its experiment row.
  std::optional<ResumePlan> plan;
  if (resume) plan = PlanResume(suite, suite_text, database);
  ResultsStore store(database);
  const bool closed_loop = !suite.tasks.empty();
  std::int64_t experiment = 0;
  if (plan) {
    folder.ClearStagingExcept(kDatabaseName);  // files written after the cells, if any
    store.DeleteCells(plan->experiment, plan->stale);
    store.ResumeExperiment(plan->experiment);
    experiment = plan->experiment;
    options.resumed_cells = std::move(plan->cells);
    options.resumed_closed_loop_cells = std::move(plan->closed_loop_cells);
  } else {
    ExperimentInfo experiment_info;
    experiment_info.run = MakeSuiteReport(suite, SuiteRun{}).run;
    experiment_info.run.threads = threads;
    experiment_info.run.ranks = ranks;
    experiment_info.run.started_at = UtcTimestamp();
    experiment_info.suite_text = suite_text;
    experiment_info.git_commit = std::string(GitCommit());
    experiment_info.kind = closed_loop ? ExperimentKind::kClosedLoop : ExperimentKind::kOpenLoop;
    experiment = store.BeginExperiment(experiment_info);
  }

  agreement.Agree();
  if (group != nullptr) group->BroadcastFromRoot(ResumedIndicesText(options));
  options.group = group;

  std::cout << Heading(suite, ranks, threads);
  const std::size_t cell_count =
      closed_loop ? ExpandClosedLoopCells(suite).size() : ExpandCells(suite).size();
  const std::size_t entries = closed_loop ? suite.tasks.size() : suite.scenarios.size();
  const std::int64_t items =
      static_cast<std::int64_t>(entries) * static_cast<std::int64_t>(suite.trials);
  if (plan) {
    const std::size_t resumed_cells =
        options.resumed_cells.size() + options.resumed_closed_loop_cells.size();
    std::cout << fmt::format(
        "resuming: {} of {} cells were finished by the interrupted run; {} of {} {} left\n\n",
        resumed_cells, cell_count, items - plan->items_done, items,
        closed_loop ? "episodes" : "trials");
  }
  std::cout.flush();

  const std::unique_ptr<ProgressReporter> progress = MakeProgress(
      parsed, "run", closed_loop ? "episodes" : "trials", items, plan ? plan->items_done : 0);
  options.on_progress = [&](std::int64_t done, std::int64_t) { progress->Update(done); };
  options.stop_requested = StopRequested;

  // Each cell goes into the database as soon as it is done, in its own transaction, under its
  // table index.
  const std::vector<ClosedLoopCellSpec> closed_loop_specs = ExpandClosedLoopCells(suite);
  options.on_cell_done = [&](const CellResult& cell) {
    const int index =
        cell.cell.scenario * static_cast<int>(suite.estimators.size()) + cell.cell.estimator;
    store.AddCell(experiment, index, MakeReportCell(suite, cell), cell.records);
  };
  options.on_closed_loop_cell_done = [&](const ClosedLoopCellResult& cell) {
    const auto spec = std::find_if(
        closed_loop_specs.begin(), closed_loop_specs.end(), [&](const ClosedLoopCellSpec& c) {
          return c.task == cell.cell.task && c.estimator == cell.cell.estimator &&
                 c.policy == cell.cell.policy;
        });
    store.AddClosedLoopCell(experiment, static_cast<int>(spec - closed_loop_specs.begin()),
                            MakeClosedLoopReportCell(suite, cell), cell.records);
  };
  // A stop keeps the staging folder with its database, marked interrupted, for --resume.
  const auto started = std::chrono::steady_clock::now();
  const auto interrupted = [&] {
    progress->Finish();
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    store.EndExperiment(experiment, ExperimentStatus::kInterrupted, UtcTimestamp(), seconds);
    store.Close();
    folder.ClearStagingExcept(kDatabaseName);  // replays or files written before the stop
    folder.Keep();
    std::cerr << fmt::format(
        "beliefbench: interrupted by {}; the finished cells are kept in {}: continue with "
        "beliefbench run {} --out {} --resume\n",
        SignalName(StopSignal()), database.string(), ShellQuote(suite.file),
        ShellQuote(out.string()));
    return ExitStatusForSignal(StopSignal());
  };
  SuiteRun run;
  try {
    run = RunSuite(suite, options);
  } catch (const Interrupted&) {
    return interrupted();
  }
  progress->Finish();
  const Report report = MakeSuiteReport(suite, run);
  if (closed_loop) {
    std::cout << FormatClosedLoopTable(report) << '\n' << FormatClosedLoopLegend() << '\n';
  } else {
    std::cout << FormatConsoleTable(report) << '\n' << FormatTableLegend() << '\n';
  }

  std::vector<std::string> replays;
  for (std::size_t i = 0; i < run.cells.size(); ++i) {
    const CellResult& cell = run.cells[i];
    if (cell.error.empty() && !cell.summary.guarantee_held && cell.summary.first_miss) {
      replays.push_back(ReplayLine(suite, cell, *cell.summary.first_miss, i, out, folder));
    }
  }
  for (const ClosedLoopCellResult& cell : run.closed_loop_cells) {
    const CellSummary& containment = cell.summary.containment;
    if (cell.error.empty() && !containment.guarantee_held && containment.first_miss) {
      replays.push_back(ClosedLoopMissLine(suite, cell, *containment.first_miss));
    }
  }
  folder.Write("results.json", FormatResultsJson(report));
  folder.Write("summary.csv", FormatSummaryCsv(report));
  // A stop that arrives after this point does not interrupt the move into place.
  if (StopRequested()) return interrupted();
  store.EndExperiment(experiment, ExperimentStatus::kFinished, UtcTimestamp(), run.wall_seconds);
  store.Close();
  folder.Commit();
  std::cout << fmt::format("{:.2f} s on {}; wrote {}, {} and {}\n", run.wall_seconds,
                           WorkersText(run.ranks, run.threads), (out / "results.json").string(),
                           (out / "summary.csv").string(), (out / "results.sqlite").string());
  for (const std::string& line : replays) std::cout << line << '\n';

  std::size_t failed = 0;
  for (const CellResult& cell : run.cells) failed += cell.error.empty() ? 0 : 1;
  for (const ClosedLoopCellResult& cell : run.closed_loop_cells) {
    failed += cell.error.empty() ? 0 : 1;
  }
  if (failed > 0) {
    std::cerr << fmt::format("beliefbench: error: {} of {} cells failed (see the table)\n", failed,
                             run.cells.size() + run.closed_loop_cells.size());
    return kExitCellsFailed;
  }
  return kExitOk;
}

}  // namespace bb::cli
