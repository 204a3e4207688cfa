// ReadDataFile: the logged-data CSV (docs/file-formats.md).
//
// Rules: comma-separated, no quoting; a leading UTF-8 byte-order mark, blanks around a cell and a
// trailing '\r' are ignored; a '\r' inside a line (a file whose lines end in CR only) is an error;
// lines that are empty (or blank) are skipped; the header names the columns exactly; every row has
// as many cells as the header; t, u and x cells are finite numbers (bb/core/number_text.h), t
// strictly increasing; the y cells are all numbers or all empty (a missing observation).
#include <fmt/format.h>

#include <cmath>
#include <optional>
#include <string_view>
#include <vector>

#include "bb/core/error.h"
#include "bb/core/number_text.h"
#include "bb/core/quote.h"
#include "bb/core/text_file.h"
#include "bb/envs/model_file.h"

namespace bb {
namespace {

constexpr std::string_view kUtf8ByteOrderMark = "\xEF\xBB\xBF";

std::string_view Trim(std::string_view text) {
  const auto blank = [](char c) { return c == ' ' || c == '\t' || c == '\r'; };
  while (!text.empty() && blank(text.front())) text.remove_prefix(1);
  while (!text.empty() && blank(text.back())) text.remove_suffix(1);
  return text;
}

std::vector<std::string_view> SplitCells(std::string_view line) {
  std::vector<std::string_view> cells;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    if (comma == std::string_view::npos) {
      cells.push_back(Trim(line.substr(start)));
      return cells;
    }
    cells.push_back(Trim(line.substr(start, comma - start)));
    start = comma + 1;
  }
}

std::string Join(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& name : names) out += (out.empty() ? "" : ",") + name;
  return out;
}

class DataReader {
 public:
  explicit DataReader(const std::string& path) : path_(path) {}

  [[noreturn]] void Fail(int line, const std::string& what) const {
    throw InputError(fmt::format("{}:{}", path_, line), what);
  }

  // A finite number, or nullopt for an empty cell.
  std::optional<double> Cell(std::string_view text, int line, const std::string& column) const {
    if (text.empty()) return std::nullopt;
    return ParseDouble(text, fmt::format("{}:{}: {}", path_, line, column));
  }

  double Required(std::string_view text, int line, const std::string& column) const {
    const std::optional<double> value = Cell(text, line, column);
    if (!value) Fail(line, fmt::format("{}: empty cell (a number is required)", column));
    return *value;
  }

 private:
  const std::string& path_;
};

}  // namespace

Trajectory ReadDataFile(const std::string& path, const SystemModel& model,
                        std::vector<int>* file_lines) {
  return ParseDataFile(ReadTextFile(path), path, model, file_lines);
}

