// The containment verdict end to end: a scenario far from the origin is judged as it is at the
// origin while its sets stay resolvable, sets below the floating-point resolution never make a
// cell "held", and non-finite beliefs are diverged steps.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "bb/core/box.h"
#include "bb/core/random.h"
#include "bb/envs/model_file.h"
#include "bb/envs/noise.h"
#include "bb/envs/scenario.h"
#include "bb/envs/simulate.h"
#include "bb/estimators/registry.h"
#include "bb/suites/runner.h"
#include "bb/suites/suite_file.h"
#include "bb/suites/trial.h"
#include "bb/suites/validate.h"
#include "bb/verify/summarize.h"

namespace bb {
namespace {

namespace fs = std::filesystem;

SuiteRun RunSuiteText(const std::string& text) {
  Suite suite = ParseSuite(text, "verdict-test.yaml");
  ValidateSuite(suite, BuiltinRegistry());
  return RunSuite(suite, {.threads = 2});
}

std::string ScalarEntry(const std::string& name, const std::string& extra) {
  return "  - name: " + name +
         "\n    type: scalar\n    noise: boundary\n    params: {a: 1, q: 1e-4, r: 1e-4, "
         "initial_half_width: 1e-4" +
         extra + "}\n";
}

TEST(Verdict, ScalarKalmanFilterAgreesAtZeroAndAtAMillion) {
  // The same 1-D problem at 0 and at 1e6. The old fixed relative resolution (1e-8 |x| = 1e-2 at
  // 1e6, a hundred half-widths) contained every truth at 1e6: rate 1.0000, held yes.
  const SuiteRun run =
      RunSuiteText("name: scalar-shift\nseed: 3\ntrials: 20\nsteps: 100\nscenarios:\n" +
                   ScalarEntry("at-zero", ", initial_center: 0") +
                   ScalarEntry("at-1e6", ", initial_center: 1e6") +
                   "estimators:\n  - {type: kf, params: {confidence: 0.5}}\n");
  ASSERT_EQ(run.cells.size(), 2u);
  const CellSummary& zero = run.cells[0].summary;
  const CellSummary& far = run.cells[1].summary;
  ASSERT_TRUE(run.cells[0].error.empty()) << run.cells[0].error;
  ASSERT_TRUE(run.cells[1].error.empty()) << run.cells[1].error;
  EXPECT_LT(zero.containment_rate, 0.5);
  EXPECT_FALSE(zero.guarantee_held);
  EXPECT_FALSE(far.guarantee_held);
  EXPECT_EQ(far.unresolved_steps, 0);
  // Same noise, same sets up to the rounding at 1e6 (~1e-10, a millionth of a half-width): at
  // most a handful of truths within that of the boundary may flip.
  // Same noise, same sets up to the rounding at 1e6: the resolution there (~1.3e-9) admits truths
  // within 4e-5 of a set's size of its boundary, and boundary noise puts the errors on a lattice,
  // so a few of them flip (15 of 2000 with this seed): the rates agree within 1 %.
  EXPECT_NEAR(far.containment_rate, zero.containment_rate, 0.01);
}

TEST(Verdict, KalmanFilterOnAnExplodingScalarDoesNotHold) {
  // x+ = 100 x: within a few steps the state is so large that the Kalman filter's 1e-4 sets are
  // below its floating-point resolution (there even y = x exactly, the noise being below one ulp,
  // so the truth sits at the centre). The old check's resolution grew with |x| and the filter
  // "held". sm-ellipsoid widens its measurement strips by 1e-13 |y| for the rounding, so its sets
  // stay resolvable (and sound): it holds.
  const SuiteRun run = RunSuiteText(
      "name: scalar-explode\nseed: 4\ntrials: 4\nsteps: 60\nscenarios:\n"
      "  - {name: a100, type: scalar, noise: boundary, params: {a: 100, q: 1e-4, r: 1e-4, "
      "initial_half_width: 1e-4}}\nestimators:\n  - type: kf\n  - type: sm-ellipsoid\n");
  ASSERT_EQ(run.cells.size(), 2u);
  const CellSummary& kf = run.cells[0].summary;
  ASSERT_TRUE(run.cells[0].error.empty()) << run.cells[0].error;
  EXPECT_FALSE(kf.guarantee_held);
  EXPECT_GT(kf.unresolved_steps, kf.steps / 2);
  ASSERT_TRUE(kf.first_miss.has_value());
  EXPECT_EQ(kf.first_miss->reason, "unresolved");
  const CellSummary& sm = run.cells[1].summary;
  ASSERT_TRUE(run.cells[1].error.empty()) << run.cells[1].error;
  EXPECT_TRUE(sm.guarantee_held) << sm.misses << " misses, " << sm.unresolved_steps
                                 << " unresolved";
}

// A trajectory and initial set moved by `offset` (a vector with A offset = offset and C offset
// observed, so the moved trajectory is one of the same model).
struct Shifted {
  Trajectory trajectory;
  Ellipsoid initial_set;
};

Shifted Shift(const Trajectory& trajectory, const SystemModel& model, const Vec& offset) {
  Shifted out{trajectory, model.initial_set()};
  out.trajectory.states.colwise() += offset;
  out.trajectory.observations.colwise() += model.linear.C * offset;
  out.initial_set = Ellipsoid(model.initial_set().center() + offset, model.initial_set().shape());
  return out;
}

TEST(Verdict, ShiftingAScenarioFarFromTheOriginChangesNoVerdict) {
  const Registry& registry = BuiltinRegistry();
  struct Case {
    const char* scenario;
    RawParams params;
    Vec offset;
  };
  const std::vector<Case> cases = {
      // State [px, py, vx, vy]: a shift of the position.
      {"constant-velocity", {}, (Vec(4) << 1e6, -3e6, 0, 0).finished()},
      {"constant-velocity", {}, (Vec(4) << -5e6, 5e6, 0, 0).finished()},
      {"scalar", {{"a", "1"}, {"q", "0.01"}, {"r", "0.01"}}, Vec::Constant(1, 1e6)},
  };
  std::int64_t compared = 0, misses = 0;
  for (const Case& c : cases) {
    const auto scenario = MakeScenario(c.scenario, c.params);
    const SystemModel& model = scenario->model();
    ASSERT_TRUE(((model.linear.A * c.offset - c.offset).array() == 0).all());
    for (const char* noise_name : {"uniform", "boundary", "vertex"}) {
      const auto noise = MakeNoiseGenerator(noise_name, {});
      for (int trial = 0; trial < 6; ++trial) {
        Rng rng = MakeRng(
            9, {StableHash(c.scenario), StableHash(noise_name), static_cast<std::uint64_t>(trial)});
        const Trajectory base = Simulate(*scenario, *noise, {.steps = 60}, rng);
        const Shifted moved = Shift(base, model, c.offset);
        for (const char* estimator : {"sm-ellipsoid", "sbm", "kf", "ukf"}) {
          SCOPED_TRACE(std::string(c.scenario) + " " + noise_name + " " + estimator);
          const auto a = registry.Create(estimator, model, {});
          const auto b = registry.Create(estimator, model, {});
          const std::vector<StepRecord> at_origin = RunTrial(*a, base, model.initial_set());
          const std::vector<StepRecord> far = RunTrial(*b, moved.trajectory, moved.initial_set);
          for (std::size_t t = 0; t < far.size(); ++t) {
            EXPECT_EQ(at_origin[t].contained, far[t].contained)
                << "trial " << trial << " t " << t << ": distance " << at_origin[t].distance
                << " vs " << far[t].distance;
            EXPECT_FALSE(far[t].unresolved);
            ++compared;
            misses += at_origin[t].contained ? 0 : 1;
          }
        }
      }
    }
  }
  // The comparison is not vacuous: the Kalman filters miss under boundary and vertex noise.
  EXPECT_GT(misses, compared / 50);
}

fs::path Example(const char* file) {
  return fs::path(BB_SOURCE_DIR) / "examples" / "constant_velocity" / file;
}

std::int64_t Misses(const std::vector<StepRecord>& records) {
  std::int64_t misses = 0;
  for (const StepRecord& r : records) misses += r.contained ? 0 : 1;
  return misses;
}

TEST(Verdict, TheCartExampleShiftedByFiveMillionKeepsItsMisses) {
  const LinearModel model = ReadModelFile(Example("model.yaml"));
  const Trajectory data = ReadDataFile(Example("data.csv"), model);
  const Shifted moved = Shift(data, model, (Vec(2) << 5e6, 0).finished());
  const Registry& registry = BuiltinRegistry();
  // The 50 % Kalman filter misses 19 of the 40 truths at the origin.
  const auto kf = registry.Create("kf", model, {{"confidence", "0.5"}});
  const auto kf_far = registry.Create("kf", model, {{"confidence", "0.5"}});
  const std::int64_t at_origin = Misses(RunTrial(*kf, data, model.initial_set));
  const std::int64_t far = Misses(RunTrial(*kf_far, moved.trajectory, moved.initial_set));
  EXPECT_EQ(at_origin, 19);
  EXPECT_EQ(far, at_origin);
  // And the guaranteed filter still contains every truth there.
  const auto sm = registry.Create("sm-ellipsoid", model, {});
  EXPECT_EQ(Misses(RunTrial(*sm, moved.trajectory, moved.initial_set)), 0);
}

TEST(Verdict, AHugeInputMovesTheSetAwayFromTheTruth) {
  // u0 = 1e308 puts the centre near 5e305 while the logged truth stays near 0.4: a miss with a
  // huge distance (the old check's resolution overflowed and gave distance 0, contained).
  const LinearModel model = ReadModelFile(Example("model.yaml"));
  Trajectory data = ReadDataFile(Example("data.csv"), model);
  data.inputs(0, 5) = 1e308;
  const auto kf = BuiltinRegistry().Create("kf", model, {});
  const StepRecord r = RunTrial(*kf, data, model.initial_set)[6];
  EXPECT_FALSE(r.contained);
  EXPECT_FALSE(r.unresolved);
  EXPECT_GT(r.distance, 1e100);
  // sm-ellipsoid's set must also cover the rounding there (derivations.md §1), semi-axes near
  // 1e290 whose squares overflow the shape: no finite set is sound at 5e305, and the step says so
  // (diverged, never contained) rather than publishing a tiny one.
  const auto sm = BuiltinRegistry().Create("sm-ellipsoid", model, {});
  const StepRecord s = RunTrial(*sm, data, model.initial_set)[6];
  EXPECT_FALSE(s.contained);
  EXPECT_EQ(s.status, StepStatus::kDiverged);
}

TEST(Verdict, NonFiniteBeliefsAreDivergedAndNeverHeld) {
  // The example model with an initial set whose shape has overflowed (the minimum-trace ellipsoid
  // of a box of half-widths 1e200): the Kalman filters' covariances are infinite at once. Built in
  // memory: the model-file reader refuses such a box by name.
  LinearModel model = ReadModelFile(Example("model.yaml"));
  model.initial_set = Box::Centered(model.initial_set.center(), Vec::Constant(2, 1e200))
                          .MinTraceEnclosingEllipsoid();
  ASSERT_FALSE(AllFinite(model.initial_set.shape()));
  const Trajectory data = ReadDataFile(Example("data.csv"), model);
  for (const char* estimator : {"kf", "ukf"}) {
    const auto e = BuiltinRegistry().Create(estimator, model, {});
    const std::vector<StepRecord> records = RunTrial(*e, data, model.initial_set);
    CellAccumulator acc;
    acc.AddTrial(records);
    const CellSummary s = acc.Finish({"cart", "data", estimator, Guarantee::kConfidence, 0.99});
    EXPECT_GT(s.diverged_steps, 0) << estimator;
    EXPECT_EQ(records[0].status, StepStatus::kDiverged) << estimator;
    EXPECT_FALSE(s.guarantee_held) << estimator;
    EXPECT_FALSE(std::isnan(s.containment_rate));
  }
}

}  // namespace
}  // namespace bb
