#include "bb/reports/console_table.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "bb/reports/number_format.h"

namespace bb {
namespace {

enum class Align { kLeft, kRight };

struct Column {
  std::string header;
  Align align;
};

// Non-finite values are spelled out ("nan", "inf", "-inf"): fmt would print a NaN with its sign
// bit as "-nan".
std::string Rate(double value) {
  return std::isfinite(value) ? fmt::format("{:.4f}", value) : FormatNumber(value);
}

// Rounded for the eye: 4 significant digits is enough to compare rows; the files keep all 17.
std::string Short(double value) {
  return std::isfinite(value) ? fmt::format("{:.4g}", value) : FormatNumber(value);
}

// "flags": the counts of the steps that explain a verdict, zero counts left out.
std::string Flags(const CellSummary& s) {
  std::vector<std::string> parts;
  const std::pair<const char*, std::int64_t> counts[] = {{"incons", s.inconsistent_steps},
                                                         {"unres", s.unresolved_steps},
                                                         {"diverged", s.diverged_steps},
                                                         {"degen", s.degenerate_steps},
                                                         {"failed", s.solver_failed_steps}};
  for (const auto& [name, count] : counts) {
    if (count > 0) parts.push_back(fmt::format("{} {}", name, count));
  }
  return fmt::format("{}", fmt::join(parts, ", "));
}

std::string GuaranteeText(const CellSummary& s) {
  if (s.guarantee == Guarantee::kGuaranteed) return "guaranteed";
  return fmt::format("conf {}", s.level);
}

void AppendRow(std::string& out, const std::vector<Column>& columns,
               const std::vector<std::size_t>& widths, const std::vector<std::string>& row) {
  std::string line;
  for (std::size_t i = 0; i < row.size(); ++i) {
    if (i > 0) line += "  ";
    if (i >= columns.size()) {  // an error message runs on past the columns
      line += row[i];
      continue;
    }
    const bool last = i + 1 == row.size();
    if (columns[i].align == Align::kRight) {
      line += fmt::format("{:>{}}", row[i], widths[i]);
    } else {
      line += last ? row[i] : fmt::format("{:<{}}", row[i], widths[i]);
    }
  }
  while (!line.empty() && line.back() == ' ') line.pop_back();
  out += line;
  out += '\n';
}

}  // namespace

std::string FormatConsoleTable(const Report& report) {
  const std::vector<Column> columns = {
      {"scenario", Align::kLeft},      {"noise", Align::kLeft},
      {"estimator", Align::kLeft},     {"guarantee", Align::kLeft},
      {"held", Align::kLeft},          {"contained [95% CI]", Align::kLeft},
      {"misses/steps", Align::kRight}, {"max dist", Align::kRight},
      {"mean trace", Align::kRight},   {"RMSE", Align::kRight},
      {"time med", Align::kRight},     {"time p99", Align::kRight},
      {"flags", Align::kLeft}};
  constexpr std::size_t kLabelColumns = 3;

  std::vector<std::vector<std::string>> rows;
  for (const ReportCell& cell : report.cells) {
    const CellSummary& s = cell.summary;
    std::vector<std::string> row = {s.scenario, s.noise, s.estimator};
    if (!cell.error.empty()) {
      row.push_back("error: " + cell.error);
    } else {
      row.insert(
          row.end(),
          {GuaranteeText(s), s.guarantee_held ? "yes" : "NO",
           fmt::format("{} [{}, {}]", Rate(s.containment_rate), Rate(s.ci_low), Rate(s.ci_high)),
           fmt::format("{}/{}", s.misses, s.steps), Short(s.max_distance), Short(s.mean_trace),
           Short(s.rmse), FormatDuration(s.ns_median), FormatDuration(s.ns_p99), Flags(s)});
    }
    rows.push_back(std::move(row));
  }

  std::vector<std::size_t> widths;
  for (const Column& c : columns) widths.push_back(c.header.size());
  for (const auto& row : rows) {
    // An error row only sizes the label columns; its message is not a column entry.
    const std::size_t sized = row.size() == columns.size() ? row.size() : kLabelColumns;
    for (std::size_t i = 0; i < sized; ++i) widths[i] = std::max(widths[i], row[i].size());
  }

  std::string out;
  std::vector<std::string> header;
  for (const Column& c : columns) header.push_back(c.header);
  AppendRow(out, columns, widths, header);
  for (const auto& row : rows) {
    // The error message takes the place of the guarantee column onwards.
    if (row.size() != columns.size()) {
      std::vector<Column> label_columns(columns.begin(), columns.begin() + kLabelColumns);
      AppendRow(out, label_columns, widths, row);
    } else {
      AppendRow(out, columns, widths, row);
    }
  }
  return out;
}

std::string FormatTableLegend() {
  return "held: a guaranteed set never misses the truth; a confidence set at level p is not\n"
         "  significantly below p (p <= upper end of the 95 % Clopper-Pearson interval)\n"
         "  (counting unresolved and diverged steps as misses); a guaranteed set also has no\n"
         "  incons, unres or diverged step\n"
         "max dist: largest (x - c)^T P^-1 (x - c) of the truth, <= 1 inside the set\n"
         "time: predict + update per step (median, 99th percentile)\n"
         "flags: steps whose data contradicted the bounds (incons), whose containment could not\n"
         "  be resolved in floating point (unres), whose set was not finite (diverged), was\n"
         "  degenerate (degen) or came from a failed solver (failed)\n";
}

}  // namespace bb
