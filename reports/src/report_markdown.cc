#include "bb/reports/report_markdown.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "bb/reports/cell_comparison.h"
#include "bb/reports/number_format.h"

namespace bb {
namespace {

// Numbers for reading: "-" where there is none (a NULL or a NaN).
std::string Significant(double value) {
  return std::isfinite(value) ? fmt::format("{:.4g}", value) : "-";
}
std::string Rate(double value) { return std::isfinite(value) ? fmt::format("{:.4f}", value) : "-"; }
std::string RateWithInterval(const ContainmentRecord& s) {
  return fmt::format("{} [{}, {}]", Rate(s.containment_rate), Rate(s.ci_low), Rate(s.ci_high));
}
std::string ReturnWithInterval(const ClosedLoopRecord& s) {
  if (!std::isfinite(s.return_mean)) return "-";
  return fmt::format("{:.1f} [{:.1f}, {:.1f}]", s.return_mean, s.return_ci_low, s.return_ci_high);
}
std::string Duration(double ns) { return std::isfinite(ns) ? FormatDuration(ns) : "-"; }
std::string Ratio4(double value) {
  return std::isfinite(value) ? fmt::format("{:#.4g}x", value) : "-";
}

// A table cell: a "|" would split the cell and a newline the row.
std::string Cell(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '|') {
      out += "\\|";
    } else if (c == '\n' || c == '\r') {
      out += ' ';
    } else {
      out += c;
    }
  }
  return out.empty() ? "-" : out;
}

std::string Guarantee(const ContainmentRecord& s) {
  if (s.guarantee == "confidence") return fmt::format("conf {}", Significant(s.level));
  return s.guarantee;
}

void Metadata(const ResultsDatabase& r, std::string& md) {
  const ExperimentRecord& e = r.experiment;
  md += fmt::format("- results: `{}` (schema version {})\n", r.path.string(), r.schema_version);
  const std::string kind = e.kind == "closed_loop" ? "closed loop"
                           : e.kind == "falsify"   ? "falsification search"
                                                   : "open loop";
  md += fmt::format(
      "- suite: {}{}, {}; {}\n", Cell(e.suite_name),
      e.Value("suite_file").empty() ? "" : fmt::format(" (`{}`)", e.Value("suite_file")), kind,
      Cell(e.description));
  if (e.kind != "falsify") {
    md += fmt::format("- seed {}, {} {}{}\n", e.Value("seed"), e.Value("trials"),
                      e.kind == "closed_loop" ? "episodes" : "trials",
                      e.kind == "closed_loop" ? "" : fmt::format(" x {} steps", e.Value("steps")));
  }
  // Schema 3 on: the instruction set the build was compiled for (older databases do not say).
  const std::string instruction_set = e.Value("instruction_set");
  md += fmt::format(
      "- beliefbench {} (commit {}), build {}, compiler {}{}\n", e.Value("version"),
      e.Value("git_commit"), e.Value("build_type"), Cell(e.Value("compiler")),
      instruction_set.empty() ? "" : fmt::format(", instruction set {}", Cell(instruction_set)));
  md +=
      fmt::format("- host {} ({}), CPU {}, {} cores, {} threads\n", e.Value("host"), e.Value("os"),
                  Cell(e.Value("cpu_model")), e.Value("cores"), e.Value("threads"));
  md += fmt::format(
      "- started {}, ended {}, {} s, status {}\n", e.Value("started_at"),
      e.Value("ended_at").empty() ? "-" : e.Value("ended_at"),
      e.Value("wall_seconds").empty() ? "-" : Significant(std::stod(e.Value("wall_seconds"))),
      e.Value("status"));
}

void ContainmentTable(const ResultsDatabase& r, std::string& md) {
  md += "\n## Containment\n\n";
  md +=
      "| scenario | noise | policy | estimator | guarantee | held | contained [95 % CI] | misses "
      "/ steps | max dist | mean trace | RMSE | ns median |\n";
  md += "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const CellRecord& cell : r.cells) {
    if (!cell.containment) {
      if (!cell.error.empty()) {
        md += fmt::format("| {} | {} | {} | {} | - | failed | {} | - | - | - | - | - |\n",
                          Cell(cell.scenario), Cell(cell.noise), Cell(cell.policy),
                          Cell(cell.estimator), Cell(cell.error));
      }
      continue;
    }
    const ContainmentRecord& s = *cell.containment;
    md += fmt::format("| {} | {} | {} | {} | {} | {} | {} | {} / {} | {} | {} | {} | {} |\n",
                      Cell(cell.scenario), Cell(cell.noise), Cell(cell.policy),
                      Cell(cell.estimator), Guarantee(s), s.guarantee_held ? "yes" : "**no**",
                      RateWithInterval(s), s.misses, s.total_steps, Significant(s.max_distance),
                      Significant(s.mean_trace), Significant(s.rmse), Duration(s.ns_median));
  }
}

