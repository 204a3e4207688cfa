// Seeded random streams. Each (seed, stream ids...) tuple names one independent stream, so a
// result depends on the seed and on which cell and trial it belongs to, never on which thread ran
// it or in what order.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <string_view>
#include <utility>

#include "bb/core/linalg.h"
#include "bb/core/mersenne_twister.h"

namespace bb {

// std::mt19937_64's engine, draw for draw (mersenne_twister.h).
using Rng = MersenneTwister64;

// A stream for (seed, ids...): the ids are mixed into the seed with SplitMix64, so neighbouring
// ids give unrelated streams. Allocates nothing (a task opens its distractor stream mid-episode).
// The engine is seeded at its first draw (Rng::FromSeedWords), which costs ~2.6 us (the seed
// sequence's chain of dependent steps): a stream nothing draws from costs nothing.
Rng MakeRng(std::uint64_t seed, std::initializer_list<std::uint64_t> stream_ids);

// MakeRng(seed, stream_ids[i]) for each i, seeded now and together (Rng::SeedTogether): the same
// streams, and up to four cost about what one does. For the streams a trial or an episode opens
// and draws from at once.
template <std::size_t K>
std::array<Rng, K> MakeRngs(std::uint64_t seed,
                            const std::array<std::initializer_list<std::uint64_t>, K>& stream_ids) {
  std::array<Rng, K> streams = [&]<std::size_t... I>(std::index_sequence<I...>) {
    return std::array<Rng, K>{MakeRng(seed, stream_ids[I])...};
  }
  (std::make_index_sequence<K>());
  std::array<Rng*, K> engines;
  for (std::size_t i = 0; i < K; ++i) engines[i] = &streams[i];
  Rng::SeedTogether(engines);
  return streams;
}

// Stable 64-bit hash of a string (FNV-1a), to derive stream ids from names.
std::uint64_t StableHash(std::string_view text);

// Uniform on [lo, hi). The distributions are written out rather than taken from <random>: the
// standard leaves their algorithms to the library, and results must be the same with every
// standard library. Inline: the simulators draw several per step.
inline double Uniform(Rng& rng, double lo, double hi) {
  // 53 random bits -> [0, 1).
  const double unit = static_cast<double>(rng() >> 11) * 0x1.0p-53;
  return lo + (hi - lo) * unit;
}

// Normal, sphere and ball samplers. Every normal deviate comes from one Box-Muller transform of two
// Uniform(0, 1) draws (the cosine branch first, then the sine branch).
//
// One N(0, 1): the cosine branch of one pair (the sine branch is discarded).
double StandardNormal(Rng& rng);

// Allocation-free, into the caller's storage: `out` = iid N(0, 1), both branches of each pair
// used (half the uniforms and logarithms of StandardNormal per deviate); a one-element `out` draws
// exactly what StandardNormal draws.
void FillStandardNormals(Rng& rng, Eigen::Ref<Vec> out);
// `out` = uniform on the unit sphere of R^k, k = out.size() >= 1: FillStandardNormals, normalised
// (redrawn in the probability-zero case that the norm underflows).
void FillUniformOnSphere(Rng& rng, Eigen::Ref<Vec> out);
// `out` = uniform in the unit ball of R^k: the direction as FillUniformOnSphere, then the radius
// U^(1/k) from one more uniform.
void FillUniformInBall(Rng& rng, Eigen::Ref<Vec> out);

// The same distributions as new vectors, from the stream every simulated trajectory is drawn
// with (noise generators, initial states): one StandardNormal per coordinate, and for the ball the
// radius drawn before the direction. The Fill versions draw a different (equally distributed)
// sequence; switching the simulators to them would change every published figure.
// Uniform on the unit sphere in R^n (n >= 1).
Vec UniformOnSphere(Rng& rng, int n);
// Uniform in the unit ball in R^n.
Vec UniformInBall(Rng& rng, int n);

}  // namespace bb
