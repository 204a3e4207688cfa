#include "bb/reports/text_table.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "bb/reports/number_format.h"

namespace bb {
namespace {

void AppendRow(std::string& out, const std::vector<TableColumn>& columns,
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

std::string FormatTextTable(const std::vector<TableColumn>& columns,
                            const std::vector<std::vector<std::string>>& rows,
                            std::size_t label_columns) {
  std::vector<std::size_t> widths;
  widths.reserve(columns.size());
  for (const TableColumn& c : columns) widths.push_back(c.header.size());
  for (const auto& row : rows) {
    // An error row only sizes the label columns; its message is not a column entry.
    const std::size_t sized = row.size() == columns.size() ? row.size() : label_columns;
    for (std::size_t i = 0; i < sized && i < row.size(); ++i) {
      widths[i] = std::max(widths[i], row[i].size());
    }
  }

  std::string out;
  std::vector<std::string> header;
  header.reserve(columns.size());
  for (const TableColumn& c : columns) header.push_back(c.header);
  AppendRow(out, columns, widths, header);
  const std::vector<TableColumn> labels(
      columns.begin(),
      columns.begin() + static_cast<std::ptrdiff_t>(std::min(label_columns, columns.size())));
  for (const auto& row : rows) {
    // The error message takes the place of the first statistics column onwards.
    AppendRow(out, row.size() == columns.size() ? columns : labels, widths, row);
  }
  return out;
}

std::string FormatRate(double value) {
  return std::isfinite(value) ? fmt::format("{:.4f}", value) : FormatNumber(value);
}

std::string FormatShort(double value) {
  return std::isfinite(value) ? fmt::format("{:.4g}", value) : FormatNumber(value);
}

}  // namespace bb