Trajectory ParseDataFile(const std::string& text, const std::string& where,
                         const SystemModel& model, std::vector<int>* file_lines) {
  std::string_view all(text);
  // Spreadsheet programs save CSV with a byte-order mark; it is not part of the header.
  if (all.substr(0, kUtf8ByteOrderMark.size()) == kUtf8ByteOrderMark) {
    all.remove_prefix(kUtf8ByteOrderMark.size());
  }
  const DataReader reader(where);
  const int n = model.state_dim();
  const int m = model.input_dim();
  const int p = model.obs_dim();

  std::vector<std::string> columns{"t"};
  for (int j = 0; j < m; ++j) columns.push_back(fmt::format("u{}", j));
  for (int j = 0; j < p; ++j) columns.push_back(fmt::format("y{}", j));
  std::vector<std::string> with_truth = columns;
  for (int j = 0; j < n; ++j) with_truth.push_back(fmt::format("x{}", j));

  // Split into lines, keeping 1-based line numbers.
  std::vector<std::pair<int, std::string_view>> lines;
  {
    std::size_t start = 0;
    int number = 0;
    while (start <= all.size()) {
      const std::size_t newline = all.find('\n', start);
      const std::size_t stop = newline == std::string_view::npos ? all.size() : newline;
      ++number;
      const std::string_view line = all.substr(start, stop - start);
      const std::size_t cr = line.find('\r');
      if (cr != std::string_view::npos && cr + 1 < line.size()) {
        reader.Fail(number,
                    "a line break is a bare CR (lines that end in CR only); end lines with "
                    "LF or CR LF");
      }
      if (!Trim(line).empty()) lines.emplace_back(number, line);
      if (newline == std::string_view::npos) break;
      start = newline + 1;
    }
  }
  if (lines.empty()) {
    throw InputError(where, fmt::format("empty file (expected the header {})", Join(columns)));
  }

  const auto [header_line, header_text] = lines.front();
  const std::vector<std::string_view> header = SplitCells(header_text);
  const auto matches = [&header](const std::vector<std::string>& expected) {
    if (header.size() != expected.size()) return false;
    for (std::size_t i = 0; i < header.size(); ++i) {
      if (header[i] != expected[i]) return false;
    }
    return true;
  };
  const bool has_truth = matches(with_truth);
  if (!has_truth && !matches(columns)) {
    reader.Fail(
        header_line,
        fmt::format("expected the header {} (optionally followed by {}), got {}", Join(columns),
                    Join(std::vector<std::string>(
                        with_truth.begin() + static_cast<long>(columns.size()), with_truth.end())),
                    QuoteExcerpt(Trim(header_text))));
  }
  const std::size_t cells_per_row = has_truth ? with_truth.size() : columns.size();
  const int steps = static_cast<int>(lines.size()) - 1;
  if (steps == 0) throw InputError(where, "no data rows after the header");

  Trajectory out;
  out.inputs.resize(m, steps);
  out.observations.resize(p, steps);
  out.observed.assign(static_cast<std::size_t>(steps), 1);
  out.times.resize(static_cast<std::size_t>(steps));
  if (has_truth) out.states.resize(n, steps);

  const auto& names = has_truth ? with_truth : columns;
  if (file_lines != nullptr) file_lines->assign(static_cast<std::size_t>(steps), 0);
  for (int t = 0; t < steps; ++t) {
    const auto [line, row_text] = lines[static_cast<std::size_t>(t) + 1];
    if (file_lines != nullptr) (*file_lines)[static_cast<std::size_t>(t)] = line;
    const std::vector<std::string_view> cells = SplitCells(row_text);
    if (cells.size() != cells_per_row) {
      reader.Fail(line, fmt::format("expected {} cells, got {}", cells_per_row, cells.size()));
    }
    std::size_t c = 0;
    const double time = reader.Required(cells[c], line, names[c]);
    if (t > 0 && !(time > out.times[static_cast<std::size_t>(t) - 1])) {
      reader.Fail(line,
                  fmt::format("t: {} does not follow {} (line {}); t must increase strictly",
                              QuoteExcerpt(cells[c]), out.times[static_cast<std::size_t>(t) - 1],
                              lines[static_cast<std::size_t>(t)].first));
    }
    out.times[static_cast<std::size_t>(t)] = time;
    ++c;
    for (int j = 0; j < m; ++j, ++c) out.inputs(j, t) = reader.Required(cells[c], line, names[c]);
    // y: all present or all empty.
    int present = 0;
    for (int j = 0; j < p; ++j) present += cells[c + static_cast<std::size_t>(j)].empty() ? 0 : 1;
    if (present == 0) {
      out.observed[static_cast<std::size_t>(t)] = 0;
      out.observations.col(t).setConstant(std::nan(""));
      c += static_cast<std::size_t>(p);
    } else {
      for (int j = 0; j < p; ++j, ++c) {
        if (cells[c].empty()) {
          reader.Fail(line, fmt::format("{}: empty while other y cells are given (leave every y "
                                        "cell empty for a missing observation)",
                                        names[c]));
        }
        out.observations(j, t) = reader.Required(cells[c], line, names[c]);
      }
    }
    if (has_truth) {
      for (int j = 0; j < n; ++j, ++c) out.states(j, t) = reader.Required(cells[c], line, names[c]);
    }
  }
  return out;
}

}  // namespace bb
