// The runner: determinism across thread counts and block sizes, common random numbers, stream
// independence of other entries, a failing cell that does not stop the run, progress, stopping,
// bounded memory, the first miss and its replay, and the memory estimate.
#include "bb/suites/runner.h"

#include <gtest/gtest.h>
#include <malloc.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <mutex>
#include <numeric>
#include <stdexcept>

#include "bb/envs/scenario.h"
#include "bb/suites/interrupted.h"
#include "bb/suites/memory_estimate.h"
#include "bb/suites/suite_file.h"
#include "bb/suites/suite_report.h"
#include "bb/suites/suite_trial.h"
#include "bb/suites/trial.h"
#include "bb/suites/validate.h"

namespace bb {
namespace {

constexpr const char* kSuite = R"(
name: runner-test
seed: 7
trials: 6
steps: 30
scenarios:
  - name: cv
    type: constant-velocity
    noise: uniform
    missing_probability: 0.2
  - name: cv
    type: constant-velocity
    noise: boundary
  - name: rs
    type: random-stable
    params: {state_dim: 3, obs_dim: 2, seed: 3}
    noise: {type: truncated-gaussian, params: {sigma: 0.5}}
estimators:
  - type: sm-ellipsoid
  - name: kf-a
    type: kf
  - name: kf-b
    type: kf
)";

// Same value, NaN included (summaries of the same data must agree bit for bit).
void ExpectSame(double a, double b, const char* field, const std::string& cell) {
  if (std::isnan(a) && std::isnan(b)) return;
  EXPECT_EQ(a, b) << field << " of " << cell;
}

// Every field except the timings.
void ExpectSameSummary(const CellSummary& a, const CellSummary& b) {
  const std::string cell = a.scenario + "/" + a.noise + "/" + a.estimator;
  EXPECT_EQ(a.scenario, b.scenario);
  EXPECT_EQ(a.noise, b.noise);
  EXPECT_EQ(a.guarantee, b.guarantee) << cell;
  ExpectSame(a.level, b.level, "level", cell);
  EXPECT_EQ(a.trials, b.trials) << cell;
  EXPECT_EQ(a.steps, b.steps) << cell;
  EXPECT_EQ(a.misses, b.misses) << cell;
  ExpectSame(a.containment_rate, b.containment_rate, "containment_rate", cell);
  ExpectSame(a.ci_low, b.ci_low, "ci_low", cell);
  ExpectSame(a.ci_high, b.ci_high, "ci_high", cell);
  ExpectSame(a.max_distance, b.max_distance, "max_distance", cell);
  ExpectSame(a.mean_trace, b.mean_trace, "mean_trace", cell);
  ExpectSame(a.max_trace, b.max_trace, "max_trace", cell);
  ExpectSame(a.rmse, b.rmse, "rmse", cell);
  EXPECT_EQ(a.inconsistent_steps, b.inconsistent_steps) << cell;
  EXPECT_EQ(a.degenerate_steps, b.degenerate_steps) << cell;
  EXPECT_EQ(a.solver_failed_steps, b.solver_failed_steps) << cell;
  EXPECT_EQ(a.diverged_steps, b.diverged_steps) << cell;
  EXPECT_EQ(a.unresolved_steps, b.unresolved_steps) << cell;
  EXPECT_EQ(a.guarantee_held, b.guarantee_held) << cell;
  EXPECT_EQ(a.first_miss.has_value(), b.first_miss.has_value()) << cell;
  if (a.first_miss && b.first_miss) {
    EXPECT_EQ(a.first_miss->trial, b.first_miss->trial) << cell;
    EXPECT_EQ(a.first_miss->t, b.first_miss->t) << cell;
    ExpectSame(a.first_miss->distance, b.first_miss->distance, "first_miss.distance", cell);
    EXPECT_EQ(a.first_miss->reason, b.first_miss->reason) << cell;
  }
}

Suite LoadSuite(const std::string& text, const Registry& registry = BuiltinRegistry()) {
  Suite suite = ParseSuite(text, "runner-test.yaml");
  ValidateSuite(suite, registry);
  return suite;
}

TEST(RunSuite, IdenticalForAnyThreadCount) {
  const Suite suite = LoadSuite(kSuite);
  const SuiteRun one = RunSuite(suite, {.threads = 1});
  const SuiteRun three = RunSuite(suite, {.threads = 3});
  EXPECT_EQ(one.threads, 1);
  EXPECT_EQ(three.threads, 3);
  ASSERT_EQ(one.cells.size(), 9u);
  ASSERT_EQ(three.cells.size(), one.cells.size());
  for (std::size_t i = 0; i < one.cells.size(); ++i) {
    EXPECT_TRUE(one.cells[i].error.empty()) << one.cells[i].error;
    EXPECT_EQ(one.cells[i].cell.scenario, three.cells[i].cell.scenario);
    EXPECT_EQ(one.cells[i].cell.estimator, three.cells[i].cell.estimator);
    ExpectSameSummary(one.cells[i].summary, three.cells[i].summary);
    EXPECT_EQ(one.cells[i].summary.steps, 6 * 30);
  }
}

// Resuming: an entry all of whose cells are given is not run (its cells are taken as given, not
// handed to on_cell_done, and its items count as done from the first progress call); an entry
// with only some of its cells given runs in full; the other cells are those of a run that never
// stopped, with their per-trial rows.
TEST(RunSuite, ResumedEntriesAreNotRunAgain) {
  const Suite suite = LoadSuite(kSuite);  // 3 scenario entries x 3 estimators, 6 trials
  const SuiteRun full = RunSuite(suite, {.threads = 2});
  ASSERT_EQ(full.cells.size(), 9u);
  RunOptions options;
  options.threads = 2;
  for (const std::size_t c : {0u, 1u, 2u, 4u}) options.resumed_cells[c] = full.cells[c];
  options.resumed_cells[0].summary.misses = 12345;  // a marker: taken as given
  std::vector<std::size_t> done_cells;
  options.on_cell_done = [&](const CellResult& cell) {
    done_cells.push_back(static_cast<std::size_t>(cell.cell.scenario * 3 + cell.cell.estimator));
  };
  std::atomic<std::int64_t> first_done{-1};
  options.on_progress = [&](std::int64_t done, std::int64_t total) {
    EXPECT_EQ(total, 18);
    std::int64_t none = -1;
    first_done.compare_exchange_strong(none, done);
  };
  const SuiteRun resumed = RunSuite(suite, options);
  ASSERT_EQ(resumed.cells.size(), 9u);
  EXPECT_EQ(resumed.cells[0].summary.misses, 12345);
  EXPECT_EQ(done_cells, (std::vector<std::size_t>{3, 4, 5, 6, 7, 8}));
  EXPECT_GT(first_done.load(), 6);  // entry 0's 6 trials were done before the first item here
  for (std::size_t c = 1; c < 9; ++c) {
    ExpectSameSummary(resumed.cells[c].summary, full.cells[c].summary);
  }
  for (std::size_t c = 3; c < 9; ++c) {
    EXPECT_EQ(resumed.cells[c].records.trials.size(), 6u) << c;
    EXPECT_EQ(resumed.cells[c].records.trials.back().misses,
              full.cells[c].records.trials.back().misses);
  }
}

TEST(ResolveThreads, OptionOverSuiteOverHardwareAtMostOnePerItem) {
  Suite suite = LoadSuite(kSuite);  // 3 scenario entries x 6 trials = 18 work items
  EXPECT_EQ(ResolveThreads(suite, {.threads = 4}), 4);
  EXPECT_EQ(ResolveThreads(suite, {.threads = 100}), 18);
  suite.threads = 5;
  EXPECT_EQ(ResolveThreads(suite, {}), 5);
  EXPECT_EQ(ResolveThreads(suite, {.threads = 2}), 2);
  suite.threads.reset();
  EXPECT_GE(ResolveThreads(suite, {}), 1);
  EXPECT_EQ(RunSuite(suite, {.threads = 100}).threads, 18);
}

TEST(RunSuite, CellsInTableOrderWithLabels) {
  const Suite suite = LoadSuite(kSuite);
  const SuiteRun run = RunSuite(suite, {.threads = 2});
  const char* estimators[] = {"sm-ellipsoid", "kf-a", "kf-b"};
  for (std::size_t i = 0; i < run.cells.size(); ++i) {
    EXPECT_EQ(run.cells[i].cell.scenario, static_cast<int>(i / 3));
    EXPECT_EQ(run.cells[i].summary.estimator, estimators[i % 3]);
  }
  EXPECT_EQ(run.cells[3].summary.scenario, "cv");
  EXPECT_EQ(run.cells[3].summary.noise, "boundary");
  EXPECT_EQ(run.cells[0].summary.guarantee, Guarantee::kGuaranteed);
  EXPECT_EQ(run.cells[1].summary.guarantee, Guarantee::kConfidence);
  EXPECT_DOUBLE_EQ(run.cells[1].summary.level, 0.99);  // kf's default confidence
}

TEST(RunSuite, EveryEstimatorSeesTheSameData) {
  // kf-a and kf-b are the same estimator: on common random numbers their summaries coincide.
  const SuiteRun run = RunSuite(LoadSuite(kSuite), {.threads = 2});
  for (std::size_t s = 0; s < 3; ++s) {
    ExpectSameSummary(run.cells[s * 3 + 1].summary, run.cells[s * 3 + 2].summary);
  }
}

TEST(RunSuite, ARowDoesNotDependOnTheOtherEntries) {
  // Only the rs entry, listed alone: same numbers as in the full suite.
  std::string alone = kSuite;
  const std::size_t from = alone.find("  - name: cv");
  alone.erase(from, alone.find("  - name: rs") - from);
  const SuiteRun full = RunSuite(LoadSuite(kSuite), {.threads = 1});
  const SuiteRun part = RunSuite(LoadSuite(alone), {.threads = 1});
  ASSERT_EQ(part.cells.size(), 3u);
  for (std::size_t e = 0; e < 3; ++e) {
    ExpectSameSummary(full.cells[6 + e].summary, part.cells[e].summary);
  }
}

TEST(RunSuite, SeedChangesTheData) {
  std::string other = kSuite;
  other.replace(other.find("seed: 7"), 7, "seed: 8");
  const SuiteRun a = RunSuite(LoadSuite(kSuite), {.threads = 1});
  const SuiteRun b = RunSuite(LoadSuite(other), {.threads = 1});
  EXPECT_NE(a.cells[0].summary.rmse, b.cells[0].summary.rmse);
}

TEST(RunSuite, GuaranteedEstimatorNeverMisses) {
  const SuiteRun run = RunSuite(LoadSuite(kSuite), {.threads = 2});
  for (std::size_t s = 0; s < 3; ++s) {
    const CellSummary& sm = run.cells[s * 3].summary;
    EXPECT_EQ(sm.misses, 0) << sm.scenario << "/" << sm.noise;
    EXPECT_TRUE(sm.guarantee_held);
    EXPECT_LE(sm.max_distance, 1.0 + 1e-9);
  }
}

// An estimator whose Predict throws: a bug in a plugin, as the runner sees it.
class ThrowingEstimator final : public Estimator {
 public:
  explicit ThrowingEstimator(const SystemModel& m)
      : Estimator(m.state_dim(), m.input_dim(), m.obs_dim()) {}

