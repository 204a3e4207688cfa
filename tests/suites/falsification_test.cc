// Falsification has teeth: it breaks deliberately unsound set-membership filters within its default
// budget, finds nothing above 1 for the sound (guaranteed) estimators of the built-in registry, is
// deterministic, never falls below its generator starts, and its counterexamples replay exactly.
#include "bb/suites/falsification.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "bb/core/error.h"
#include "bb/envs/model_file.h"
#include "bb/suites/data_file_text.h"
#include "bb/suites/trial.h"
#include "unsound_estimators.h"

namespace bb {
namespace {

Registry TestRegistry() {
  Registry registry = BuiltinRegistry();
  RegisterUnsoundEstimators(registry);
  return registry;
}

// The default options, stopping at the first value that breaks the guarantee.
FalsificationOptions StopAtFirstBreak() {
  FalsificationOptions options;
  options.stop_above = 1 + kContainmentTol;
  return options;
}

struct Variant {
  std::string estimator;
  std::string scenario;
};

// Each variant on the scenarios where it is unsound. In 1-D the box and the ellipsoid are the same
// set (box-as-ellipsoid is sound there) and core's strip update is the exact interval
// intersection with lambda = 0 (the (1 - lambda) factor has nothing to scale).
const std::vector<Variant>& UnsoundCases() {
  static const std::vector<Variant> cases = {
      {"unsound-strip", "constant-velocity"},
      {"unsound-strip", "random-stable"},
      {"unsound-box-as-ellipsoid", "constant-velocity"},
      {"unsound-box-as-ellipsoid", "random-stable"},
      {"unsound-shrunk", "constant-velocity"},
      {"unsound-shrunk", "scalar"},
      {"unsound-shrunk", "random-stable"},
  };
  return cases;
}

TEST(Falsify, BreaksEveryUnsoundVariantWithinTheDefaultBudget) {
  const Registry registry = TestRegistry();
  const FalsificationOptions defaults;
  for (const Variant& v : UnsoundCases()) {
    const auto scenario = MakeScenario(v.scenario, {});
    const FalsificationResult r = Falsify(*scenario, registry, v.estimator, {}, StopAtFirstBreak());
    const std::string cell = v.estimator + " on " + v.scenario;
    EXPECT_TRUE(r.guarantee_broken) << cell << ": best " << r.value;
    EXPECT_GT(r.value, 1 + kContainmentTol) << cell;
    EXPECT_LE(r.evaluations, defaults.budget) << cell;
    ASSERT_GE(r.step, 0) << cell;
    ASSERT_EQ(r.trajectory.steps(), defaults.horizon) << cell;
    // The counterexample is admissible: x_0 in the initial set, noise inside its bounds (the
    // decision space guarantees it; checked here on the point that was reported).
    const FalsificationSpace space(*scenario, defaults.horizon);
    EXPECT_LE(scenario->model().initial_set().NormalizedDistance(r.trajectory.states.col(0)),
              1 + kContainmentTol)
        << cell;
    for (int t = 0; t + 1 < defaults.horizon; ++t) {
      EXPECT_LE(scenario->model().process_noise().Gauge(space.ProcessNoise(r.point, t)),
                1 + kContainmentTol);
    }
    for (int t = 0; t < defaults.horizon; ++t) {
      EXPECT_LE(scenario->model().observation_noise().Gauge(space.ObservationNoise(r.point, t)),
                1 + kContainmentTol);
    }
  }
}

TEST(Falsify, APureSearchBreaksThemToo) {
  // Without the generator starts: the search alone (from the cube's centre and random points).
  const Registry registry = TestRegistry();
  for (const Variant& v : std::vector<Variant>{{"unsound-strip", "constant-velocity"},
                                               {"unsound-shrunk", "constant-velocity"},
                                               {"unsound-shrunk", "scalar"},
                                               {"unsound-box-as-ellipsoid", "random-stable"}}) {
    const auto scenario = MakeScenario(v.scenario, {});
    FalsificationOptions options = StopAtFirstBreak();
    options.generator_starts = 0;
    const FalsificationResult r = Falsify(*scenario, registry, v.estimator, {}, options);
    EXPECT_TRUE(r.guarantee_broken) << v.estimator << " on " << v.scenario << ": " << r.value;
    EXPECT_EQ(r.generator_value, -std::numeric_limits<double>::infinity());
  }
}

// The plan for one (estimator, scenario) cell of the soundness sweep: whatever fits in about
// kCellSeconds at the measured cost of a step (the built-ins range from a microsecond,
// sm-ellipsoid, to milliseconds, an SDP per step): the longest horizon of kHorizons at which
// kMinBudget evaluations fit, then as many evaluations as fit (at most the default budget), with
// fewer generator starts when the budget is small. The assertion does not depend on the plan: a
// sound estimator has nothing to find at any budget; the plan only decides how hard it is pushed.
constexpr double kCellSeconds = 0.25;
constexpr int kMinBudget = 8;
constexpr int kHorizons[] = {12, 6, 3, 2};

FalsificationOptions SweepPlan(const Scenario& scenario, const Registry& registry,
                               const std::string& name) {
  constexpr int kProbeHorizon = 2;
  const FalsificationObjective probe(scenario, registry, name, {}, kProbeHorizon);
  const Vec vertex = Vec::Ones(probe.space().dim());
  constexpr int kProbes = 2;
  const auto start = std::chrono::steady_clock::now();
  for (int i = 0; i < kProbes; ++i) probe.Evaluate(vertex);
  const double per_step = std::max(
      1e-9, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() /
                (kProbes * kProbeHorizon));
  FalsificationOptions options;
  for (const int horizon : kHorizons) {
    options.horizon = horizon;
    if (kMinBudget * horizon * per_step <= kCellSeconds) break;
  }
  const double fits = kCellSeconds / (options.horizon * per_step);
  options.budget = static_cast<int>(
      std::clamp(fits, static_cast<double>(kMinBudget), static_cast<double>(options.budget)));
  options.generator_starts = std::min(options.generator_starts, options.budget / 4);
  return options;
}

std::vector<std::string> SweepScenarios() {
  std::vector<std::string> names = {"constant-velocity", "scalar", "random-stable"};
  for (const ScenarioInfo& info : Scenarios()) {
    if (info.name == "pendulum") names.push_back(info.name);
  }
  return names;
}

TEST(Falsify, FindsNothingAboveOneForTheGuaranteedBuiltins) {
  const Registry& registry = BuiltinRegistry();
  int cells = 0;
  for (const std::string& name : registry.names()) {
    const EstimatorInfo& info = registry.Info(name);
    if (info.guarantee != Guarantee::kGuaranteed) continue;
    for (const std::string& scenario_name : SweepScenarios()) {
      const auto scenario = MakeScenario(scenario_name, {});
      if (!scenario->model().is_linear() && !info.accepts_nonlinear) continue;
      FalsificationOptions options = SweepPlan(*scenario, registry, name);
      const bool idle_check = name == "sm-ellipsoid" && scenario->model().is_linear();
      if (idle_check) {
        // The check below needs the whole default search, not the share of it that a loaded
        // machine's timing of the probe allows (under load the plan fell to the minimum budget
        // and found 0.96); at a microsecond per step the full search costs nothing.
        const FalsificationOptions defaults;
        options.budget = std::max(options.budget, defaults.budget);
        options.generator_starts = std::max(options.generator_starts, defaults.generator_starts);
      }
      const FalsificationResult r = Falsify(*scenario, registry, name, {}, options);
      ++cells;
      EXPECT_FALSE(r.guarantee_broken)
          << name << " on " << scenario_name << ": " << r.value << " at step " << r.step
          << " (horizon " << options.horizon << ", budget " << options.budget << ")";
      EXPECT_LE(r.value, 1 + kContainmentTol) << name << " on " << scenario_name;
      EXPECT_GE(r.value, r.generator_value);
      if (idle_check) {
        // The search is not idle: sm-ellipsoid's update touches the truth at a vertex of the
        // data (x_0 on the initial boundary, v_0 on its bound gives distance 1 at t = 0).
        EXPECT_GE(r.value, 1 - 1e-6) << scenario_name;
      }
    }
  }
  EXPECT_GE(cells, 3);  // at least sm-ellipsoid on the three linear scenarios
}

TEST(Falsify, ASoundButUnusualFilterIsNotFlagged) {
  // In 1-D the inscribed ellipsoid of a box is the box: the "unsound" variant is sound there, and
  // the falsifier must not cry wolf.
  const auto scenario = MakeScenario("scalar", {});
  FalsificationOptions options;
  options.budget = 3000;
  const FalsificationResult r =
      Falsify(*scenario, TestRegistry(), "unsound-box-as-ellipsoid", {}, options);
  EXPECT_FALSE(r.guarantee_broken) << r.value;
  EXPECT_LE(r.value, 1 + kContainmentTol);
}

TEST(Falsify, ImprovesOnTheGeneratorStarts) {
  // kf's confidence ellipsoid can be missed by much more than boundary or vertex noise shows.
  const auto scenario = MakeScenario("constant-velocity", {});
  FalsificationOptions options;
  options.budget = 2000;
  const FalsificationResult r = Falsify(*scenario, BuiltinRegistry(), "kf", {}, options);
  EXPECT_EQ(r.guarantee, Guarantee::kConfidence);
  EXPECT_FALSE(r.guarantee_broken);  // a confidence set may miss: nothing is "broken"
  EXPECT_GT(r.value, 2 * r.generator_value);
  EXPECT_EQ(r.evaluations, options.budget);
}

TEST(Falsify, DeterministicForASeed) {
  const auto scenario = MakeScenario("constant-velocity", {});
  FalsificationOptions options;
  options.budget = 1500;
  options.seed = 9;
  const FalsificationResult a = Falsify(*scenario, BuiltinRegistry(), "kf", {}, options);
  const FalsificationResult b = Falsify(*scenario, BuiltinRegistry(), "kf", {}, options);
  EXPECT_EQ(a.value, b.value);
  EXPECT_EQ(a.step, b.step);
  EXPECT_EQ(a.point, b.point);
  EXPECT_EQ(a.evaluations, b.evaluations);
  EXPECT_EQ(a.trajectory.states, b.trajectory.states);
  options.seed = 10;
  const FalsificationResult c = Falsify(*scenario, BuiltinRegistry(), "kf", {}, options);
  EXPECT_NE(a.point, c.point);
}

TEST(Falsify, TheCounterexampleReplaysFromItsDataFile) {
  const Registry registry = TestRegistry();
  const auto scenario = MakeScenario("constant-velocity", {});
  const FalsificationResult r =
      Falsify(*scenario, registry, "unsound-shrunk", {}, StopAtFirstBreak());
  ASSERT_TRUE(r.guarantee_broken);
  const std::filesystem::path path =
      std::filesystem::temp_directory_path() /
      ("bb-falsify-" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "-" +
       std::to_string(std::chrono::steady_clock::now().time_since_epoch().count()) + ".csv");
  {
    std::ofstream out(path);
    out << DataFileText(r.trajectory);
  }
  const Trajectory replayed = ReadDataFile(path.string(), scenario->model());
  std::filesystem::remove(path);
  EXPECT_EQ(replayed.states, r.trajectory.states);
  EXPECT_EQ(replayed.observations, r.trajectory.observations);
  EXPECT_EQ(replayed.inputs, r.trajectory.inputs);
  const FalsificationObjective objective(*scenario, registry, "unsound-shrunk", {},
                                         r.trajectory.steps());
  const FalsificationObjective::Outcome again = objective.Evaluate(replayed);
  EXPECT_EQ(again.value, r.value);
  EXPECT_EQ(again.step, r.step);
}

TEST(Falsify, TheSearchScoreHasNoPlateauAtStepZero) {
  // scalar: x_0 at the upper end of the initial interval and v_0 = -r put the truth on the end of
  // the updated interval, J = 1 at step 0, whatever the later steps do (here zero noise), so J is
  // flat at 1 around such points. The search score leaves step 0 out unless it is a miss, and so
  // sees the later steps.
  const auto scenario = MakeScenario("scalar", {});
  const Registry registry = TestRegistry();
  constexpr int kHorizon = 6;
  const FalsificationObjective sound(*scenario, registry, "sm-ellipsoid", {}, kHorizon);
  Vec z = Vec::Zero(sound.space().dim());
  z(0) = 1;  // x_0 = c_0 + h_0
  z(sound.space().initial_dim() + (kHorizon - 1) * sound.space().process_dim()) = -1;  // v_0 = -r
  const Trajectory data = sound.space().Decode(z);
  const FalsificationObjective::Outcome o = sound.Evaluate(data);
  EXPECT_NEAR(o.value, 1, 1e-9);
  EXPECT_EQ(o.step, 0);
  auto estimator = registry.Create("sm-ellipsoid", scenario->model());
  double later = -1;
  for (const StepRecord& r : RunTrial(*estimator, data, scenario->model().initial_set())) {
    if (r.t > 0) later = std::max(later, r.distance);
  }
  EXPECT_EQ(o.search_value, later);
  EXPECT_LT(o.search_value, 1 - 1e-6);
  // A miss at step 0 counts at its value, and with one step the score is J.
  const FalsificationObjective shrunk(*scenario, registry, "unsound-shrunk", {}, kHorizon);
  const FalsificationObjective::Outcome miss = shrunk.Evaluate(data);
  EXPECT_GT(miss.value, 1 + kContainmentTol);
  EXPECT_EQ(miss.search_value, miss.value);
  const FalsificationObjective one(*scenario, registry, "sm-ellipsoid", {}, 1);
  const FalsificationObjective::Outcome single = one.Evaluate(Vec(Vec::Ones(one.space().dim())));
  EXPECT_EQ(single.search_value, single.value);
}

TEST(Falsify, ADivergingScenarioIsNoInformationNotACrash) {
  // van-der-pol with mu = 100 and dt = 1 overflows on every trajectory: nothing can be judged,
  // an InputError that names the cause (exit status 2 in the CLI), never a std::invalid_argument
  // from a non-finite start.
  const auto scenario = MakeScenario("van-der-pol", {{"mu", "100"}, {"dt", "1"}});
  FalsificationOptions options;
  options.budget = 50;
  try {
    Falsify(*scenario, BuiltinRegistry(), "sm-ellipsoid", {}, options);
    ADD_FAILURE() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("all 50 trajectories of horizon 20 overflowed"),
              std::string::npos)
        << e.what();
  }
  // A horizon short enough to stay finite: a normal search, with the overflowing trajectories
  // (if any) counted.
  options.horizon = 2;
  const FalsificationResult r = Falsify(*scenario, BuiltinRegistry(), "sm-ellipsoid", {}, options);
  EXPECT_EQ(r.evaluations, options.budget);
  EXPECT_LT(r.nan_evaluations, r.evaluations);
  EXPECT_TRUE(std::isfinite(r.value));
}

TEST(Falsify, StartsAreCountedAndCapped) {
  const auto scenario = MakeScenario("scalar", {});
  FalsificationOptions options;
  options.budget = 300;
  FalsificationResult r = Falsify(*scenario, BuiltinRegistry(), "sm-ellipsoid", {}, options);
  EXPECT_EQ(r.starts, 30);  // kAutoStarts: at most a tenth of the budget
  options.budget = 20000;
  options.stop_above = 0;  // stop at the first evaluation above 0: only the starts run
  r = Falsify(*scenario, BuiltinRegistry(), "sm-ellipsoid", {}, options);
  EXPECT_EQ(r.starts, kDefaultStarts);
  options.generator_starts = 7;
  r = Falsify(*scenario, BuiltinRegistry(), "sm-ellipsoid", {}, options);
  EXPECT_EQ(r.starts, 7);
}

TEST(Falsify, BadInput) {
  const auto scenario = MakeScenario("scalar", {});
  EXPECT_THROW(Falsify(*scenario, BuiltinRegistry(), "no-such-filter", {}), InputError);
  EXPECT_THROW(Falsify(*scenario, BuiltinRegistry(), "kf", {{"confidance", "0.9"}}), InputError);
  FalsificationOptions options;
  options.horizon = 0;
  EXPECT_THROW(Falsify(*scenario, BuiltinRegistry(), "kf", {}, options), std::invalid_argument);
  options.horizon = 5;
  options.budget = 0;
  EXPECT_THROW(Falsify(*scenario, BuiltinRegistry(), "kf", {}, options), std::invalid_argument);
  for (const ScenarioInfo& info : Scenarios()) {
    const auto s = MakeScenario(info.name, {});
    if (s->model().is_linear()) continue;
    // A linear-only estimator on a nonlinear scenario: the registry's InputError, not a search.
    EXPECT_THROW(Falsify(*s, BuiltinRegistry(), "kf", {}), InputError) << info.name;
  }
}

}  // namespace
}  // namespace bb
