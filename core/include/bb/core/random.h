// Seeded random streams. Each (seed, stream ids...) tuple names one independent stream, so a
// result depends on the seed and on which cell and trial it belongs to, never on which thread ran
// it or in what order.
#pragma once

#include <cstdint>
#include <initializer_list>
#include <string_view>

#include "bb/core/linalg.h"
#include "bb/core/mersenne_twister.h"

namespace bb {

// std::mt19937_64's engine, draw for draw (mersenne_twister.h).
using Rng = MersenneTwister64;

// A stream for (seed, ids...): the ids are mixed into the seed with SplitMix64, so neighbouring
// ids give unrelated streams. Allocates nothing (a task opens its distractor stream mid-episode);
// opening a stream costs a few microseconds (the seed sequence's mixing and the engine's state).
Rng MakeRng(std::uint64_t seed, std::initializer_list<std::uint64_t> stream_ids);

// Stable 64-bit hash of a string (FNV-1a), to derive stream ids from names.
std::uint64_t StableHash(std::string_view text);

// Uniform on [lo, hi).
double Uniform(Rng& rng, double lo, double hi);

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
