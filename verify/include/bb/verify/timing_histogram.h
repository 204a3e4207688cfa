// A bounded, mergeable histogram of per-step wall times, for their quantiles.
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

#include "bb/core/serialize_fields.h"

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

  // Every member, for Boost.Serialization (see CellAccumulator::serialize). The exact buckets
  // travel as (bucket, count) pairs of the non-zero ones: a trial of fast steps fills a few
  // hundred of the 1024, and the whole array would be most of what an MPI rank sends.
  template <typename Archive>
  void serialize(Archive& archive, unsigned /*version*/) {
    bool has_exact = !exact_.empty();
    std::vector<std::pair<int, std::int64_t>> exact;
    if constexpr (Archive::is_saving::value) {
      for (std::size_t b = 0; b < exact_.size(); ++b) {
        if (exact_[b] != 0) exact.emplace_back(static_cast<int>(b), exact_[b]);
      }
    }
    SerializeFields(archive, has_exact, exact, buckets_, count_);
    if constexpr (Archive::is_loading::value) {
      exact_.assign(has_exact ? static_cast<std::size_t>(kExactBelow) : 0, 0);
      for (const auto& [bucket, count] : exact) exact_.at(static_cast<std::size_t>(bucket)) = count;
    }
  }

 private:
  // Counts of the exact buckets 0 .. kExactBelow - 1 (empty until the first such value).
  std::vector<std::int64_t> exact_;
  // (bucket, count) of the buckets from kExactBelow on, sorted by bucket, counts > 0.
  std::vector<std::pair<int, std::int64_t>> buckets_;
  std::int64_t count_ = 0;
};

}  // namespace bb