 private:
  void DoReset(const Ellipsoid& initial_set) override { belief_.set = initial_set; }
  StepStatus DoPredict(const VecRef&) override { throw std::runtime_error("deliberate failure"); }
  StepStatus DoUpdate(const VecRef&) override { return StepStatus::kOk; }
};

TEST(RunSuite, AFailingCellDoesNotStopTheOthers) {
  Registry registry = BuiltinRegistry();
  EstimatorInfo info;
  info.name = "throws";
  info.description = "throws in Predict";
  info.factory = [](const SystemModel& m, const ParamValues&) -> std::unique_ptr<Estimator> {
    return std::make_unique<ThrowingEstimator>(m);
  };
  registry.Add(std::move(info));
  std::string text = kSuite;
  text += "  - type: throws\n";
  const Suite suite = LoadSuite(text, registry);
  const SuiteRun run = RunSuite(suite, {.threads = 2, .registry = &registry});
  const SuiteRun reference = RunSuite(LoadSuite(kSuite), {.threads = 1});
  ASSERT_EQ(run.cells.size(), 12u);
  for (std::size_t s = 0; s < 3; ++s) {
    EXPECT_EQ(run.cells[s * 4 + 3].error, "trial 0: deliberate failure");
    for (std::size_t e = 0; e < 3; ++e) {
      EXPECT_TRUE(run.cells[s * 4 + e].error.empty());
      ExpectSameSummary(run.cells[s * 4 + e].summary, reference.cells[s * 3 + e].summary);
    }
  }
  // The report carries the error and the estimator's (empty) parameter list.
  const Report report = MakeSuiteReport(suite, run, registry);
  EXPECT_EQ(report.cells[3].error, "trial 0: deliberate failure");
  EXPECT_EQ(report.cells[3].estimator_type, "throws");
}

TEST(MakeSuiteReport, EveryParameterWithItsDefault) {
  const Suite suite = LoadSuite(kSuite);
  const SuiteRun run = RunSuite(suite, {.threads = 1});
  const Report report = MakeSuiteReport(suite, run);
  EXPECT_EQ(report.run.suite_name, "runner-test");
  EXPECT_EQ(report.run.seed, 7u);
  EXPECT_EQ(report.run.trials, 6);
  EXPECT_FALSE(report.run.version.empty());
  ASSERT_EQ(report.cells.size(), 9u);
  const ReportCell& rs_kf = report.cells[7];
  EXPECT_EQ(rs_kf.scenario_type, "random-stable");
  bool found_dim = false;
  for (const ReportParam& p : rs_kf.scenario_params) {
    if (p.name == "state_dim") {
      found_dim = true;
      EXPECT_EQ(p.value, "3");
      EXPECT_EQ(p.type, ParamType::kInt);
    }
  }
  EXPECT_TRUE(found_dim);
  ASSERT_FALSE(rs_kf.noise_params.empty());
  EXPECT_EQ(rs_kf.noise_params[0].name, "sigma");
  bool found_confidence = false;
  for (const ReportParam& p : rs_kf.estimator_params) {
    found_confidence = found_confidence || (p.name == "confidence" && p.value == "0.99");
  }
  EXPECT_TRUE(found_confidence);
}

// The blocks of work items: a trial count that is no multiple of any block size, and thread
// counts whose blocks differ, give the same summaries bit for bit.
TEST(RunSuite, IdenticalAcrossBlockSizes) {
  std::string text = kSuite;
  text.replace(text.find("trials: 6"), 9, "trials: 23");
  const Suite suite = LoadSuite(text);
  const SuiteRun one = RunSuite(suite, {.threads = 1});  // blocks of 4 items
  for (const int threads : {2, 5}) {                     // blocks of 8 and 20 items
    const SuiteRun other = RunSuite(suite, {.threads = threads});
    ASSERT_EQ(other.cells.size(), one.cells.size());
    for (std::size_t i = 0; i < one.cells.size(); ++i) {
      ExpectSameSummary(one.cells[i].summary, other.cells[i].summary);
      EXPECT_EQ(one.cells[i].summary.trials, 23);
    }
  }
}

TEST(RunSuite, ReportsProgressForEveryWorkItem) {
  const Suite suite = LoadSuite(kSuite);  // 3 scenario entries x 6 trials
  std::mutex mutex;
  std::vector<std::int64_t> seen;
  const SuiteRun run =
      RunSuite(suite, {.threads = 3, .on_progress = [&](std::int64_t done, std::int64_t total) {
                         const std::lock_guard<std::mutex> lock(mutex);
                         EXPECT_EQ(total, 18);
                         seen.push_back(done);
                       }});
  std::sort(seen.begin(), seen.end());
  std::vector<std::int64_t> expected(18);
  std::iota(expected.begin(), expected.end(), 1);
  EXPECT_EQ(seen, expected);
}

// Each cell is handed over once its scenario entry's last trial is merged, in table order: for 3
// entries x 6 trials on one thread (blocks of RunBlockItems(1) = 4 items) after items 8, 12, 18.
TEST(RunSuite, ReportsEachCellAsSoonAsItIsDone) {
  const Suite suite = LoadSuite(kSuite);
  ASSERT_EQ(RunBlockItems(1), 4u);
  std::int64_t items_done = 0;
  std::vector<CellResult> reported;
  std::vector<std::int64_t> reported_after;
  RunOptions options;
  options.threads = 1;
  options.on_progress = [&](std::int64_t done, std::int64_t) { items_done = done; };
  options.on_cell_done = [&](const CellResult& cell) {
    reported.push_back(cell);
    reported_after.push_back(items_done);
  };
  const SuiteRun run = RunSuite(suite, options);
  ASSERT_EQ(reported.size(), run.cells.size());
  for (std::size_t i = 0; i < run.cells.size(); ++i) {
    EXPECT_EQ(reported[i].cell.scenario, run.cells[i].cell.scenario);
    EXPECT_EQ(reported[i].cell.estimator, run.cells[i].cell.estimator);
    ExpectSameSummary(reported[i].summary, run.cells[i].summary);
  }
  EXPECT_EQ(reported_after, (std::vector<std::int64_t>{8, 8, 8, 12, 12, 12, 18, 18, 18}));
}

TEST(RunSuite, StopsWhenAsked) {
  const Suite suite = LoadSuite(kSuite);
  std::atomic<int> polls{0};
  for (const int threads : {1, 3}) {
    polls = 0;
    // Stop after a few polls: inside a block, so workers are busy when it comes.
    EXPECT_THROW(
        RunSuite(suite, {.threads = threads, .stop_requested = [&] { return ++polls > 5; }}),
        Interrupted);
  }
  // Inside a long trial, too: one item of 3000 steps is polled every kStopPollSteps steps.
  std::string text = kSuite;
  text.replace(text.find("trials: 6"), 9, "trials: 1");
  text.replace(text.find("steps: 30"), 9, "steps: 3000");
  polls = 0;
  EXPECT_THROW(
      RunSuite(LoadSuite(text), {.threads = 1, .stop_requested = [&] { return ++polls > 2; }}),
      Interrupted);
  EXPECT_LE(polls.load(), 3);
}

// Memory grows with the number of trials only by the cell's per-trial rows (TrialFigures, for
// results.sqlite's `trial` table): before the blocks, every (cell, trial) kept its outcome and its
// timings until the end (for 40 000 trials, about 10 MB at once); now the heap in use while the
// run goes on stays within 1 MB of its size before the run, plus those rows (a vector's capacity
// is at most twice its size). mallinfo2 sees only glibc's heap, which a sanitizer replaces:
// skipped there.
TEST(RunSuite, MemoryDoesNotGrowWithTrials) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "mallinfo2 does not see the sanitizer's allocator";
#else
  const Suite suite = LoadSuite(R"(
name: many-trials
seed: 1
trials: 40000
steps: 1
scenarios:
  - type: scalar
    noise: uniform
estimators:
  - type: kf
)");
  // Small blocks come from the arenas (uordblks), large ones are mapped on their own (hblkhd).
  const auto in_use = [] {
    const struct mallinfo2 info = mallinfo2();
    return info.uordblks + info.hblkhd;
  };
  const std::size_t before = in_use();
  std::size_t peak = before;
  RunSuite(suite, {.threads = 1, .on_progress = [&](std::int64_t, std::int64_t) {
                     peak = std::max(peak, in_use());
                   }});
  const std::size_t trial_rows = std::size_t{2} * 40000 * sizeof(TrialFigures);
  EXPECT_LT(peak, before + (1u << 20) + trial_rows) << "before " << before << ", peak " << peak;
#endif
}

