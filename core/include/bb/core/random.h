// Seeded random streams. Each (seed, stream ids...) tuple names one independent stream, so a
// result depends on the seed and on which cell and trial it belongs to, never on which thread ran
// it or in what order.
#pragma once

#include <cstdint>
#include <initializer_list>
#include <random>

#include "bb/core/linalg.h"

namespace bb {

using Rng = std::mt19937_64;

// A stream for (seed, ids...): the ids are mixed into the seed with SplitMix64, so neighbouring
// ids give unrelated streams.
Rng MakeRng(std::uint64_t seed, std::initializer_list<std::uint64_t> stream_ids);

// Stable 64-bit hash of a string (FNV-1a), to derive stream ids from names.
std::uint64_t StableHash(std::string_view text);

// Uniform on [lo, hi).
double Uniform(Rng& rng, double lo, double hi);
double StandardNormal(Rng& rng);
// Uniform on the unit sphere in R^n (n >= 1).
Vec UniformOnSphere(Rng& rng, int n);
// Uniform in the unit ball in R^n.
Vec UniformInBall(Rng& rng, int n);

}  // namespace bb
