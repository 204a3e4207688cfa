// A held-out style check of the tools themselves: a list of deliberately unsound variants of the
// set-membership filter (tests/suites/unsound_estimators.h) on every catalog scenario, each of
// which the falsifier and the Monte Carlo trial loop must catch wherever the variant is unsound,
// and the same variants where they change nothing (plus the sound built-ins) as controls that
// must pass. "Caught" by Monte Carlo: a miss, or an inconsistent step (the simulated noise is
// inside the declared bounds, so a guaranteed estimator that calls the data impossible has broken
// its promise too).
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include "bb/core/random.h"
#include "bb/envs/noise.h"
#include "bb/envs/scenario.h"
#include "bb/envs/simulate.h"
#include "bb/suites/falsification.h"
#include "bb/suites/trial.h"
#include "unsound_estimators.h"

namespace bb {
namespace {

struct ScenarioCase {
  std::string label;
  std::string name;
  RawParams params;
};

const std::vector<ScenarioCase>& ScenarioCases() {
  static const std::vector<ScenarioCase> cases = {
      {"constant-velocity", "constant-velocity", {}},
      {"scalar", "scalar", {}},
      {"scalar/ellipsoid", "scalar", {{"noise_shape", "ellipsoid"}}},
      {"random-stable", "random-stable", {}},
      {"random-stable/ellipsoid", "random-stable", {{"noise_shape", "ellipsoid"}}},
      {"pendulum", "pendulum", {}},
      {"pendulum/horizontal", "pendulum", {{"measurement", "horizontal"}}},
      {"pendulum/position", "pendulum", {{"measurement", "position"}}},
      {"van-der-pol", "van-der-pol", {}},
  };
  return cases;
}

bool HasInput(const Scenario& scenario, int steps) {
  for (int t = 0; t < steps; ++t) {
    if (scenario.Input(t).cwiseAbs().maxCoeff() > 0) return true;
  }
  return false;
}

// Where each variant changes the filter (and so is unsound); elsewhere it is the sound filter.
struct VariantCase {
  std::string name;
  std::function<bool(const Scenario&)> unsound;
};

const std::vector<VariantCase>& Variants() {
  static const std::vector<VariantCase> variants = {
      {"unsound-shrunk-1pct", [](const Scenario&) { return true; }},
      {"unsound-shrunk-0.2pct", [](const Scenario&) { return true; }},
      {"unsound-no-process-noise-axis0",
       [](const Scenario& s) { return s.model().process_noise().half_widths()(0) > 0; }},
      {"unsound-half-observation-bound",
       [](const Scenario& s) {
         return s.model().observation_noise().half_widths().maxCoeff() > 0;
       }},
      {"unsound-no-dynamics-remainder",
       [](const Scenario& s) { return s.model().dynamics != nullptr; }},
      {"unsound-no-observation-remainder",
       [](const Scenario& s) { return s.model().observation != nullptr; }},
      {"unsound-ignores-input", [](const Scenario& s) { return HasInput(s, 200); }},
      {"unsound-kf-as-guaranteed", [](const Scenario&) { return true; }},
      {"unsound-box-as-vertex-ellipsoids",
       [](const Scenario& s) {
         return s.model().process_noise().is_box() || s.model().observation_noise().is_box();
       }},
  };
  return variants;
}

// Cells where the variant changes the filter but no tool shows a miss, not even 500 trials x 200
// steps of boundary, vertex and uniform noise (largest distance 0.998): on the pendulum with a
// nonlinear measurement the observation remainder widens every strip by more than the alteration
// takes away, so the sets stay sound in practice. They are left out of both lists.
bool Absorbed(const std::string& variant, const std::string& scenario) {
  const bool nonlinear_measurement =
      scenario == "pendulum/horizontal" || scenario == "pendulum/position";
  if (!nonlinear_measurement) return false;
  return variant == "unsound-no-process-noise-axis0" ||
         variant == "unsound-no-dynamics-remainder" ||
         (variant == "unsound-box-as-vertex-ellipsoids" && scenario == "pendulum/horizontal");
}

Registry TestRegistry() {
  Registry registry = BuiltinRegistry();
  RegisterUnsoundEstimators(registry);
  return registry;
}

// Monte Carlo: kTrials trials of kSteps steps under `boundary` and under `vertex` noise (x_0 on the
// boundary of the initial set), with one observation in ten missing.
constexpr int kTrials = 20;
constexpr int kSteps = 100;

struct MonteCarlo {
  int misses = 0;
  int inconsistent = 0;
  bool caught() const { return misses + inconsistent > 0; }
};

MonteCarlo RunMonteCarlo(const Scenario& scenario, const Registry& registry,
                         const std::string& estimator) {
  MonteCarlo out;
  auto filter = registry.Create(estimator, scenario.model());
  for (const char* generator_name : {"boundary", "vertex"}) {
    const auto generator = MakeNoiseGenerator(generator_name, {});
    for (int trial = 0; trial < kTrials; ++trial) {
      Rng rng = MakeRng(20240501, {StableHash(generator_name), static_cast<std::uint64_t>(trial)});
      const Trajectory data =
          Simulate(scenario, *generator, {.steps = kSteps, .missing_probability = 0.1}, rng);
      for (const StepRecord& r : RunTrial(*filter, data, scenario.model().initial_set())) {
        out.misses += r.contained ? 0 : 1;
        out.inconsistent += r.status == StepStatus::kInconsistent ? 1 : 0;
      }
    }
  }
  return out;
}

struct Verdicts {
  bool falsified = false;
  double value = 0;
  int evaluations = 0;
  MonteCarlo monte_carlo;
};

Verdicts Judge(const Scenario& scenario, const Registry& registry, const std::string& estimator,
               int budget) {
  Verdicts v;
  FalsificationOptions options;
  options.budget = budget;
  options.stop_above = 1 + kContainmentTol;
  const FalsificationResult r = Falsify(scenario, registry, estimator, {}, options);
  v.falsified = r.guarantee_broken;
  v.value = r.value;
  v.evaluations = r.evaluations;
  v.monte_carlo = RunMonteCarlo(scenario, registry, estimator);
  return v;
}

// A sound set has nothing to find at any budget; the controls get a smaller one (a sound
// estimator spends all of it).
constexpr int kControlBudget = 2000;

TEST(UnsoundVariants, TheToolsCatchEveryVariantWhereItIsUnsoundAndPassTheControls) {
  const Registry registry = TestRegistry();
  const auto start = std::chrono::steady_clock::now();
  int unsound = 0, controls = 0, by_falsifier = 0, by_monte_carlo = 0;
  for (const ScenarioCase& c : ScenarioCases()) {
    const auto scenario = MakeScenario(c.name, c.params);
    for (const VariantCase& variant : Variants()) {
      const std::string cell = variant.name + " on " + c.label;
      if (Absorbed(variant.name, c.label)) continue;
      const bool is_unsound = variant.unsound(*scenario);
      const Verdicts v = Judge(*scenario, registry, variant.name,
                               is_unsound ? FalsificationOptions{}.budget : kControlBudget);
      std::printf("%-36s %-24s %-8s falsify %-5s %.6g after %d; MC %d misses, %d inconsistent\n",
                  variant.name.c_str(), c.label.c_str(), is_unsound ? "unsound" : "control",
                  v.falsified ? "yes" : "no", v.value, v.evaluations, v.monte_carlo.misses,
                  v.monte_carlo.inconsistent);
      if (is_unsound) {
        // Caught by at least one tool. Each has blind spots the other covers (measured: the
        // falsifier alone misses the 0.2 % shrink on pendulum/horizontal and the vertex ellipsoids
        // on pendulum/position; these Monte Carlo runs alone miss the dropped position noise on
        // constant-velocity and the dropped dynamics remainder on pendulum).
        ++unsound;
        by_falsifier += v.falsified ? 1 : 0;
        by_monte_carlo += v.monte_carlo.caught() ? 1 : 0;
        EXPECT_TRUE(v.falsified || v.monte_carlo.caught())
            << cell << ": falsifier's best " << v.value << ", Monte Carlo " << v.monte_carlo.misses
            << " misses";
        if (variant.name == "unsound-no-dynamics-remainder" && c.label == "pendulum") {
          // Before the search score left out step 0, this one was missed at every budget.
          EXPECT_TRUE(v.falsified) << cell << ": " << v.value;
        }
      } else {
        ++controls;
        EXPECT_FALSE(v.falsified) << cell << ": " << v.value;
        EXPECT_FALSE(v.monte_carlo.caught()) << cell << ": " << v.monte_carlo.misses << " misses, "
                                             << v.monte_carlo.inconsistent << " inconsistent";
      }
    }
    // The sound built-ins on the same scenario.
    for (const std::string& name : {std::string("sm-ellipsoid"), std::string("sbm")}) {
      // sbm's sets grow without bound on pendulum/position (trace 0.29 at t = 0, 1e304 at t = 80,
      // then non-finite: sound but vacuous, reported degenerate, which Monte Carlo counts as a
      // miss; docs/estimators/sbm.md): a known limitation, left out of the controls.
      if (name == "sbm" && c.label == "pendulum/position") continue;
      const Verdicts v = Judge(*scenario, registry, name, kControlBudget);
      ++controls;
      EXPECT_FALSE(v.falsified) << name << " on " << c.label << ": " << v.value;
      EXPECT_FALSE(v.monte_carlo.caught()) << name << " on " << c.label;
    }
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf(
      "%d unsound cells (%d caught by the falsifier, %d by Monte Carlo), %d controls, %.1f s\n",
      unsound, by_falsifier, by_monte_carlo, controls, seconds);
  EXPECT_GE(unsound, 55);
  EXPECT_GE(by_falsifier, unsound - 2);
  EXPECT_GE(by_monte_carlo, unsound - 2);
}

}  // namespace
}  // namespace bb
