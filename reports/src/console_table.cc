#include "bb/reports/console_table.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace bb {
namespace {

enum class Align { kLeft, kRight };

struct Column {
  std::string header;
  Align align;
};

std::string Rate(double value) { return fmt::format("{:.4f}", value); }

// Rounded for the eye: 4 significant digits is enough to compare rows; the files keep all 17.
std::string Short(double value) { return fmt::format("{:.4g}", value); }

std::string Nanoseconds(double value) {
  return std::isnan(value) ? "nan" : fmt::format("{:.0f}", value);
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
      {"incons", Align::kRight},       {"ns med", Align::kRight},
      {"ns p99", Align::kRight}};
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
           Short(s.rmse), fmt::format("{}", s.inconsistent_steps), Nanoseconds(s.ns_median),
           Nanoseconds(s.ns_p99)});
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
         "max dist: largest (x - c)^T P^-1 (x - c) of the truth, <= 1 inside the set\n"
         "incons: steps whose data contradicted the bounds; ns: predict + update time per step\n";
}

}  // namespace bb
