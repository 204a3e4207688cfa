#include "bb/verify/summarize.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "bb/verify/clopper_pearson.h"

namespace bb {
namespace {

StepRecord Record(int t, double distance, double trace, double squared_error, std::int64_t ns,
                  StepStatus status = StepStatus::kOk) {
  StepRecord r;
  r.t = t;
  r.distance = distance;
  r.contained = distance <= 1.0 + 1e-9;
  r.trace = trace;
  r.squared_error = squared_error;
  r.nanoseconds = ns;
  r.status = status;
  return r;
}

CellLabels Guaranteed() { return {"cv", "uniform", "sm", Guarantee::kGuaranteed, 1.0}; }

TEST(Summarize, HandMadeRecords) {
  const std::vector<StepRecord> records = {
      Record(0, 0.25, 2.0, 1.0, 100),
      Record(1, 1.5, 4.0, 4.0, 300, StepStatus::kInconsistent),
      Record(2, 0.5, 3.0, 0.0, 200, StepStatus::kDegenerate),
      Record(3, 0.75, 7.0, 3.0, 400, StepStatus::kSolverFailed),
  };
  const CellSummary s = Summarize(Guaranteed(), 1, records);
  EXPECT_EQ(s.scenario, "cv");
  EXPECT_EQ(s.noise, "uniform");
  EXPECT_EQ(s.estimator, "sm");
  EXPECT_EQ(s.trials, 1);
  EXPECT_EQ(s.steps, 4);
  EXPECT_EQ(s.misses, 1);
  EXPECT_DOUBLE_EQ(s.containment_rate, 0.75);
  const ProportionInterval ci = ClopperPearson(3, 4);
  EXPECT_DOUBLE_EQ(s.ci_low, ci.low);
  EXPECT_DOUBLE_EQ(s.ci_high, ci.high);
  EXPECT_DOUBLE_EQ(s.max_distance, 1.5);
  EXPECT_DOUBLE_EQ(s.mean_trace, 4.0);
  EXPECT_DOUBLE_EQ(s.max_trace, 7.0);
  EXPECT_DOUBLE_EQ(s.rmse, std::sqrt(8.0 / 4.0));
  EXPECT_EQ(s.inconsistent_steps, 1);
  EXPECT_EQ(s.degenerate_steps, 1);
  EXPECT_EQ(s.solver_failed_steps, 1);
  EXPECT_DOUBLE_EQ(s.ns_median, 250.0);
  EXPECT_DOUBLE_EQ(s.ns_p99, 300.0 + 0.97 * 100.0);  // h = 3 * 0.99 = 2.97
  EXPECT_FALSE(s.guarantee_held);                    // one miss
}

TEST(Summarize, GuaranteeHeldWithoutMisses) {
  const std::vector<StepRecord> records = {Record(0, 0.9, 1, 0, 1), Record(1, 1.0, 1, 0, 1)};
  const CellSummary s = Summarize(Guaranteed(), 1, records);
  EXPECT_EQ(s.misses, 0);
  EXPECT_TRUE(s.guarantee_held);
  EXPECT_EQ(s.ci_high, 1.0);
}

TEST(Summarize, ConfidenceSetsAreJudgedByTheInterval) {
  // 95 contained of 100: the Clopper-Pearson upper end is ~0.9836, so a claimed level 0.9 is
  // consistent with the data and 0.99 is not.
  std::vector<StepRecord> records;
  for (int t = 0; t < 100; ++t) records.push_back(Record(t, t < 95 ? 0.5 : 2.0, 1, 0, 1));
  const double high = ClopperPearson(95, 100).high;
  ASSERT_GT(high, 0.9);
  ASSERT_LT(high, 0.99);
  EXPECT_TRUE(Summarize({"a", "b", "kf", Guarantee::kConfidence, 0.9}, 1, records).guarantee_held);
  EXPECT_FALSE(
      Summarize({"a", "b", "kf", Guarantee::kConfidence, 0.99}, 1, records).guarantee_held);
}

TEST(Summarize, UnknownTruthAndInfiniteDistance) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  constexpr double kInf = std::numeric_limits<double>::infinity();
  std::vector<StepRecord> records = {Record(0, kNaN, 1, kNaN, 5)};
  records[0].contained = true;  // what MakeRecord gives without truth
  CellSummary s = Summarize(Guaranteed(), 1, records);
  EXPECT_EQ(s.misses, 0);
  EXPECT_DOUBLE_EQ(s.max_distance, 0.0);
  EXPECT_TRUE(std::isnan(s.rmse));