void ClosedLoopTable(const ResultsDatabase& r, std::string& md) {
  bool any = false;
  for (const CellRecord& cell : r.cells) any = any || cell.closed_loop_summary.has_value();
  if (!any) return;
  md += "\n## Closed loop\n\n";
  md +=
      "| task | noise | policy | estimator | return [95 % CI] | cost | violation episodes | "
      "shield interventions | contained |\n";
  md += "|---|---|---|---|---|---|---|---|---|\n";
  for (const CellRecord& cell : r.cells) {
    if (!cell.closed_loop_summary) continue;
    const ClosedLoopRecord& s = *cell.closed_loop_summary;
    md += fmt::format("| {} | {} | {} | {} | {} | {} | {} / {} | {} | {} |\n", Cell(cell.scenario),
                      Cell(cell.noise), Cell(cell.policy), Cell(cell.estimator),
                      ReturnWithInterval(s), Significant(s.cost_mean), s.violation_episodes,
                      s.episodes, s.shield_interventions,
                      cell.containment ? Rate(cell.containment->containment_rate) : "-");
  }
}

void ComparisonTable(const ResultsDatabase& a, const ResultsDatabase& b, std::string& md) {
  const CellComparison comparison = CompareCells(a, b);
  md += fmt::format("\n## Comparison: B = `{}` against A = `{}`\n\n", b.path.string(),
                    a.path.string());
  md += fmt::format(
      "{} cells matched by scenario (task), noise, estimator and policy; {} only in A, {} only in "
      "B. Ratios are B / A; the time ratio compares two runs' medians and is noisy (other load, "
      "another machine).\n\n",
      comparison.pairs.size(), comparison.only_base, comparison.only_other);
  // The policy and return columns only where closed-loop cells were matched.
  bool closed = false;
  for (const CellPair& pair : comparison.pairs) closed = closed || pair.base->closed_loop;
  const auto row = [&](std::vector<std::string> cells) {
    if (!closed) {
      cells = {cells[0], cells[1], cells[3], cells[4], cells[5], cells[6], cells[7], cells[8]};
    }
    std::string line = "|";
    for (const std::string& cell : cells) line += " " + cell + " |";
    md += line + "\n";
  };
  row({"scenario", "noise", "policy", "estimator", "contained A [CI]", "contained B [CI]", "ratio",
       "mean trace B / A", "ns median B / A", "return A [CI]", "return B [CI]", "return B / A"});
  row(std::vector<std::string>(12, "---"));
  for (const CellPair& pair : comparison.pairs) {
    const CellRecord& x = *pair.base;
    const CellRecord& y = *pair.other;
    const auto field = [](const CellRecord& c, double ContainmentRecord::*f) {
      return c.containment ? (*c.containment).*f : std::nan("");
    };
    const auto ret = [](const CellRecord& c) {
      return c.closed_loop_summary ? c.closed_loop_summary->return_mean : std::nan("");
    };
    row({Cell(x.scenario), Cell(x.noise), Cell(x.policy), Cell(x.estimator),
         x.containment ? RateWithInterval(*x.containment) : "-",
         y.containment ? RateWithInterval(*y.containment) : "-",
         Ratio4(Ratio(field(x, &ContainmentRecord::containment_rate),
                      field(y, &ContainmentRecord::containment_rate))),
         Ratio4(Ratio(field(x, &ContainmentRecord::mean_trace),
                      field(y, &ContainmentRecord::mean_trace))),
         Ratio4(Ratio(field(x, &ContainmentRecord::ns_median),
                      field(y, &ContainmentRecord::ns_median))),
         x.closed_loop_summary ? ReturnWithInterval(*x.closed_loop_summary) : "-",
         y.closed_loop_summary ? ReturnWithInterval(*y.closed_loop_summary) : "-",
         Ratio4(Ratio(ret(x), ret(y)))});
  }
}

}  // namespace

std::string BuildReportMarkdown(const std::vector<ResultsDatabase>& results,
                                const std::string& generator) {
  std::string md;
  if (results.empty()) return md;
  const ResultsDatabase& first = results.front();
  md += fmt::format("# beliefbench report: {}\n\n", Cell(first.experiment.suite_name));
  md +=
      fmt::format("Written by {}; the charts are in report.html beside this file.\n\n", generator);
  for (std::size_t i = 0; i < results.size(); ++i) {
    if (results.size() == 2) md += i == 0 ? "A:\n\n" : "B:\n\n";
    if (results.size() > 2) md += i == 0 ? "A:\n\n" : fmt::format("B{}:\n\n", i);
    Metadata(results[i], md);
    md += "\n";
  }
  if (first.experiment.kind == "falsify") {
    // A search, not a table of cells: its settings and findings, column by column.
    md += "\n## Falsification\n\n| column | value |\n|---|---|\n";
    for (const ExperimentColumn& column : first.falsification) {
      // The counterexample is a whole data file: its size here, its rows in the page.
      const std::string value =
          column.null ? "NULL"
          : column.name == "counterexample"
              ? fmt::format("{} lines of CSV (in report.html)",
                            std::count(column.value.begin(), column.value.end(), '\n'))
              : Cell(column.value);
      md += fmt::format("| {} | {} |\n", column.name, value);
    }
  } else {
    ContainmentTable(first, md);
    ClosedLoopTable(first, md);
  }
  for (std::size_t i = 1; i < results.size(); ++i) ComparisonTable(first, results[i], md);
  return md;
}

}  // namespace bb