// A failed cell's first miss can be replayed: SimulateSuiteTrial gives the trial's data exactly
// as the run simulated them, and the estimator misses there at the step the run reported.
TEST(RunSuite, FirstMissReplaysExactly) {
  const Suite suite = LoadSuite(kSuite);
  const SuiteRun run = RunSuite(suite, {.threads = 2});
  const CellResult& cell = run.cells[3 + 1];  // cv / boundary / kf-a: misses under boundary noise
  ASSERT_GT(cell.summary.misses, 0);
  ASSERT_TRUE(cell.summary.first_miss.has_value());
  const MissLocation& miss = *cell.summary.first_miss;
  EXPECT_EQ(miss.reason, "miss");
  const ScenarioEntry& entry = suite.scenarios[1];
  const EstimatorEntry& est_entry = suite.estimators[1];
  for (std::int64_t k = 0; k <= miss.trial; ++k) {
    const Trajectory data = SimulateSuiteTrial(suite, 1, k);
    const auto scenario = MakeScenario(entry.type, entry.params);
    const auto estimator = BuiltinRegistry().Create(est_entry.type, scenario->model(), {});
    estimator->SetSeed(SuiteEstimatorSeed(suite, entry, est_entry, k));
    const std::vector<StepRecord> records =
        RunTrial(*estimator, data, scenario->model().initial_set());
    int first = -1;
    for (const StepRecord& r : records) {
      if (!r.contained) {
        first = r.t;
        break;
      }
    }
    if (k < miss.trial) {
      EXPECT_EQ(first, -1) << "trial " << k << " misses before the reported first miss";
    } else {
      EXPECT_EQ(first, miss.t);
      EXPECT_EQ(records[static_cast<std::size_t>(miss.t)].distance, miss.distance);
    }
  }
  // The guaranteed estimator never misses, so it has no first miss.
  EXPECT_FALSE(run.cells[3].summary.first_miss.has_value());
}

