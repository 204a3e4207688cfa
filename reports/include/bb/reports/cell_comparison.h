// Matching the cells of two results databases for `beliefbench report A B`: the same scenario (or
// task), noise, estimator and policy labels, and the ratios of their figures (B over A).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "bb/reports/results_reader.h"

namespace bb {

struct CellPair {
  const CellRecord* base = nullptr;   // from the first database (A)
  const CellRecord* other = nullptr;  // from the second (B)
};

struct CellComparison {
  std::vector<CellPair> pairs;  // in A's cell order
  std::size_t only_base = 0;    // cells of A without a match in B
  std::size_t only_other = 0;   // and of B without one in A
};

// The label a cell is matched by: kind, scenario (task), noise, estimator and policy.
std::string CellMatchKey(const CellRecord& cell);

// Pairs the cells of `base` and `other` with equal keys; when a key occurs more than once in a
// database (a suite may repeat a row) the k-th occurrence in A pairs with the k-th in B.
CellComparison CompareCells(const ResultsDatabase& base, const ResultsDatabase& other);

// other / base; NaN when either is NaN or the base is 0.
double Ratio(double base, double other);

}  // namespace bb
