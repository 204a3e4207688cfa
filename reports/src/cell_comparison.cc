#include "bb/reports/cell_comparison.h"

#include <cmath>
#include <limits>
#include <map>

namespace bb {

std::string CellMatchKey(const CellRecord& cell) {
  // The unit separator cannot occur in a label typed into a suite file.
  const char sep = '\x1f';
  return std::string(cell.closed_loop ? "closed" : "open") + sep + cell.scenario + sep +
         cell.noise + sep + cell.estimator + sep + cell.policy;
}

CellComparison CompareCells(const ResultsDatabase& base, const ResultsDatabase& other) {
  std::map<std::string, std::vector<const CellRecord*>> others;
  for (const CellRecord& cell : other.cells) others[CellMatchKey(cell)].push_back(&cell);
  std::map<std::string, std::size_t> used;
  CellComparison comparison;
  for (const CellRecord& cell : base.cells) {
    const std::string key = CellMatchKey(cell);
    const auto at = others.find(key);
    std::size_t& k = used[key];
    if (at == others.end() || k >= at->second.size()) {
      ++comparison.only_base;
      continue;
    }
    comparison.pairs.push_back({&cell, at->second[k]});
    ++k;
  }
  comparison.only_other = other.cells.size() - comparison.pairs.size();
  return comparison;
}

double Ratio(double base, double other) {
  if (std::isnan(base) || std::isnan(other) || base == 0) {
    return std::numeric_limits<double>::quiet_NaN();
  }
  return other / base;
}

}  // namespace bb
