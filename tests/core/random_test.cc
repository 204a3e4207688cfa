// The samplers of core/random.h: the streams that published results are drawn with, the
// distributions, and no allocation in the Fill versions.
#include "bb/core/random.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <numbers>
#include <random>

#include "support/alloc_counter.h"

namespace bb {
namespace {

// MakeRng's streams, written out independently of the implementation (which generates the seed
// words itself, without std::seed_seq's divisions): the ids mixed into the seed with SplitMix64,
// four words of the result through std::seed_seq into the engine. Every published figure depends
// on these streams.
std::uint64_t ReferenceSplitMix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

std::mt19937_64 ReferenceStream(std::uint64_t seed, std::initializer_list<std::uint64_t> ids) {
  std::uint64_t state = ReferenceSplitMix64(seed);
  for (std::uint64_t id : ids) state = ReferenceSplitMix64(state ^ ReferenceSplitMix64(id + 1));
  const std::uint64_t second = ReferenceSplitMix64(state);
  std::seed_seq seq{static_cast<std::uint32_t>(state), static_cast<std::uint32_t>(state >> 32),
                    static_cast<std::uint32_t>(second), static_cast<std::uint32_t>(second >> 32)};
  return std::mt19937_64(seq);
}

// The first draws of a stream against the reference's, across a refill of the state.
::testing::AssertionResult SameStream(Rng a, std::mt19937_64 b) {
  for (int i = 0; i < 400; ++i) {
    if (a() != b()) return ::testing::AssertionFailure() << "draw " << i;
  }
  return ::testing::AssertionSuccess();
}

TEST(Random, StreamsAreTheSeedSequenceEngines) {
  for (std::uint64_t seed : {0ULL, 1ULL, 20240501ULL, 0xffffffffffffffffULL}) {
    for (std::uint64_t id = 0; id < 200; ++id) {
      ASSERT_TRUE(SameStream(MakeRng(seed, {id, StableHash("process"), 3 * id}),
                             ReferenceStream(seed, {id, StableHash("process"), 3 * id})))
          << "seed " << seed << " id " << id;
    }
    EXPECT_TRUE(SameStream(MakeRng(seed, {}), ReferenceStream(seed, {})));
  }
}

// The engine is std::mt19937_64 written out (mersenne_twister.h): the same draws from every
// kind of seeding, across many refills of its state, after discard, and the same equality.
TEST(Random, EngineDrawsWhatStdMt19937_64Draws) {
  auto same_draws = [](Rng& a, std::mt19937_64& b, int count) {
    for (int i = 0; i < count; ++i) {
      if (a() != b()) return ::testing::AssertionFailure() << "draw " << i;
    }
    return ::testing::AssertionSuccess();
  };
  {
    Rng a;
    std::mt19937_64 b;
    EXPECT_TRUE(same_draws(a, b, 5000)) << "default seed";
  }
  for (std::uint64_t value : {0ULL, 1ULL, 5489ULL, 20240501ULL, 0xffffffffffffffffULL}) {
    Rng a(value);
    std::mt19937_64 b(value);
    EXPECT_TRUE(same_draws(a, b, 2000)) << "seed " << value;
  }
  for (std::uint32_t word : {0u, 7u, 0xdeadbeefu}) {
    std::seed_seq qa{word, word + 1, 3u};
    std::seed_seq qb{word, word + 1, 3u};
    Rng a(qa);
    std::mt19937_64 b(qb);
    EXPECT_TRUE(same_draws(a, b, 2000)) << "seed sequence " << word;
  }
  for (unsigned long long skip : {0ULL, 1ULL, 311ULL, 312ULL, 313ULL, 1000ULL, 100000ULL}) {
    Rng a(42);
    std::mt19937_64 b(42);
    a();
    b();
    a.discard(skip);
    b.discard(skip);
    EXPECT_TRUE(same_draws(a, b, 700)) << "discard " << skip;
  }
  Rng a(9), b(9);
  EXPECT_TRUE(a == b);
  a();
  EXPECT_FALSE(a == b);
  b();
  EXPECT_TRUE(a == b);
  EXPECT_EQ(Rng::min(), std::mt19937_64::min());
  EXPECT_EQ(Rng::max(), std::mt19937_64::max());
}

// MakeRng's engines seed at their first use, MakeRngs' together and at once: the same streams
// either way, and equality compares what the engines will draw.
TEST(Random, DeferredAndJointSeedingGiveTheSameStreams) {
  for (std::uint64_t seed : {0ULL, 20240501ULL}) {
    auto streams = MakeRngs<5>(seed, {{{1}, {2, 3}, {}, {4, 5, 6}, {7}}});
    const std::initializer_list<std::uint64_t> ids[] = {{1}, {2, 3}, {}, {4, 5, 6}, {7}};
    for (std::size_t i = 0; i < streams.size(); ++i) {
      Rng alone = MakeRng(seed, ids[i]);
      EXPECT_TRUE(alone == streams[i]) << "stream " << i;  // one seeded, one deferred
      std::mt19937_64 reference = ReferenceStream(seed, ids[i]);
      for (int draw = 0; draw < 700; ++draw) {
        ASSERT_EQ(streams[i](), reference()) << "stream " << i << ", draw " << draw;
      }
    }
  }
  Rng a = MakeRng(3, {1}), b = MakeRng(3, {1}), c = MakeRng(3, {2});
  EXPECT_TRUE(a == b);  // both deferred
  EXPECT_FALSE(a == c);
  a();
  EXPECT_FALSE(a == b);
  b.discard(1);
  EXPECT_TRUE(a == b);
}

TEST(Random, OneElementFillIsStandardNormal) {
  Rng a = MakeRng(5, {1});
  Rng b = MakeRng(5, {1});
  Vec one(1);
  for (int i = 0; i < 100; ++i) {
    FillStandardNormals(a, one);
    EXPECT_EQ(one(0), StandardNormal(b)) << "draw " << i;
  }
}

// The particle filter's stream (both Box-Muller branches, normalised, then the radius), written
// out independently of the implementation: its published figures depend on it draw for draw.
TEST(Random, FillUniformInBallKeepsTheParticleFilterStream) {
  Rng a = MakeRng(7, {2});
  Rng b = MakeRng(7, {2});
  for (const int k : {1, 2, 3, 5}) {
    Vec z(k);
    FillUniformInBall(a, z);
    Vec expected(k);
    for (int i = 0; i < k; i += 2) {
      const double u1 = 1.0 - Uniform(b, 0.0, 1.0);
      const double u2 = Uniform(b, 0.0, 1.0);
      const double radius = std::sqrt(-2.0 * std::log(u1));
      expected(i) = radius * std::cos(2.0 * std::numbers::pi * u2);
      if (i + 1 < k) expected(i + 1) = radius * std::sin(2.0 * std::numbers::pi * u2);
    }
    const double norm_sq = expected.squaredNorm();
    expected *= std::pow(Uniform(b, 0.0, 1.0), 1.0 / k) / std::sqrt(norm_sq);
    for (int i = 0; i < k; ++i) EXPECT_EQ(z(i), expected(i)) << "k " << k << " entry " << i;
  }
}

TEST(Random, SpheresAndBallsHaveTheRightRadii) {
  Rng rng = MakeRng(9, {});
  for (const int k : {1, 2, 3, 7}) {
    Vec z(k);
    double mean_radius_k = 0;  // E[r^k] = 1/2 for uniform in the ball
    constexpr int kDraws = 20000;
    for (int i = 0; i < kDraws; ++i) {
      FillUniformOnSphere(rng, z);
      EXPECT_NEAR(z.norm(), 1.0, 1e-15);
      FillUniformInBall(rng, z);
      ASSERT_LE(z.norm(), 1.0 + 1e-15);
      mean_radius_k += std::pow(z.norm(), k) / kDraws;
    }
    // r^k is uniform on [0, 1]: standard deviation of the mean 1 / sqrt(12 N) = 0.002; 5 sigma.
    EXPECT_NEAR(mean_radius_k, 0.5, 0.01) << "k " << k;
  }
}

TEST(Random, NormalsHaveUnitMoments) {
  Rng rng = MakeRng(11, {});
  Vec z(20001);  // odd: the last deviate is a lone cosine branch
  FillStandardNormals(rng, z);
  const double mean = z.mean();
  const double variance = (z.array() - mean).square().mean();
  // Standard errors 1 / sqrt(N) = 0.007 and sqrt(2 / N) = 0.01; 5 sigma.
  EXPECT_NEAR(mean, 0.0, 0.035);
  EXPECT_NEAR(variance, 1.0, 0.05);
}

TEST(Random, FillSamplersDoNotAllocate) {
  Rng rng = MakeRng(13, {});
  Vec z(6);
  Mat block(3, 4);
  testing::AllocationScope scope;
  for (int i = 0; i < 100; ++i) {
    FillStandardNormals(rng, z);
    FillUniformOnSphere(rng, z);
    FillUniformInBall(rng, z);
    FillStandardNormals(rng, Eigen::Map<Vec>(block.data(), block.size()));
  }
  EXPECT_EQ(scope.count(), 0);
}

}  // namespace
}  // namespace bb
