// The cost per outcome of spreading a run over MPI ranks, where rank 0 works alone: a rank
// encodes each (trial, estimator) outcome of its share of a block, and rank 0 decodes every
// other rank's and merges it into its cell, in item order. docs/scaling.md predicts from these
// where adding ranks stops paying. The outcome is a 1000-step trial of fast steps (the soak's),
// whose timing histogram holds 250 distinct nanosecond values:
//   mpi/outcome/encode         a rank: one outcome into bytes
//   mpi/outcome/decode+merge   rank 0: one outcome from bytes, merged into the cell
//   mpi/outcome/merge          rank 0 without MPI: the merge alone, for comparison
#include <benchmark/benchmark.h>

#include <string>
#include <vector>

#include "bb/core/records.h"
#include "bb/verify/summarize.h"
#include "cell_progress.h"
#include "outcome_archive.h"

namespace bb {
namespace {

using Outcome = suites_internal::CellProgress<CellAccumulator>;

std::vector<Outcome> SoakOutcome() {
  std::vector<StepRecord> records(1000);
  for (int t = 0; t < 1000; ++t) {
    StepRecord& r = records[static_cast<std::size_t>(t)];
    r.t = t;
    r.trace = 1.0 + 1e-3 * t;
    r.distance = 0.5 + 0.4 * ((t * 37) % 100) / 100.0;
    r.squared_error = 0.1;
    r.nanoseconds = 150 + (t * 7919) % 250;
  }
  std::vector<Outcome> outcomes(1);
  outcomes[0].stats.AddTrial(records);
  outcomes[0].records.trials.push_back(outcomes[0].stats.AsTrial(0));
  return outcomes;
}

const std::vector<std::size_t> kSlot = {0};

void BM_Encode(benchmark::State& state) {
  const std::vector<Outcome> outcomes = SoakOutcome();
  std::size_t bytes = 0;
  for (auto _ : state) {
    const std::string encoded = suites_internal::EncodeOutcomes(outcomes, kSlot, 1);
    bytes = encoded.size();
    benchmark::DoNotOptimize(encoded.data());
  }
  state.counters["bytes"] = static_cast<double>(bytes);
}
BENCHMARK(BM_Encode)->Name("mpi/outcome/encode");

void BM_DecodeMerge(benchmark::State& state) {
  const std::string encoded = suites_internal::EncodeOutcomes(SoakOutcome(), kSlot, 1);
  std::vector<Outcome> received(1);
  Outcome cell;
  std::size_t index = 0;
  for (auto _ : state) {
    received[0] = Outcome();
    suites_internal::DecodeOutcomes(encoded, kSlot, 1, received);
    suites_internal::MergeItem(cell, received[0], index++, "trial");
    // The cell's rows are freed as the runner does once a cell is stored, so memory stays flat.
    if (cell.records.trials.size() > 4096) cell.records.trials.clear();
  }
}
BENCHMARK(BM_DecodeMerge)->Name("mpi/outcome/decode+merge");

void BM_Merge(benchmark::State& state) {
  const std::vector<Outcome> outcome = SoakOutcome();
  Outcome cell;
  std::size_t index = 0;
  for (auto _ : state) {
    suites_internal::MergeItem(cell, outcome[0], index++, "trial");
    if (cell.records.trials.size() > 4096) cell.records.trials.clear();
  }
}
BENCHMARK(BM_Merge)->Name("mpi/outcome/merge");

}  // namespace
}  // namespace bb
