#include "bb/verify/quantile.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace bb {
namespace {

double SortedQuantile(const std::vector<std::int64_t>& sorted, double q) {
  if (!(q >= 0.0 && q <= 1.0)) {
    throw std::invalid_argument(fmt::format("Quantile: q must be in [0, 1], got {}", q));
  }
  if (sorted.empty()) return std::numeric_limits<double>::quiet_NaN();
  const double h = static_cast<double>(sorted.size() - 1) * q;
  const auto lo = static_cast<std::size_t>(std::floor(h));
  const std::size_t hi = std::min(lo + 1, sorted.size() - 1);
  const double frac = h - static_cast<double>(lo);
  const auto a = static_cast<double>(sorted[lo]);
  const auto b = static_cast<double>(sorted[hi]);
  return a + frac * (b - a);
}

}  // namespace

double Quantile(std::vector<std::int64_t> values, double q) {
  std::sort(values.begin(), values.end());
  return SortedQuantile(values, q);
}

std::vector<double> Quantiles(std::vector<std::int64_t> values, const std::vector<double>& qs) {
  std::sort(values.begin(), values.end());
  std::vector<double> out;
  out.reserve(qs.size());
  for (double q : qs) out.push_back(SortedQuantile(values, q));
  return out;
}

}  // namespace bb