  records.push_back(Record(1, kInf, 1, 2.0, 5));
  s = Summarize(Guaranteed(), 1, records);
  EXPECT_EQ(s.misses, 1);
  EXPECT_EQ(s.max_distance, kInf);
  EXPECT_DOUBLE_EQ(s.rmse, std::sqrt(2.0));  // only the step with a truth
}

TEST(Summarize, EmptyCell) {
  const CellSummary s = Summarize(Guaranteed(), 0, {});
  EXPECT_EQ(s.steps, 0);
  EXPECT_EQ(s.containment_rate, 1.0);
  EXPECT_EQ(s.ci_low, 0.0);
  EXPECT_EQ(s.ci_high, 1.0);
  EXPECT_TRUE(std::isnan(s.ns_median));
  EXPECT_TRUE(s.guarantee_held);
}

TEST(CellAccumulator, TrialByTrialEqualsConcatenated) {
  std::vector<StepRecord> a, b;
  for (int t = 0; t < 10; ++t)
    a.push_back(Record(t, 0.1 * t, 0.3 * t + 0.1, 0.7 / (t + 1), 10 * t));
  for (int t = 0; t < 7; ++t) b.push_back(Record(t, 0.2 * t, 0.9 / (t + 1), 0.1 * t, 3 * t));
  CellAccumulator acc;
  acc.AddTrial(a);
  acc.AddTrial(b);
  std::vector<StepRecord> all = a;
  all.insert(all.end(), b.begin(), b.end());
  const CellSummary x = acc.Finish(Guaranteed());
  const CellSummary y = Summarize(Guaranteed(), 2, all);
  EXPECT_EQ(x.trials, 2);
  EXPECT_EQ(x.steps, 17);
  EXPECT_EQ(x.misses, y.misses);
  // Per-trial partial sums vs one running sum: equal up to rounding.
  EXPECT_DOUBLE_EQ(x.mean_trace, y.mean_trace);
  EXPECT_DOUBLE_EQ(x.rmse, y.rmse);
  EXPECT_EQ(x.max_distance, y.max_distance);
  EXPECT_EQ(x.max_trace, y.max_trace);
  EXPECT_EQ(x.ns_median, y.ns_median);
  EXPECT_EQ(x.ns_p99, y.ns_p99);
}

TEST(CellAccumulator, MergingPerTrialAccumulatorsIsBitIdentical) {
  // What the runner does: each trial reduced on its own, merged in trial order.
  std::vector<std::vector<StepRecord>> trials(5);
  for (int k = 0; k < 5; ++k) {
    for (int t = 0; t < 9; ++t) {
      trials[k].push_back(Record(t, 0.37 * t / (k + 1), 0.1 + 1.0 / (3 + t + k), 0.01 * (t ^ k),
                                 7 * t + k, t == k ? StepStatus::kInconsistent : StepStatus::kOk));
    }
  }
  CellAccumulator sequential;
  for (const auto& trial : trials) sequential.AddTrial(trial);
  CellAccumulator merged;
  for (const auto& trial : trials) {
    CellAccumulator one;
    one.AddTrial(trial);
    merged.Merge(one);
  }
  const CellSummary a = sequential.Finish(Guaranteed());
  const CellSummary b = merged.Finish(Guaranteed());
  EXPECT_EQ(a.trials, 5);
  EXPECT_EQ(b.trials, 5);
  EXPECT_EQ(a.steps, b.steps);
  EXPECT_EQ(a.inconsistent_steps, 5);
  EXPECT_EQ(b.inconsistent_steps, 5);
  EXPECT_EQ(a.mean_trace, b.mean_trace);
  EXPECT_EQ(a.rmse, b.rmse);
  EXPECT_EQ(a.max_distance, b.max_distance);
  EXPECT_EQ(a.ns_median, b.ns_median);
  EXPECT_EQ(a.ns_p99, b.ns_p99);
}

TEST(CellAccumulator, StreamingStepsEqualsAddTrialAndRefusesAMixedAccumulator) {
  std::vector<StepRecord> trial;
  for (int t = 0; t < 12; ++t) trial.push_back(Record(t, 0.11 * t, 0.5 + t, 0.02 * t, 40 + t));
  CellAccumulator whole, streamed;
  whole.AddTrial(trial);
  for (const StepRecord& r : trial) streamed.AddStep(r);
  const CellSummary a = whole.Finish(Guaranteed());
  const CellSummary b = streamed.Finish(Guaranteed());
  EXPECT_EQ(b.trials, 1);
  EXPECT_EQ(a.steps, b.steps);
  EXPECT_EQ(a.misses, b.misses);
  EXPECT_EQ(a.mean_trace, b.mean_trace);
  EXPECT_EQ(a.rmse, b.rmse);
  EXPECT_EQ(a.ns_median, b.ns_median);
  EXPECT_EQ(a.first_miss.has_value(), b.first_miss.has_value());
  CellAccumulator two;
  two.AddTrial(trial);
  two.AddTrial(trial);
  EXPECT_THROW(two.AddStep(trial[0]), std::logic_error);
}

StepRecord Unresolved(int t) {
  StepRecord r = Record(t, 3.0, 1, 0, 1);
  r.contained = false;
  r.unresolved = true;
  return r;
}

StepRecord Diverged(int t) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  StepRecord r = Record(t, kNaN, kNaN, kNaN, 1, StepStatus::kDiverged);
  r.contained = false;
  return r;
}

