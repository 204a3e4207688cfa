// Systematic resampling of weighted particles, for the particle filter (pf.h).
#pragma once

#include <span>

namespace bb {

// Systematic resampling (Kitagawa 1996; Douc, Cappe and Moulines 2005): with T = sum_i w_i,
// output k (k = 0 .. K-1, K = indices.size()) is the particle whose cumulative-weight interval
// [W_{i-1}, W_i) contains (k + offset) T / K. Each particle is drawn floor(K w_i / T) or
// ceil(K w_i / T) times (in exact arithmetic), in increasing order, and never when w_i = 0; over
// offset ~ U[0, 1) the expected count is K w_i / T. Requires w_i >= 0 with T > 0 and offset in
// [0, 1) (std::invalid_argument otherwise; the weights are not checked, O(1)). Allocation-free.
void SystematicResample(std::span<const double> weights, double offset, std::span<int> indices);

}  // namespace bb
