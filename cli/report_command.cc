// beliefbench report RESULTS... [--out DIR] [--chart-js FILE]
#include <fmt/format.h>

#include <filesystem>
#include <iostream>
#include <system_error>

#include "args.h"
#include "bb/core/error.h"
#include "bb/reports/atomic_file.h"
#include "bb/reports/output_path.h"
#include "bb/reports/report_data.h"
#include "bb/reports/report_markdown.h"
#include "bb/reports/report_page.h"
#include "bb/reports/results_reader.h"
#include "bb/suites/version.h"
#include "commands.h"
#include "exit_codes.h"

namespace bb::cli {
namespace {

namespace fs = std::filesystem;

constexpr const char* kHelp = R"(usage: beliefbench report RESULTS... [--out DIR] [--chart-js FILE]

Writes DIR/report.html, one self-contained page that opens from disk without a network (the
charts' library, Chart.js, is inlined), and DIR/report.md, its summary in Markdown, from the
results database of a run (results.sqlite). RESULTS is a folder written by `beliefbench run --out`
or a results.sqlite file. The page shows for the first RESULTS: containment per estimator and
scenario with its Clopper-Pearson interval and verdict, the belief size over time (from the steps
a suite's record_steps recorded), the time per step against the state dimension, return and safety
cost of closed-loop cells with the learning curves of trained policies (the policy.curve.csv beside
each policy file), a sortable table of every cell and the experiment's metadata. Each
further RESULTS is compared with the first, cell by cell (matched by scenario or task, noise,
estimator and policy). Prints the path of the page.

options:
  --out DIR        where to write the two files (default: the first RESULTS folder, or the
                   folder of the first .sqlite file); created when missing
  --chart-js FILE  the Chart.js 3 build to inline (default: $BB_CHART_JS when set, else
                   /usr/share/javascript/chart.js/chart.min.js from Debian's libjs-chart.js)
  -h, --help       show this help

Exit status: 0 written; 2 bad input (one error line: a folder without results.sqlite, a file that
is not a results database or has another schema version, Chart.js missing, an --out folder that
cannot be written); nothing is written then.
)";

// The folder the report goes to by default: the first input folder, or the first file's folder.
fs::path DefaultOutputFolder(const std::string& first) {
  std::error_code ec;
  if (fs::is_directory(first, ec)) return first;
  const fs::path parent = fs::path(first).parent_path();
  return parent.empty() ? fs::path(".") : parent;
}

}  // namespace

int ReportCommand(const std::vector<std::string>& args) {
  const ParsedArgs parsed = ParseArgs(args, {{"out"}, {"chart-js"}}, "report");
  if (parsed.help) {
    std::cout << kHelp;
    return kExitOk;
  }
  if (parsed.positional.empty()) {
    throw InputError("report",
                     "missing RESULTS: a `beliefbench run --out` folder or a results.sqlite file");
  }

  std::vector<ResultsDatabase> results;
  std::vector<fs::path> inputs;
  for (const std::string& input : parsed.positional) {
    const fs::path database = ResultsDatabasePath(input);
    inputs.push_back(database);
    results.push_back(ReadResultsDatabase(database));
  }
  const std::string chart_js =
      ReadChartJs(ChartJsPath(parsed.has("chart-js") ? parsed.Required("chart-js") : ""));

  const fs::path out = parsed.has("out") ? fs::path(parsed.Required("out"))
                                         : DefaultOutputFolder(parsed.positional[0]);
  const std::string where = "--out " + out.string();
  std::error_code ec;
  if (fs::exists(out, ec) && !fs::is_directory(out, ec)) {
    throw InputError(where, "is not a folder");
  }
  const fs::path html = out / "report.html";
  const fs::path markdown = out / "report.md";
  // Both checked (a folder that refuses files, an input of the same name) before the folder is
  // created, where it does not exist yet, and anything is written.
  if (fs::is_directory(out, ec)) {
    CheckOutputFile(html.string(), "--out", inputs);
    CheckOutputFile(markdown.string(), "--out", inputs);
  }

  const std::string generator = fmt::format("beliefbench {} report", Version());
  const std::string page = BuildReportPage(ReportPageData(results, generator), chart_js);
  const std::string summary = BuildReportMarkdown(results, generator);

  if (!fs::is_directory(out, ec)) {
    fs::create_directories(out, ec);
    if (ec) throw InputError(where, fmt::format("cannot create the folder: {}", ec.message()));
    CheckOutputFile(html.string(), "--out", inputs);
  }
  WriteFilesAtomically({{html, page}, {markdown, summary}});
  std::cout << html.string() << '\n';
  return kExitOk;
}

}  // namespace bb::cli