TEST(ReplayCommand, QuotesEveryWordThatNeedsIt) {
  const std::string command =
      ReplayCommand({.scenario = "scalar",
                     .scenario_params = {{"a", "0.5"}},
                     .data = "my results/replays/cell-1-trial-2.csv",
                     .estimator = "sbm",
                     .estimator_params = {{"gain", "fixed"}, {"gain_matrix", "0.5;0.1"}}});
  EXPECT_EQ(command,
            "beliefbench estimate --scenario scalar --scenario-param a=0.5 --data 'my "
            "results/replays/cell-1-trial-2.csv' --estimator sbm --param gain=fixed --param "
            "'gain_matrix=0.5;0.1' --out out.csv");
}

TEST(EstimateRunMemory, GrowsWithThreadsAndStepsNotTrials) {
  const Suite suite = LoadSuite(kSuite);  // 3 scenario entries x 3 estimators, 6 trials x 30 steps
  const std::uint64_t base = EstimateRunMemory(suite, 2, BuiltinRegistry()).bytes;
  // More trials add only their per-trial rows (results.sqlite's trial table, twice their size):
  // the records stream into bounded accumulators.
  Suite more_trials = suite;
  more_trials.trials *= 1000;
  const std::uint64_t trial_rows = 2 * 9 * (6000 - 6) * sizeof(TrialFigures);
  EXPECT_EQ(EstimateRunMemory(more_trials, 2, BuiltinRegistry()).bytes, base + trial_rows);
  // Recorded trials add their step rows: 9 cells x 2 trials x 30 steps.
  Suite recorded = suite;
  recorded.record_steps = 2;
  EXPECT_EQ(EstimateRunMemory(recorded, 2, BuiltinRegistry()).bytes,
            base + 2 * 9 * 2 * 30 * sizeof(StepFigures));
  Suite more_steps = suite;
  more_steps.steps *= 1000;
  EXPECT_GT(EstimateRunMemory(more_steps, 2, BuiltinRegistry()).bytes, base + 30000ull * 8 * 5);
  EXPECT_GT(EstimateRunMemory(suite, 8, BuiltinRegistry()).bytes, base);
  EXPECT_GT(base, kBaseBytes);
  EXPECT_EQ(FormatBytes(512), "512 B");
  EXPECT_EQ(FormatBytes(3ull << 30), "3 GB");
  EXPECT_EQ(FormatBytes(1536ull << 20), "1.5 GB");
}

TEST(AvailableMemory, ReadsTheSystem) {
  const std::optional<std::uint64_t> available = AvailableMemory();
  ASSERT_TRUE(available.has_value());  // Linux: /proc/meminfo
  EXPECT_GT(*available, 0u);
}

}  // namespace
}  // namespace bb
