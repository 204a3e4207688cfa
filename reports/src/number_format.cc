#include "bb/reports/number_format.h"

#include <fmt/format.h>

#include <cmath>

namespace bb {

std::string FormatNumber(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  return fmt::format("{}", value);
}

std::string FormatDuration(double nanoseconds) {
  if (!std::isfinite(nanoseconds)) return FormatNumber(nanoseconds);
  struct Unit {
    const char* name;
    double nanoseconds;
  };
  constexpr Unit kUnits[] = {{"s", 1e9}, {"ms", 1e6}, {"us", 1e3}, {"ns", 1}};
  for (const Unit& unit : kUnits) {
    const double value = nanoseconds / unit.nanoseconds;
    // 999.5 us would round to "1000 us": it is shown as "1.00 ms" instead.
    if (std::abs(value) >= 0.9995 || unit.nanoseconds == 1) {
      const double magnitude = std::abs(value);
      const int decimals = magnitude >= 99.95 ? 0 : magnitude >= 9.995 ? 1 : 2;
      // Whole nanoseconds are exact: no decimals below the clock's resolution.
      return fmt::format("{:.{}f} {}", value, unit.nanoseconds == 1 ? 0 : decimals, unit.name);
    }
  }
  return "0 ns";
}

}  // namespace bb
