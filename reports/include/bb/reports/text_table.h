// A plain-text table for the console: columns padded to their widest entry, text left-aligned,
// numbers right-aligned, and the short number formats the tables share.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace bb {

enum class Align { kLeft, kRight };

struct TableColumn {
  std::string header;
  Align align = Align::kLeft;
};

// The header line and one line per row, each ending with "\n", trailing blanks trimmed. A row
// shorter than the columns is an error row: its first `label_columns` entries fill the label
// columns and its last entry (the message) runs on after them without sizing any column.
std::string FormatTextTable(const std::vector<TableColumn>& columns,
                            const std::vector<std::vector<std::string>>& rows,
                            std::size_t label_columns);

// A rate in [0, 1] to 4 decimals; "nan", "inf", "-inf" for the non-finite (fmt would print a NaN
// with its sign bit as "-nan").
std::string FormatRate(double value);
// 4 significant digits: enough to compare rows by eye (the files keep all 17).
std::string FormatShort(double value);

}  // namespace bb