TEST(Summarize, GuaranteedCellFailsOnEveryBrokenPromiseAndSaysWhereFirst) {
  const std::vector<StepRecord> clean = {Record(0, 0.5, 1, 0, 1), Record(1, 0.9, 1, 0, 1)};
  ASSERT_TRUE(Summarize(Guaranteed(), 1, clean).guarantee_held);
  ASSERT_FALSE(Summarize(Guaranteed(), 1, clean).first_miss.has_value());
  struct Case {
    StepRecord bad;
    const char* reason;
  };
  for (const Case& c : {Case{Record(1, 0.5, 1, 0, 1, StepStatus::kInconsistent), "inconsistent"},
                        Case{Unresolved(1), "unresolved"}, Case{Diverged(1), "diverged"},
                        Case{Record(1, 2.0, 1, 0, 1), "miss"}}) {
    SCOPED_TRACE(c.reason);
    const std::vector<StepRecord> records = {Record(0, 0.5, 1, 0, 1), c.bad,
                                             Record(2, 0.5, 1, 0, 1)};
    const CellSummary s = Summarize(Guaranteed(), 1, records);
    EXPECT_FALSE(s.guarantee_held);
    ASSERT_TRUE(s.first_miss.has_value());
    EXPECT_EQ(s.first_miss->reason, c.reason);
    EXPECT_EQ(s.first_miss->trial, 0);
    EXPECT_EQ(s.first_miss->t, 1);
    EXPECT_EQ(s.misses, std::string(c.reason) == "miss" ? 1 : 0);
    EXPECT_EQ(s.unresolved_steps, std::string(c.reason) == "unresolved" ? 1 : 0);
    EXPECT_EQ(s.diverged_steps, std::string(c.reason) == "diverged" ? 1 : 0);
    EXPECT_EQ(s.inconsistent_steps, std::string(c.reason) == "inconsistent" ? 1 : 0);
    // Inconsistent data leaves the set in place: only the others are not contained.
    EXPECT_DOUBLE_EQ(s.containment_rate, std::string(c.reason) == "inconsistent" ? 1.0 : 2.0 / 3.0);
  }
}

