// Boost.Serialization's `archive & a & b & ...` over a list of members, for the serialize()
// functions of the types an MPI rank sends (the accumulators and their records). A class that
// declares one needs no Boost header: only the translation unit that instantiates it with an
// archive includes Boost's.
#pragma once

namespace bb {

template <typename Archive, typename... Fields>
void SerializeFields(Archive& archive, Fields&... fields) {
  ((archive & fields), ...);
}

}  // namespace bb
