// Sample quantiles, for per-step timings.
#pragma once

#include <cstdint>
#include <vector>

namespace bb {

// The q-quantile (0 <= q <= 1) of `values` by linear interpolation between order statistics
// (Hyndman and Fan 1996, definition 7; numpy's default): h = (N - 1) q, the result is
// x_(floor h) + (h - floor h) (x_(floor h + 1) - x_(floor h)) on the sorted sample. q = 0.5 gives
// the usual median. NaN for an empty sample. Takes the sample by value because it sorts it.
// Throws std::invalid_argument for q outside [0, 1].
double Quantile(std::vector<std::int64_t> values, double q);

// Several quantiles of one sample with a single sort; same definition as Quantile().
std::vector<double> Quantiles(std::vector<std::int64_t> values, const std::vector<double>& qs);

}  // namespace bb
