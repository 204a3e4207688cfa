// beliefbench run SUITE.yaml [--out DIR] [--threads N]
#include <fmt/format.h>

#include <filesystem>
#include <iostream>

#include "args.h"
#include "bb/core/error.h"
#include "bb/core/quote.h"
#include "bb/reports/atomic_file.h"
#include "bb/reports/console_table.h"
#include "bb/reports/csv_report.h"
#include "bb/reports/json_report.h"
#include "bb/suites/runner.h"
#include "bb/suites/suite_file.h"
#include "bb/suites/suite_report.h"
#include "bb/suites/version.h"
#include "commands.h"
#include "exit_codes.h"

namespace bb::cli {
namespace {

constexpr const char* kHelp = R"(usage: beliefbench run SUITE.yaml [--out DIR] [--threads N]

Runs every cell of a suite (each scenario entry x each estimator entry) for the suite's trials and
steps, prints one table row per scenario x noise x estimator, and writes results.json and
summary.csv under DIR. Every estimator of a trial sees the same simulated data, and the results
(timings aside) do not depend on the number of threads.

options:
  --out DIR      output folder, created if missing (default: results/<suite name>)
  --threads N    worker threads, 1 to 1024 (default: the suite's `threads`, else one per
                 hardware thread)
  -h, --help     show this help

Suite format: suites/default.yaml and docs/file-formats.md. Exit status: 0 ok, 2 bad input
(nothing written), 3 some cells failed (results written, errors in the table), 1 internal error.
)";

void CheckOutputFolder(const std::filesystem::path& out) {
  std::error_code ec;
  if (std::filesystem::exists(out, ec) && !std::filesystem::is_directory(out, ec)) {
    throw InputError("--out " + out.string(), "exists and is not a folder");
  }
}

// Returns whether the folder itself was created (so a failed write can remove it again).
bool CreateOutputFolder(const std::filesystem::path& out) {
  std::error_code ec;
  const bool created = std::filesystem::create_directories(out, ec);
  if (ec) throw InputError("--out " + out.string(), "cannot create the folder: " + ec.message());
  return created;
}

}  // namespace

int RunCommand(const std::vector<std::string>& args) {
  const ParsedArgs parsed = ParseArgs(args, {{"out"}, {"threads"}}, "run");
  if (parsed.help) {
    std::cout << kHelp;
    return kExitOk;
  }
  if (parsed.positional.empty()) throw InputError("run", "missing the suite file (run SUITE.yaml)");
  if (parsed.positional.size() > 1) {
    throw InputError("run", fmt::format("unexpected argument {} (one suite file per run)",
                                        QuoteExcerpt(parsed.positional[1])));
  }
  RunOptions options;
  if (parsed.has("threads")) {
    options.threads = ParseIntOption("threads", parsed.Required("threads"), 1, kMaxThreads);
  }

  // Everything that can be wrong with the input is checked before anything runs or is written.
  const Suite suite = ReadSuiteFile(parsed.positional[0]);
  const std::filesystem::path out = parsed.has("out")
                                        ? std::filesystem::path(parsed.Required("out"))
                                        : std::filesystem::path("results") / suite.name;
  CheckOutputFolder(out);

  const std::size_t cell_count = suite.scenarios.size() * suite.estimators.size();
  std::cout << fmt::format(
      "beliefbench {}: suite '{}' ({}): {} scenario entries x {} estimators = {} cells, {} trials "
      "x {} steps, seed {}, {} threads\n\n",
      Version(), suite.name, suite.file, suite.scenarios.size(), suite.estimators.size(),
      cell_count, suite.trials, suite.steps, suite.seed, ResolveThreads(suite, options));
  std::cout.flush();

  const SuiteRun run = RunSuite(suite, options);
  const Report report = MakeSuiteReport(suite, run);
  std::cout << FormatConsoleTable(report) << '\n' << FormatTableLegend() << '\n';

  const bool created = CreateOutputFolder(out);
  const std::filesystem::path json = out / "results.json";
  const std::filesystem::path csv = out / "summary.csv";
  try {
    WriteFilesAtomically({{json, FormatResultsJson(report)}, {csv, FormatSummaryCsv(report)}});
  } catch (const InputError&) {
    std::error_code ignored;
    if (created) std::filesystem::remove(out, ignored);  // only removes an empty folder
    throw;
  }
  std::cout << fmt::format("{:.2f} s on {} threads; wrote {} and {}\n", run.wall_seconds,
                           run.threads, json.string(), csv.string());

  std::size_t failed = 0;
  for (const CellResult& cell : run.cells) failed += cell.error.empty() ? 0 : 1;
  if (failed > 0) {
    std::cerr << fmt::format("beliefbench: error: {} of {} cells failed (see the table)\n", failed,
                             run.cells.size());
    return kExitCellsFailed;
  }
  return kExitOk;
}

}  // namespace bb::cli
