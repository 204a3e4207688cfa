#include "outcome_archive.h"

#include <boost/archive/binary_iarchive.hpp>
#include <boost/archive/binary_oarchive.hpp>
#include <boost/serialization/split_free.hpp>
#include <boost/serialization/string.hpp>
#include <boost/serialization/utility.hpp>
#include <boost/serialization/vector.hpp>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "bb/core/records.h"
#include "bb/core/serialize_fields.h"
#include "bb/core/trial_records.h"
#include "bb/suites/closed_loop_stats.h"
#include "bb/verify/summarize.h"

// Non-intrusive serialize functions for the plain structs of an outcome, found by argument-
// dependent lookup. Every member, in declaration order.
namespace bb {

// std::optional (Boost 1.74's serialization knows only boost::optional): a presence flag, then
// the value. Found by argument-dependent lookup through the value type's namespace (bb).
template <typename Archive, typename T>
void save(Archive& archive, const std::optional<T>& value, unsigned /*version*/) {
  const bool present = value.has_value();
  archive << present;
  if (present) archive << *value;
}

template <typename Archive, typename T>
void load(Archive& archive, std::optional<T>& value, unsigned /*version*/) {
  bool present = false;
  archive >> present;
  if (!present) {
    value.reset();
    return;
  }
  T loaded;
  archive >> loaded;
  value = std::move(loaded);
}

template <typename Archive, typename T>
void serialize(Archive& archive, std::optional<T>& value, unsigned version) {
  boost::serialization::split_free(archive, value, version);
}

template <typename Archive>
void serialize(Archive& archive, MissLocation& miss, unsigned /*version*/) {
  SerializeFields(archive, miss.trial, miss.t, miss.distance, miss.reason);
}

template <typename Archive>
void serialize(Archive& archive, TrialFigures& row, unsigned /*version*/) {
  SerializeFields(archive, row.trial, row.steps, row.has_containment, row.misses,
                  row.inconsistent_steps, row.unresolved_steps, row.diverged_steps,
                  row.max_distance, row.mean_trace, row.rmse, row.ns_mean, row.total_return,
                  row.cost, row.violation_steps, row.shield_interventions);
}

template <typename Archive>
void serialize(Archive& archive, StepFigures& row, unsigned /*version*/) {
  SerializeFields(archive, row.trial, row.t, row.trace, row.distance, row.contained, row.error_norm,
                  row.ns, row.reward, row.cost);
}

template <typename Archive>
void serialize(Archive& archive, CellRecords& records, unsigned /*version*/) {
  SerializeFields(archive, records.state_dim, records.obs_dim, records.trials, records.steps);
}

namespace suites_internal {

template <typename Archive, typename Stats>
void serialize(Archive& archive, CellProgress<Stats>& outcome, unsigned /*version*/) {
  SerializeFields(archive, outcome.stats, outcome.guarantee, outcome.level, outcome.records,
                  outcome.error);
}

// No archive header (library version, type sizes): both ends are the same build.
constexpr unsigned kArchiveFlags = boost::archive::no_header;

template <typename Stats>
std::string EncodeOutcomes(const std::vector<CellProgress<Stats>>& outcomes,
                           std::span<const std::size_t> slots, std::size_t width) {
  std::ostringstream stream(std::ios::binary);
  {
    boost::archive::binary_oarchive archive(stream, kArchiveFlags);
    std::size_t count = slots.size();
    archive << count;
    for (const std::size_t slot : slots) {
      for (std::size_t j = 0; j < width; ++j) archive << outcomes[slot * width + j];
    }
  }
  return std::move(stream).str();
}

template <typename Stats>
void DecodeOutcomes(const std::string& bytes, std::span<const std::size_t> slots, std::size_t width,
                    std::vector<CellProgress<Stats>>& outcomes) {
  std::istringstream stream(bytes, std::ios::binary);
  try {
    boost::archive::binary_iarchive archive(stream, kArchiveFlags);
    std::size_t count = 0;
    archive >> count;
    if (count != slots.size()) {
      throw std::runtime_error("holds " + std::to_string(count) + " slots, expected " +
                               std::to_string(slots.size()));
    }
    for (const std::size_t slot : slots) {
      for (std::size_t j = 0; j < width; ++j) archive >> outcomes[slot * width + j];
    }
  } catch (const boost::archive::archive_exception& e) {
    throw std::runtime_error(std::string("a rank's block outcomes do not decode: ") + e.what());
  }
  if (stream.peek() != std::char_traits<char>::eof()) {
    throw std::runtime_error("a rank's block outcomes have trailing bytes");
  }
}

template std::string EncodeOutcomes(const std::vector<CellProgress<CellAccumulator>>&,
                                    std::span<const std::size_t>, std::size_t);
template std::string EncodeOutcomes(const std::vector<CellProgress<ClosedLoopAccumulator>>&,
                                    std::span<const std::size_t>, std::size_t);
template void DecodeOutcomes(const std::string&, std::span<const std::size_t>, std::size_t,
                             std::vector<CellProgress<CellAccumulator>>&);
template void DecodeOutcomes(const std::string&, std::span<const std::size_t>, std::size_t,
                             std::vector<CellProgress<ClosedLoopAccumulator>>&);

}  // namespace suites_internal
}  // namespace bb
