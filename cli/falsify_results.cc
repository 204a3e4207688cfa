#include "falsify_results.h"

#include <fmt/format.h>

#include <thread>

#include "bb/reports/host_info.h"
#include "bb/reports/results_store.h"
#include "bb/reports/shell_quote.h"
#include "bb/suites/data_file_text.h"
#include "bb/suites/version.h"
#include "plugin_option.h"

namespace bb::cli {

// With what `beliefbench report` writes into the folder by default, which a new search replaces.
const std::vector<ResultFolder::Entry>& FalsifyResultEntries() {
  static const std::vector<ResultFolder::Entry> entries = {{"results.sqlite", false},
                                                           {"counterexample.csv", false},
                                                           {"report.html", false},
                                                           {"report.md", false}};
  return entries;
}

void WriteFalsifyResults(ResultFolder& folder, const FalsifySearch& search,
                         const FalsificationResult& result) {
  const std::string counterexample = DataFileText(result.trajectory);
  {
    ResultsStore store(folder.staging() / "results.sqlite");
    // The experiment row of a search: no suite file, so its text is the command line; `trials`
    // holds the budget and `steps` the horizon.
    ExperimentInfo info;
    info.kind = ExperimentKind::kFalsify;
    info.run.suite_name = "falsify";
    info.run.suite_file = "";
    info.run.description = fmt::format("falsify {} on {}", search.estimator, search.scenario);
    info.run.seed = search.options.seed;
    info.run.trials = search.options.budget;
    info.run.steps = search.options.horizon;
    info.run.threads = 1;
    info.run.version = std::string(Version());
    info.run.host = CurrentHost();
    info.run.started_at = search.started_at;
    std::vector<std::string> words = {"beliefbench"};
    for (const std::string& plugin : LoadedPluginPaths()) {
      words.insert(words.end(), {"--plugin", plugin});
    }
    words.emplace_back("falsify");
    words.insert(words.end(), search.command.begin(), search.command.end());
    info.suite_text = ShellCommand(words);
    info.git_commit = std::string(GitCommit());
    const std::int64_t experiment = store.BeginExperiment(info);

    FalsificationRow row;
    row.scenario = search.scenario;
    row.scenario_params = search.scenario_params;
    row.estimator = search.estimator;
    row.estimator_params = search.estimator_params;
    row.horizon = search.options.horizon;
    row.budget = search.options.budget;
    row.seed = search.options.seed;
    row.starts = result.starts;
    row.dim = result.dim;
    row.evaluations = result.evaluations;
    row.nan_evaluations = result.nan_evaluations;
    row.value = result.value;
    row.step = result.step;
    row.generator_value = result.generator_value;
    row.guarantee = result.guarantee;
    row.level = result.level;
    row.guarantee_broken = result.guarantee_broken;
    row.seconds = result.seconds;
    row.counterexample = counterexample;
    store.AddFalsification(experiment, row);
    store.EndExperiment(experiment, ExperimentStatus::kFinished, UtcTimestamp(), result.seconds);
    store.Close();
  }
  folder.Write("counterexample.csv", counterexample);
  folder.Commit();
}

}  // namespace bb::cli
