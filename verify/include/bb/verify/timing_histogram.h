// A bounded, mergeable histogram of per-step wall times, for their quantiles.
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

namespace bb {

// Log-spaced buckets over non-negative integer nanoseconds: every value below 1024 has its own
// bucket (exact), and each binade [2^k, 2^(k+1)) above is split into 128 equal buckets, so a
// bucket spans at most 1/128 of its lower edge. A value is represented by its bucket's midpoint,
// within a relative 2^-8 (0.4 %) of it. There are at most kMaxBuckets buckets whatever the number
// of values added (~7 800), and the counts are integers, so adding values in any grouping and
// merging in any order give identical histograms. The exact buckets are an array of counts (8 KB,
// from the first value below 1024 on), so that adding the per-step times of a small step is a
// single increment; the others are stored sparsely (only the buckets that hold a value).
class TimingHistogram {
 public:
  // Buckets over [0, 2^63): 1024 exact values, then 53 binades (2^10 .. 2^62) of 128.
  static constexpr int kExactBelow = 1024;
  static constexpr int kSubBuckets = 128;
  static constexpr int kMaxBuckets = kExactBelow + (63 - 10) * kSubBuckets;
  // Largest relative distance of a value from its bucket's representative.
  static constexpr double kRelativeError = 1.0 / 256;

  // Room for `buckets` distinct buckets, so that adding that many distinct values allocates
  // nothing more.
  void Reserve(std::size_t buckets);
  // Adds one value (negative values count as 0: a steady clock never goes back).
  void Add(std::int64_t nanoseconds);
  // Adds several values with one pass over the stored buckets.
  void AddAll(std::vector<std::int64_t> nanoseconds);
  void Merge(const TimingHistogram& other);

  std::int64_t count() const { return count_; }
  // Distinct buckets in use (at most kMaxBuckets).
  std::size_t buckets_used() const;

  // The q-quantile (0 <= q <= 1) with Quantile()'s definition (linear interpolation between order
  // statistics, Hyndman and Fan definition 7), each order statistic replaced by its bucket's
  // representative: within a relative kRelativeError of the exact sample quantile. NaN when
  // empty. Throws std::invalid_argument for q outside [0, 1].
  double Quantile(double q) const;

  static int BucketOf(std::int64_t nanoseconds);
  static double Representative(int bucket);

  // Every member, for Boost.Serialization (see CellAccumulator::serialize).
  template <typename Archive>
  void serialize(Archive& archive, unsigned /*version*/) {
    archive& exact_& buckets_& count_;
  }

 private:
  // Counts of the exact buckets 0 .. kExactBelow - 1 (empty until the first such value).
  std::vector<std::int64_t> exact_;
  // (bucket, count) of the buckets from kExactBelow on, sorted by bucket, counts > 0.
  std::vector<std::pair<int, std::int64_t>> buckets_;
  std::int64_t count_ = 0;
};

}  // namespace bb
