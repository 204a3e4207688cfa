// Systematic resampling (see systematic_resampling.h).
#include "bb/estimators/particle/systematic_resampling.h"

#include <fmt/format.h>

#include <stdexcept>

namespace bb {

void SystematicResample(std::span<const double> weights, double offset, std::span<int> indices) {
  if (weights.empty() || indices.empty() || !(offset >= 0 && offset < 1)) {
    throw std::invalid_argument(
        fmt::format("SystematicResample: {} weights, {} outputs, offset {} (need >= 1, >= 1, "
                    "[0, 1))",
                    weights.size(), indices.size(), offset));
  }
  // The positions are scaled by the total accumulated in the same order as the running sum below,
  // so the last position (k + offset) T / K < T never runs past the last positive weight, and a
  // zero-weight particle (an empty interval) is never selected.
  double total = 0;
  for (double w : weights) total += w;
  const double step = total / static_cast<double>(indices.size());
  const std::size_t last = weights.size() - 1;
  std::size_t i = 0;
  double cumulative = weights[0];
  for (std::size_t k = 0; k < indices.size(); ++k) {
    const double position = (static_cast<double>(k) + offset) * step;
    while (cumulative <= position && i < last) cumulative += weights[++i];
    indices[k] = static_cast<int>(i);
  }
}

}  // namespace bb
