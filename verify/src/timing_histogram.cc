#include "bb/verify/timing_histogram.h"

#include <fmt/format.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace bb {
namespace {

using Buckets = std::vector<std::pair<int, std::int64_t>>;

// The union of two sorted bucket lists, counts of equal buckets added.
Buckets MergeSorted(const Buckets& a, const Buckets& b) {
  Buckets out;
  out.reserve(a.size() + b.size());
  std::size_t i = 0, j = 0;
  while (i < a.size() || j < b.size()) {
    if (j == b.size() || (i < a.size() && a[i].first < b[j].first)) {
      out.push_back(a[i++]);
    } else if (i == a.size() || b[j].first < a[i].first) {
      out.push_back(b[j++]);
    } else {
      out.emplace_back(a[i].first, a[i].second + b[j].second);
      ++i;
      ++j;
    }
  }
  return out;
}

}  // namespace

int TimingHistogram::BucketOf(std::int64_t nanoseconds) {
  if (nanoseconds < kExactBelow) return static_cast<int>(std::max<std::int64_t>(nanoseconds, 0));
  const auto v = static_cast<std::uint64_t>(nanoseconds);
  const int k = static_cast<int>(std::bit_width(v)) - 1;        // 2^k <= v < 2^(k+1), k >= 10
  const auto m = static_cast<int>(v >> (k - 7)) - kSubBuckets;  // the top 7 bits after the 1
  return kExactBelow + (k - 10) * kSubBuckets + m;
}

double TimingHistogram::Representative(int bucket) {
  if (bucket < kExactBelow) return bucket;
  const int k = 10 + (bucket - kExactBelow) / kSubBuckets;
  const int m = kSubBuckets + (bucket - kExactBelow) % kSubBuckets;
  // The bucket holds the integers [m 2^(k-7), (m + 1) 2^(k-7)); its midpoint is at most half a
  // width, 2^(k-8) <= lower edge / 256, from any of them.
  const double width = std::ldexp(1.0, k - 7);
  return m * width + 0.5 * (width - 1);
}

void TimingHistogram::Reserve(std::size_t buckets) {
  if (buckets == 0) return;
  if (exact_.empty()) exact_.assign(kExactBelow, 0);
  buckets_.reserve(std::min(buckets, static_cast<std::size_t>(kMaxBuckets - kExactBelow)));
}

std::size_t TimingHistogram::buckets_used() const {
  std::size_t used = buckets_.size();
  for (const std::int64_t n : exact_) used += n > 0 ? 1 : 0;
  return used;
}

void TimingHistogram::Add(std::int64_t nanoseconds) {
  const int bucket = BucketOf(nanoseconds);
  ++count_;
  if (bucket < kExactBelow) {
    if (exact_.empty()) exact_.assign(kExactBelow, 0);
    ++exact_[static_cast<std::size_t>(bucket)];
    return;
  }
  // One binary search; a new bucket (rare once the typical times have been seen) is inserted in
  // place, so the buckets stay sorted without a merge per value.
  const auto it = std::lower_bound(
      buckets_.begin(), buckets_.end(), bucket,
      [](const std::pair<int, std::int64_t>& entry, int b) { return entry.first < b; });
  if (it != buckets_.end() && it->first == bucket) {
    ++it->second;
  } else {
    buckets_.insert(it, {bucket, 1});
  }
}

void TimingHistogram::AddAll(std::vector<std::int64_t> nanoseconds) {
  if (nanoseconds.empty()) return;
  Buckets added;
  added.reserve(nanoseconds.size());
  for (std::int64_t& v : nanoseconds) v = BucketOf(v);
  std::sort(nanoseconds.begin(), nanoseconds.end());
  for (const std::int64_t b : nanoseconds) {
    if (b < kExactBelow) {
      if (exact_.empty()) exact_.assign(kExactBelow, 0);
      ++exact_[static_cast<std::size_t>(b)];
    } else if (!added.empty() && added.back().first == b) {
      ++added.back().second;
    } else {
      added.emplace_back(static_cast<int>(b), 1);
    }
  }
  if (!added.empty()) buckets_ = MergeSorted(buckets_, added);
  count_ += static_cast<std::int64_t>(nanoseconds.size());
}

void TimingHistogram::Merge(const TimingHistogram& other) {
  if (other.count_ == 0) return;
  if (!other.exact_.empty()) {
    if (exact_.empty()) exact_.assign(kExactBelow, 0);
    for (std::size_t i = 0; i < exact_.size(); ++i) exact_[i] += other.exact_[i];
  }
  if (!other.buckets_.empty()) buckets_ = MergeSorted(buckets_, other.buckets_);
  count_ += other.count_;
}

double TimingHistogram::Quantile(double q) const {
  if (!(q >= 0.0 && q <= 1.0)) {
    throw std::invalid_argument(
        fmt::format("TimingHistogram::Quantile: q must be in [0, 1], got {}", q));
  }
  if (count_ == 0) return std::numeric_limits<double>::quiet_NaN();
  const double h = static_cast<double>(count_ - 1) * q;
  const auto lo = static_cast<std::int64_t>(std::floor(h));
  const std::int64_t hi = std::min(lo + 1, count_ - 1);
  const double frac = h - static_cast<double>(lo);
  // The representatives of the order statistics lo and hi (0-based).
  double a = 0, b = 0;
  std::int64_t seen = 0;
  bool have_a = false;
  // Visits the buckets in order until the order statistic hi; true once it is found.
  auto visit = [&](int bucket, std::int64_t n) {
    seen += n;
    if (!have_a && lo < seen) {
      a = Representative(bucket);
      have_a = true;
    }
    if (hi < seen) {
      b = Representative(bucket);
      return true;
    }
    return false;
  };
  bool found = false;
  for (std::size_t i = 0; i < exact_.size() && !found; ++i) {
    if (exact_[i] > 0) found = visit(static_cast<int>(i), exact_[i]);
  }
  for (std::size_t i = 0; i < buckets_.size() && !found; ++i) {
    found = visit(buckets_[i].first, buckets_[i].second);
  }
  return a + frac * (b - a);
}

}  // namespace bb
