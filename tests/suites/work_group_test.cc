// The pieces of a run spread over MPI ranks that need no MPI: the share of a block each rank
// runs, the block outcomes' exact round trip through bytes, and a build without MPI refusing to
// be started as several processes. The ranks themselves are tested end to end (cli_test,
// MpiRanksTest).
#include "bb/suites/work_group.h"

#include <gtest/gtest.h>
#include <stdlib.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <limits>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "bb/core/error.h"
#include "bb/core/records.h"
#include "bb/suites/closed_loop_stats.h"
#include "bb/verify/summarize.h"
#include "block_runner.h"
#include "outcome_archive.h"

namespace bb {
namespace {

using suites_internal::CellProgress;
using suites_internal::DecodeOutcomes;
using suites_internal::EncodeOutcomes;
using suites_internal::SlotsOfRank;

TEST(SlotsOfRank, TheRanksShareEverySlotOnceAndEvenly) {
  for (const std::size_t count : {0u, 1u, 7u, 16u}) {
    for (const int ranks : {1, 2, 3, 5}) {
      std::multiset<std::size_t> seen;
      for (int rank = 0; rank < ranks; ++rank) {
        const std::vector<std::size_t> slots = SlotsOfRank(count, rank, ranks);
        EXPECT_LE(slots.size(), count / static_cast<std::size_t>(ranks) + 1);
        seen.insert(slots.begin(), slots.end());
      }
      ASSERT_EQ(seen.size(), count);
      std::size_t expected = 0;
      for (const std::size_t slot : seen) EXPECT_EQ(slot, expected++);
    }
  }
}

// A trial's records with every kind of step the accumulator tells apart: misses, an inconsistent
// step, an undefined distance, diverged, and timings in the exact and the binned histogram ranges.
std::vector<StepRecord> VariedTrial(int salt) {
  std::vector<StepRecord> records;
  for (int t = 0; t < 40; ++t) {
    StepRecord r;
    r.t = t;
    r.trace = 0.5 + 0.01 * t + 1e-3 * salt;
    r.distance = 0.1 * (t % 13) + 0.0123 * salt;
    r.contained = r.distance <= 1;
    r.squared_error = 1.0 / (t + 1 + salt);
    r.nanoseconds = t % 3 == 0 ? 100 + t : 5000 + 977 * t;
    if (t == 5 + salt) r.status = StepStatus::kInconsistent;
    if (t == 17) r.distance = std::numeric_limits<double>::quiet_NaN();
    if (t == 31 && salt == 1) {
      r.status = StepStatus::kDiverged;
      r.trace = std::numeric_limits<double>::infinity();
    }
    records.push_back(r);
  }
  return records;
}

CellProgress<CellAccumulator> OpenLoopOutcome(int salt) {
  CellProgress<CellAccumulator> outcome;
  const std::vector<StepRecord> records = VariedTrial(salt);
  outcome.stats.AddTrial(records);
  outcome.guarantee = salt % 2 == 0 ? Guarantee::kGuaranteed : Guarantee::kConfidence;
  outcome.level = salt % 2 == 0 ? 1.0 : 0.99;
  outcome.records.state_dim = 4;
  outcome.records.obs_dim = 2;
  outcome.records.trials.push_back(outcome.stats.AsTrial(salt));
  for (const StepRecord& r : records) outcome.records.steps.push_back(MakeStepFigures(r, salt));
  if (salt == 2) outcome.error = "estimator: a failure message\twith a tab";
  return outcome;
}

// Everything two outcomes hold, through the figures they produce.
void ExpectSame(const CellProgress<CellAccumulator>& a, const CellProgress<CellAccumulator>& b) {
  const CellLabels labels{"s", "n", "e", a.guarantee, a.level};
  const CellSummary sa = a.stats.Finish(labels);
  const CellSummary sb = b.stats.Finish(labels);
  EXPECT_EQ(sa.steps, sb.steps);
  EXPECT_EQ(sa.trials, sb.trials);
  EXPECT_EQ(sa.unresolved_steps, sb.unresolved_steps);
  EXPECT_EQ(sa.guarantee_held, sb.guarantee_held);
  EXPECT_EQ(sa.misses, sb.misses);
  EXPECT_EQ(sa.inconsistent_steps, sb.inconsistent_steps);
  EXPECT_EQ(sa.diverged_steps, sb.diverged_steps);
  EXPECT_EQ(std::bit_cast<std::uint64_t>(sa.max_distance),
            std::bit_cast<std::uint64_t>(sb.max_distance));
  EXPECT_EQ(std::bit_cast<std::uint64_t>(sa.mean_trace),
            std::bit_cast<std::uint64_t>(sb.mean_trace));
  EXPECT_EQ(std::bit_cast<std::uint64_t>(sa.rmse), std::bit_cast<std::uint64_t>(sb.rmse));
  EXPECT_EQ(sa.ns_median, sb.ns_median);
  EXPECT_EQ(sa.ns_p99, sb.ns_p99);
  ASSERT_EQ(sa.first_miss.has_value(), sb.first_miss.has_value());
  if (sa.first_miss) {
    EXPECT_EQ(sa.first_miss->trial, sb.first_miss->trial);
    EXPECT_EQ(sa.first_miss->t, sb.first_miss->t);
    EXPECT_EQ(sa.first_miss->reason, sb.first_miss->reason);
  }
  EXPECT_EQ(a.guarantee, b.guarantee);
  EXPECT_EQ(a.level, b.level);
  EXPECT_EQ(a.error, b.error);
  EXPECT_EQ(a.records.state_dim, b.records.state_dim);
  ASSERT_EQ(a.records.trials.size(), b.records.trials.size());
  ASSERT_EQ(a.records.steps.size(), b.records.steps.size());
  for (std::size_t i = 0; i < a.records.steps.size(); ++i) {
    const StepFigures& x = a.records.steps[i];
    const StepFigures& y = b.records.steps[i];
    EXPECT_EQ(x.t, y.t);
    EXPECT_EQ(x.contained, y.contained);
    EXPECT_EQ(std::bit_cast<std::uint64_t>(x.distance), std::bit_cast<std::uint64_t>(y.distance));
    EXPECT_EQ(std::bit_cast<std::uint64_t>(x.trace), std::bit_cast<std::uint64_t>(y.trace));
  }
  EXPECT_EQ(a.records.trials[0].misses, b.records.trials[0].misses);
  EXPECT_EQ(std::bit_cast<std::uint64_t>(a.records.trials[0].rmse),
            std::bit_cast<std::uint64_t>(b.records.trials[0].rmse));
}

TEST(OutcomeArchive, OpenLoopOutcomesComeBackExactly) {
  // 4 slots of width 2; the slots of "rank 1 of 2" (1 and 3) travel.
  const std::size_t width = 2;
  std::vector<CellProgress<CellAccumulator>> sent(4 * width);
  for (std::size_t i = 0; i < sent.size(); ++i) sent[i] = OpenLoopOutcome(static_cast<int>(i % 4));
  const std::vector<std::size_t> slots = {1, 3};
  const std::string bytes = EncodeOutcomes(sent, slots, width);
  std::vector<CellProgress<CellAccumulator>> received(4 * width);
  DecodeOutcomes(bytes, slots, width, received);
  for (const std::size_t slot : slots) {
    for (std::size_t j = 0; j < width; ++j) {
      ExpectSame(sent[slot * width + j], received[slot * width + j]);
    }
  }
  // The other slots are left alone.
  EXPECT_EQ(received[0].stats.steps(), 0);
  // Merging the received outcomes equals merging the sent ones.
  CellAccumulator a;
  CellAccumulator b;
  for (const std::size_t slot : slots) {
    a.Merge(sent[slot * width].stats);
    b.Merge(received[slot * width].stats);
  }
  const CellLabels labels{"s", "n", "e", Guarantee::kGuaranteed, 1.0};
  EXPECT_EQ(a.Finish(labels).misses, b.Finish(labels).misses);
  EXPECT_EQ(a.Finish(labels).first_miss->trial, b.Finish(labels).first_miss->trial);
}

TEST(OutcomeArchive, ClosedLoopOutcomesComeBackExactly) {
  std::vector<CellProgress<ClosedLoopAccumulator>> sent(2);
  ClosedLoopSummary episode;
  episode.steps = 12;
  episode.total_reward = -3.25;
  episode.total_cost = 0.5;
  episode.violation_steps = 2;
  CellAccumulator containment;
  containment.AddTrial(VariedTrial(1));
  sent[1].stats.AddEpisode(episode, containment);
  sent[1].records.trials.push_back(sent[1].stats.AsEpisode(0, true));
  const std::vector<std::size_t> slots = {1};
  std::vector<CellProgress<ClosedLoopAccumulator>> received(2);
  DecodeOutcomes(EncodeOutcomes(sent, slots, 1), slots, 1, received);
  const CellLabels labels{"task", "noise", "kf", Guarantee::kConfidence, 0.99};
  const ClosedLoopCellSummary a = sent[1].stats.Finish(labels, "greedy", true);
  const ClosedLoopCellSummary b = received[1].stats.Finish(labels, "greedy", true);
  EXPECT_EQ(a.episodes, b.episodes);
  EXPECT_EQ(a.return_mean, b.return_mean);
  EXPECT_EQ(a.cost_mean, b.cost_mean);
  EXPECT_EQ(a.containment.misses, b.containment.misses);
  EXPECT_EQ(a.containment.max_distance, b.containment.max_distance);
  EXPECT_EQ(received[1].records.trials.at(0).total_return, -3.25);
}

// What a rank sends per (item, estimator) decides where the ranks stop scaling (docs/scaling.md):
// a 1000-step trial whose steps take 150-400 ns (the exact histogram range) must not cost the
// 8 KB of that range's array.
TEST(OutcomeArchive, AFastTrialsOutcomeIsSmall) {
  std::vector<StepRecord> records(1000);
  for (int t = 0; t < 1000; ++t) {
    records[static_cast<std::size_t>(t)].t = t;
    records[static_cast<std::size_t>(t)].nanoseconds = 150 + (t * 7919) % 250;
  }
  std::vector<CellProgress<CellAccumulator>> outcomes(1);
  outcomes[0].stats.AddTrial(records);
  outcomes[0].records.trials.push_back(outcomes[0].stats.AsTrial(0));
  const std::vector<std::size_t> slots = {0};
  const std::string bytes = EncodeOutcomes(outcomes, slots, 1);
  std::cout << "one 1000-step outcome: " << bytes.size() << " bytes\n";
  // 250 distinct timings as (int, int64) pairs, plus the counters and the trial's row.
  EXPECT_LT(bytes.size(), 4500u);
  std::vector<CellProgress<CellAccumulator>> back(1);
  DecodeOutcomes(bytes, slots, 1, back);
  const CellLabels labels{"s", "n", "e", Guarantee::kGuaranteed, 1.0};
  EXPECT_EQ(back[0].stats.Finish(labels).ns_median, outcomes[0].stats.Finish(labels).ns_median);
  EXPECT_EQ(back[0].stats.Finish(labels).ns_p99, outcomes[0].stats.Finish(labels).ns_p99);
}

TEST(OutcomeArchive, BytesOfOtherSlotsAreRefused) {
  std::vector<CellProgress<CellAccumulator>> outcomes(3);
  const std::vector<std::size_t> two = {0, 2};
  const std::vector<std::size_t> one = {1};
  const std::string bytes = EncodeOutcomes(outcomes, two, 1);
  EXPECT_THROW(DecodeOutcomes(bytes, one, 1, outcomes), std::runtime_error);
  EXPECT_THROW(DecodeOutcomes(bytes + "x", two, 1, outcomes), std::runtime_error);
  EXPECT_THROW(DecodeOutcomes(bytes.substr(0, bytes.size() / 2), two, 1, outcomes),
               std::runtime_error);
}

TEST(WorkGroup, ABuildWithoutMpiRefusesToBeStartedAsSeveralProcesses) {
  if (HasMpi()) GTEST_SKIP() << "this build has MPI: MpiRanksTest covers the launched case";
  ::setenv("OMPI_COMM_WORLD_SIZE", "2", 1);
  try {
    JoinLaunchedWorkGroup();
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("built without MPI"), std::string::npos) << e.what();
  }
  ::setenv("OMPI_COMM_WORLD_SIZE", "1", 1);
  EXPECT_EQ(JoinLaunchedWorkGroup(), nullptr);  // one process: nothing to spread
  ::unsetenv("OMPI_COMM_WORLD_SIZE");
  EXPECT_EQ(JoinLaunchedWorkGroup(), nullptr);
}

}  // namespace
}  // namespace bb
