// How numbers are written in machine-readable outputs (CSV, JSON strings).
#pragma once

#include <string>

namespace bb {

// The shortest decimal text that reads back as exactly the same double (fmt's "{}", round-trip
// exact, at most 17 significant digits); "inf", "-inf" and "nan" for the non-finite values.
std::string FormatNumber(double value);

// A duration given in nanoseconds, for reading: three significant digits in the largest unit of
// ns, us, ms and s that keeps the value at or above 1 ("850 ns", "12.3 us", "4.56 ms", "1.20 s",
// "3600 s"); "nan" for a NaN (no steps), "inf" for an infinite value.
std::string FormatDuration(double nanoseconds);

}  // namespace bb
