// Writing CSV (RFC 4180): comma-separated, "\n" line ends, fields quoted only when they must be.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace bb {

// `field` as one CSV field: wrapped in double quotes (inner quotes doubled) when it contains a
// comma, a double quote, a carriage return or a line feed; unchanged otherwise.
std::string CsvField(std::string_view field);

// The fields joined by commas, each passed through CsvField(), with a trailing "\n".
std::string CsvLine(const std::vector<std::string>& fields);

}  // namespace bb