TEST(Summarize, AMissComesFirstEvenAfterOtherFailures) {
  const std::vector<StepRecord> records = {Unresolved(0), Diverged(1), Record(2, 1.7, 1, 0, 1)};
  const CellSummary s = Summarize(Guaranteed(), 1, records);
  ASSERT_TRUE(s.first_miss.has_value());
  EXPECT_EQ(s.first_miss->reason, "miss");
  EXPECT_EQ(s.first_miss->t, 2);
  EXPECT_DOUBLE_EQ(s.first_miss->distance, 1.7);
}

TEST(Summarize, ConfidenceSetsCountUnresolvedAndDivergedAsMisses) {
  // 95 contained and 5 unresolved (or diverged) of 100: held at 0.9, not at 0.99, exactly as if
  // the 5 were misses; inconsistent steps do not count for a confidence set.
  for (bool diverged : {false, true}) {
    std::vector<StepRecord> records;
    for (int t = 0; t < 100; ++t) {
      records.push_back(t < 95     ? Record(t, 0.5, 1, 0, 1, StepStatus::kInconsistent)
                        : diverged ? Diverged(t)
                                   : Unresolved(t));
    }
    const CellSummary held = Summarize({"a", "b", "kf", Guarantee::kConfidence, 0.9}, 1, records);
    EXPECT_TRUE(held.guarantee_held);
    EXPECT_EQ(held.misses, 0);
    EXPECT_DOUBLE_EQ(held.containment_rate, 0.95);
    ASSERT_TRUE(held.first_miss.has_value());
    EXPECT_EQ(held.first_miss->reason, diverged ? "diverged" : "unresolved");
    EXPECT_EQ(held.first_miss->t, 95);
    EXPECT_FALSE(
        Summarize({"a", "b", "kf", Guarantee::kConfidence, 0.99}, 1, records).guarantee_held);
  }
}

TEST(Summarize, DivergedStepsHaveNoTraceOrError) {
  const std::vector<StepRecord> records = {Record(0, 0.5, 2.0, 4.0, 1), Diverged(1),
                                           Record(2, 0.5, 4.0, 0.0, 1)};
  const CellSummary s = Summarize(Guaranteed(), 1, records);
  EXPECT_DOUBLE_EQ(s.mean_trace, 3.0);
  EXPECT_DOUBLE_EQ(s.max_trace, 4.0);
  EXPECT_DOUBLE_EQ(s.rmse, std::sqrt(2.0));
  EXPECT_DOUBLE_EQ(s.max_distance, 0.5);
  EXPECT_EQ(s.diverged_steps, 1);
  const CellSummary all = Summarize(Guaranteed(), 1, std::vector<StepRecord>{Diverged(0)});
  EXPECT_TRUE(std::isnan(all.mean_trace));
  EXPECT_TRUE(std::isnan(all.rmse));
}

TEST(CellAccumulator, FirstMissTrialIndexFollowsTheMergeOrder) {
  const std::vector<StepRecord> clean = {Record(0, 0.5, 1, 0, 1), Record(1, 0.5, 1, 0, 1)};
  const std::vector<StepRecord> bad = {Record(0, 0.5, 1, 0, 1), Record(1, 4.0, 1, 0, 1)};
  const std::vector<StepRecord> worse = {Record(0, 9.0, 1, 0, 1)};
  CellAccumulator sequential;
  for (const auto* trial : {&clean, &clean, &bad, &worse}) sequential.AddTrial(*trial);
  // Two halves reduced apart and merged: the second half's trials come after the first's.
  CellAccumulator first_half, second_half;
  first_half.AddTrial(clean);
  first_half.AddTrial(clean);
  second_half.AddTrial(bad);
  second_half.AddTrial(worse);
  first_half.Merge(second_half);
  for (const CellAccumulator* acc : {&sequential, &first_half}) {
    const CellSummary s = acc->Finish(Guaranteed());
    ASSERT_TRUE(s.first_miss.has_value());
    EXPECT_EQ(s.first_miss->trial, 2);
    EXPECT_EQ(s.first_miss->t, 1);
    EXPECT_DOUBLE_EQ(s.first_miss->distance, 4.0);
    EXPECT_EQ(s.first_miss->reason, "miss");
    EXPECT_EQ(s.misses, 2);
  }
}

}  // namespace
}  // namespace bb
