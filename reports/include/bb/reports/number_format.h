// How numbers are written in machine-readable outputs (CSV, JSON strings).
#pragma once

#include <string>

namespace bb {

// The shortest decimal text that reads back as exactly the same double (fmt's "{}", round-trip
// exact, at most 17 significant digits); "inf", "-inf" and "nan" for the non-finite values.
std::string FormatNumber(double value);

}  // namespace bb
