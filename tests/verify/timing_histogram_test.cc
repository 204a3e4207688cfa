// The bounded timing histogram: bucket edges, the quantile error bound, merge = sequential adds.
#include "bb/verify/timing_histogram.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "bb/core/random.h"
#include "bb/verify/quantile.h"

namespace bb {
namespace {

TEST(TimingHistogram, SmallValuesAreExactAndBucketsAreNarrow) {
  for (std::int64_t v : {0, 1, 17, 1023}) {
    EXPECT_EQ(TimingHistogram::Representative(TimingHistogram::BucketOf(v)), v);
  }
  EXPECT_EQ(TimingHistogram::BucketOf(-5), 0);
  std::int64_t v = 1024;
  while (v < std::numeric_limits<std::int64_t>::max() / 3) {
    for (std::int64_t x : {v, v + 1, v + v / 3, 2 * v - 1}) {
      const int b = TimingHistogram::BucketOf(x);
      ASSERT_GE(b, 0);
      ASSERT_LT(b, TimingHistogram::kMaxBuckets);
      const double rep = TimingHistogram::Representative(b);
      EXPECT_LE(std::abs(rep - static_cast<double>(x)),
                TimingHistogram::kRelativeError * static_cast<double>(x))
          << x;
    }
    v *= 3;
  }
  EXPECT_LT(TimingHistogram::BucketOf(std::numeric_limits<std::int64_t>::max()),
            TimingHistogram::kMaxBuckets);
}

TEST(TimingHistogram, QuantilesAreWithinTheStatedRelativeError) {
  Rng rng = MakeRng(3, {});
  for (int trial = 0; trial < 50; ++trial) {
    std::vector<std::int64_t> values;
    const int count = 1 + trial * 37;
    for (int i = 0; i < count; ++i) {
      // Log-uniform from 100 ns to 10 ms, like per-step timings.
      values.push_back(static_cast<std::int64_t>(std::pow(10.0, Uniform(rng, 2.0, 7.0))));
    }
    TimingHistogram h;
    h.AddAll(values);
    EXPECT_EQ(h.count(), count);
    for (double q : {0.0, 0.01, 0.5, 0.9, 0.99, 1.0}) {
      const double exact = Quantile(values, q);
      EXPECT_NEAR(h.Quantile(q), exact, TimingHistogram::kRelativeError * exact)
          << "q=" << q << " n=" << count;
    }
  }
  EXPECT_TRUE(std::isnan(TimingHistogram().Quantile(0.5)));
  EXPECT_THROW(TimingHistogram().Quantile(1.5), std::invalid_argument);
}

TEST(TimingHistogram, MemoryIsBoundedWhateverTheNumberOfValues) {
  TimingHistogram h;
  Rng rng = MakeRng(4, {});
  for (int batch = 0; batch < 200; ++batch) {
    std::vector<std::int64_t> values(5000);
    for (auto& v : values) v = static_cast<std::int64_t>(std::pow(10.0, Uniform(rng, 0.0, 9.0)));
    h.AddAll(values);
  }
  EXPECT_EQ(h.count(), 1000000);
  EXPECT_LE(h.buckets_used(), static_cast<std::size_t>(TimingHistogram::kMaxBuckets));
  // 0 .. 1e9 ns uses the 1024 exact buckets and 20 binades of 128: far fewer than 10^6.
  EXPECT_LE(h.buckets_used(), 1024u + 20u * 128u);
}

TEST(TimingHistogram, MergeEqualsSequentialAdds) {
  Rng rng = MakeRng(5, {});
  std::vector<std::vector<std::int64_t>> parts(7);
  for (auto& part : parts) {
    const int count = static_cast<int>(Uniform(rng, 0, 300));
    for (int i = 0; i < count; ++i) {
      part.push_back(static_cast<std::int64_t>(std::pow(10.0, Uniform(rng, 1.0, 8.0))));
    }
  }
  TimingHistogram sequential, merged, reversed;
  for (const auto& part : parts) {
    for (std::int64_t v : part) sequential.Add(v);
    TimingHistogram one;
    one.AddAll(part);
    merged.Merge(one);
  }
  for (auto it = parts.rbegin(); it != parts.rend(); ++it) {
    TimingHistogram one;
    one.AddAll(*it);
    reversed.Merge(one);
  }
  for (double q : {0.0, 0.25, 0.5, 0.99, 1.0}) {
    EXPECT_EQ(sequential.Quantile(q), merged.Quantile(q)) << q;
    EXPECT_EQ(sequential.Quantile(q), reversed.Quantile(q)) << q;
  }
  EXPECT_EQ(sequential.count(), merged.count());
  EXPECT_EQ(sequential.buckets_used(), merged.buckets_used());
}

}  // namespace
}  // namespace bb
