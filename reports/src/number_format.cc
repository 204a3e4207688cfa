#include "bb/reports/number_format.h"

#include <fmt/format.h>

#include <cmath>

namespace bb {

std::string FormatNumber(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  return fmt::format("{}", value);
}

}  // namespace bb
