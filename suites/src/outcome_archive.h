// A block's per-slot outcomes as bytes, for the trip from an MPI rank to rank 0.
#pragma once

#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "cell_progress.h"

namespace bb::suites_internal {

// The outcomes of `slots`, each slot owning `width` consecutive entries of `outcomes` (slot s:
// outcomes[s * width .. (s + 1) * width)), in a Boost.Serialization binary archive. Binary
// archives are exact (a double travels as its 8 bytes) but not portable between machines of
// different endianness or type sizes; the ranks of one job run the same build.
template <typename Stats>
std::string EncodeOutcomes(const std::vector<CellProgress<Stats>>& outcomes,
                           std::span<const std::size_t> slots, std::size_t width);

// Reads what EncodeOutcomes wrote for `slots` back into those slots of `outcomes`. Throws
// std::runtime_error on bytes that do not hold exactly those slots.
template <typename Stats>
void DecodeOutcomes(const std::string& bytes, std::span<const std::size_t> slots, std::size_t width,
                    std::vector<CellProgress<Stats>>& outcomes);

}  // namespace bb::suites_internal
