// The estimator conformance suite: one value-parameterised GoogleTest suite that checks the
// contract of bb::Estimator (estimators/include/bb/estimators/estimator.h) and the guarantee each
// registered estimator declares, for every name in a Registry. The built-ins run it in
// tests/conformance/builtin_conformance_test.cc; a plugin author runs it on their own registry with
// one line (docs/plugins.md, "Run the conformance suite on your estimator"):
//
//   BB_INSTANTIATE_ESTIMATOR_CONFORMANCE(MyPlugin, MyRegistry());
//
// in a test linked with bb::conformance and GTest::gtest_main.
//
// What is checked, per estimator E (each item is one test, named <Prefix>/<Suite>.<Test>/<E>[_on_
// <scenario>], so a failure says which estimator, which property and which scenario):
//  EstimatorConformance (every estimator)
//   - ApiContract: state/input/obs dimensions match the model; Reset, Predict and Update reject a
//     wrong size (std::invalid_argument) and Update a non-finite observation; after Reset the
//     belief has the model's dimension, is finite and PSD, its guarantee equals the EstimatorInfo's
//     and its level is 1 for kGuaranteed and in [0, 1] for kConfidence; a kGuaranteed belief
//     contains the initial set (centre and the ends of its principal axes), a kConfidence belief's
//     centre lies in it; every step returns a valid StepStatus equal to status(), and never throws
//     (also on data that contradict the bounds).
//   - MissingObservationKeepsThePrediction: UpdateMissing returns kOk and leaves centre and shape
//     bit-identical to the prediction, also several times in a row.
//   - DeterministicForASeed: SetSeed(s) + Reset + the same data, twice on one instance and once on
//     a fresh instance, give bit-identical beliefs and statuses at every step.
//   - ShapeIsFinitePsdAtEveryStep: along every run, after every Update/UpdateMissing and Predict,
//     centre and shape are finite, the shape is symmetric PSD (IsSymmetricPsd, kPsdTol), and the
//     belief's guarantee and level stay those declared.
//   - NoHeapAllocationPerStep: when allocation_free() is true, no Predict/Update/UpdateMissing
//   after
//     Reset allocates (malloc & co. and operator new are counted, bb/conformance/alloc_counter.h;
//     under AddressSanitizer only operator new).
//   These run on a 3-state contract model with box and with ellipsoidal bounds (fed observations
//   that need not respect the bounds) and on every catalog scenario the estimator accepts
//   (simulated with uniform noise and missing observations).
//  EstimatorGuarantee (estimators declaring Guarantee::kGuaranteed), one test per scenario case of
//  envs' catalog (ScenarioCases()), linear and nonlinear:
//   - ZeroMissesUnderWorstCaseNoise: under `boundary` and `vertex` noise (x_0 on the boundary of
//   the
//     initial set) the truth is inside the updated set at every step and inside the predicted set
//     for the next step, in every trial (containment as verify's MakeRecord: normalised distance
//     <= 1 + kContainmentTol), and no step reports kInconsistent (the data are consistent with
//     the bounds by construction: the truth is a common point). Skipped, with the reason, on a
//     nonlinear scenario when the estimator does not accept nonlinear models.
//  EstimatorConfidence (estimators declaring Guarantee::kConfidence), one test per linear case:
//   - ContainmentRateAboveFloor: the containment rate under `uniform` noise is recorded
//     (RecordProperty "containment_rate", with its Clopper-Pearson interval) and must be at least
//     confidence_floor * level.
//   - AneesInsideChiSquareBand: under `truncated-gaussian` noise the average NEES over
//     anees_trials independent trials, at every step, is inside the two-sided chi-square band of
//     N * n degrees of freedom (Bar-Shalom, Li and Kirubarajan 2001, sec. 5.4),
//     Bonferroni-corrected over the steps so the whole check has false-alarm probability
//     anees_alpha for a consistent Gaussian filter. Sigma = shape / chi2_n(level) (the belief is
//     the chi-square ellipsoid at `level`). The estimator is given bounds whose
//     uniform-distribution covariance equals the truncated-Gaussian covariance
//     (TruncatedGaussianCovariance), because the Gaussian built-ins moment-match the uniform
//     distribution on the declared bounds (docs/estimators/kf.md); the truth is simulated on the
//     scenario's own bounds. Then E[NEES_t] = n exactly on a linear model (the filter's covariance
//     is the true error covariance whatever the distribution), and the noise and x_0 are
//     lighter-tailed than Gaussian, so the chi-square band is conservative. ANEES is only
//     meaningful for such a Gaussian estimator: with AneesMode::kAuto the test runs when the level
//     is in (0, 1) and the belief does not depend on SetSeed (a sampling estimator such as pf,
//     whose belief does, is skipped with the reason); kOn forces it, kOff skips it.
//
// Slow estimators (one SDP per step) are kept within the time budget by the options: trials and
// steps with per-estimator overrides, and a time box per test (seconds_per_case) that stops adding
// trials once it is spent, after at least min_trials. The trials that do run are always the same
// prefix of the seeded sequence; the number run is recorded (RecordProperty "trials").
//
// Why the TEST_P bodies live in the library (src/suite.cc) and not in this header: TEST_P defines a
// class and a static registration object, so a header included by two test files would define them
// twice. Parameterised tests may be defined in one translation unit and instantiated in another
// (gtest keys them by suite name and fixture type). A static library member is only linked when
// something references it; the instantiation macro references the parameter generators
// (ContractParams etc.), which are defined in the same object file as the TEST_P bodies, so that
// object, its registrations and (through the checks) the allocation counter are always linked in.
//
// The checks are also plain functions (CheckApiContract, ...): each reports failures with
// EXPECT_* / ADD_FAILURE and skips with GTEST_SKIP, so a test can call one directly, for instance
// under testing::ScopedFakeTestPartResultReporter to show that a broken estimator fails it.
#pragma once

#include <gtest/gtest.h>

#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

#include "bb/core/params.h"
#include "bb/estimators/registry.h"

namespace bb::conformance {

// Whether AneesInsideChiSquareBand applies (see the file comment).
enum class AneesMode {
  kAuto,  // level in (0, 1) and the belief does not depend on SetSeed
  kOn,    // always, for a kConfidence estimator
  kOff,   // never
};

// Per-estimator replacements for fields of ConformanceOptions; unset fields keep the suite's
// value. Overrides for names that are not in the registry are ignored.
struct EstimatorOverrides {
  RawParams params = {};                        // merged into ConformanceOptions::params
  std::optional<int> trials = {};               // ConformanceOptions::trials
  std::optional<int> steps = {};                // ConformanceOptions::steps
  std::optional<double> seconds_per_case = {};  // ConformanceOptions::seconds_per_case
  std::optional<AneesMode> anees = {};          // ConformanceOptions::anees
  // ConformanceOptions::known_failures for this estimator (replaces the suite's).
  std::map<std::string, std::string, std::less<>> known_failures = {};
};

struct ConformanceOptions {
  // Root of every random stream of the suite (trajectories and SetSeed values).
  std::uint64_t seed = 20230723;
  // Estimator parameters for Registry::Create (defaults when empty).
  RawParams params;
  // Steps per trial, for every check except ANEES. 200 steps x 500 trials caught every unsound
  // variant of the held-out list (tests/suites/unsound_variants_test.cc) that Monte Carlo
  // catches at all; the time box below keeps a slow estimator (or a sanitizer build) bounded.
  int steps = 200;
  // Trials per scenario case and noise generator (guarantee) or per case (containment rate).
  int trials = 500;
  // Probability that an observation is missing in simulated trials (exercises UpdateMissing).
  double missing_probability = 0.1;
  // Time box per test for the trial loops: no new trial starts once this many seconds are spent
  // (0: no limit). At least min_trials run regardless. A guarantee test splits it between its two
  // generators.
  double seconds_per_case = 3.0;
  int min_trials = 2;
  // ContainmentRateAboveFloor: rate >= confidence_floor * level. Loose on purpose: uniform noise
  // is lighter-tailed than the Gaussian a confidence level refers to, so a consistent Gaussian
  // estimator covers more than `level`; the floor only catches a set that is far too small.
  double confidence_floor = 0.8;
  // AneesInsideChiSquareBand.
  AneesMode anees = AneesMode::kAuto;
  int anees_trials = 100;
  int anees_steps = 30;
  double anees_sigma = 0.5;   // `sigma` of the truncated-gaussian generator
  double anees_alpha = 0.01;  // family-wise false-alarm probability over all steps
  // Scenario cases (ScenarioCase::label) on which the estimator is known to fail, with the
  // reason: the guarantee test on such a case is skipped with "known failure: <reason>" (so the
  // report shows it), and the contract runs leave the case out. Meant to be set per estimator
  // (EstimatorOverrides) while a documented defect is open, never to hide an unexplained one.
  std::map<std::string, std::string, std::less<>> known_failures;
  // Overrides by estimator name.
  std::map<std::string, EstimatorOverrides, std::less<>> per_estimator;

  // These options with the overrides for `estimator` applied (and per_estimator cleared).
  ConformanceOptions ResolvedFor(std::string_view estimator) const;
  // Ceres-style validation: false and a message naming the field when a value is out of range.
  bool IsValid(std::string* error) const;
};

// A scenario of envs' catalog with the parameters of one case.
struct ScenarioCase {
  std::string label;     // "random-stable/ellipsoid"
  std::string scenario;  // catalog name, for MakeScenario
  RawParams params;
  bool linear = true;  // the model has linear dynamics and observation
};

// Every scenario of envs' Scenarios() with its default parameters; a scenario that declares a
// `noise_shape` choice gets one case per choice (its default first, labelled name/choice), so both
// kinds of bound are covered, and one that declares a `measurement` choice gets one more case per
// other measurement (default noise shape, labelled name/measurement: e.g. pendulum/horizontal and
// pendulum/position, nonlinear observations whose linearisation remainder must be covered).
// Built-ins added to the catalog are picked up automatically.
std::vector<ScenarioCase> ScenarioCases();

// One test's parameter.
struct ConformanceParam {
  const Registry* registry = nullptr;  // must outlive the tests (a function-local static)
  std::string estimator;
  std::optional<ScenarioCase> scenario;  // EstimatorGuarantee and EstimatorConfidence only
  ConformanceOptions options;            // resolved for `estimator`
  std::string name;                      // test-name suffix, unique within one instantiation
};

// The parameters of the three suites for every name of `registry`: ContractParams one per
// estimator; GuaranteeParams one per kGuaranteed estimator and scenario case; ConfidenceParams
// one per kConfidence estimator and linear scenario case. Names are the estimator's with
// characters other than [A-Za-z0-9] replaced by '_', plus "_on_" and the scenario label.
// Throw std::invalid_argument when !options.IsValid().
std::vector<ConformanceParam> ContractParams(const Registry& registry,
                                             const ConformanceOptions& options = {});
std::vector<ConformanceParam> GuaranteeParams(const Registry& registry,
                                              const ConformanceOptions& options = {});
std::vector<ConformanceParam> ConfidenceParams(const Registry& registry,
                                               const ConformanceOptions& options = {});
std::string ParamName(const ::testing::TestParamInfo<ConformanceParam>& info);
void PrintTo(const ConformanceParam& param, std::ostream* os);

// The checks behind the tests (see the file comment). `options` is resolved for the estimator.
void CheckApiContract(const Registry& registry, std::string_view estimator,
                      const ConformanceOptions& options = {});
void CheckMissingObservation(const Registry& registry, std::string_view estimator,
                             const ConformanceOptions& options = {});
void CheckDeterminism(const Registry& registry, std::string_view estimator,
                      const ConformanceOptions& options = {});
void CheckShapes(const Registry& registry, std::string_view estimator,
                 const ConformanceOptions& options = {});
void CheckNoAllocation(const Registry& registry, std::string_view estimator,
                       const ConformanceOptions& options = {});
void CheckGuarantee(const Registry& registry, std::string_view estimator,
                    const ScenarioCase& scenario, const ConformanceOptions& options = {});
void CheckConfidenceRate(const Registry& registry, std::string_view estimator,
                         const ScenarioCase& scenario, const ConformanceOptions& options = {});
void CheckAnees(const Registry& registry, std::string_view estimator, const ScenarioCase& scenario,
                const ConformanceOptions& options = {});

// The fixtures (their TEST_P bodies are in src/suite.cc).
class EstimatorConformance : public ::testing::TestWithParam<ConformanceParam> {};
class EstimatorGuarantee : public ::testing::TestWithParam<ConformanceParam> {};
class EstimatorConfidence : public ::testing::TestWithParam<ConformanceParam> {};

}  // namespace bb::conformance

// Instantiates the whole suite over `registry` (an expression giving a const bb::Registry& that
// outlives the tests, e.g. bb::BuiltinRegistry() or a function returning a static), with test
// names <prefix>/EstimatorConformance.ApiContract/<estimator> etc. Use at namespace scope, once per
// prefix; it brings the three fixture names into the current namespace (gtest instantiates a suite
// by its unqualified name).
#define BB_INSTANTIATE_ESTIMATOR_CONFORMANCE(prefix, registry)        \
  BB_INSTANTIATE_ESTIMATOR_CONFORMANCE_WITH_OPTIONS(prefix, registry, \
                                                    ::bb::conformance::ConformanceOptions{})

// The same with a ConformanceOptions expression (evaluated when gtest registers the tests).
#define BB_INSTANTIATE_ESTIMATOR_CONFORMANCE_WITH_OPTIONS(prefix, registry, options)   \
  using ::bb::conformance::EstimatorConformance;                                       \
  using ::bb::conformance::EstimatorGuarantee;                                         \
  using ::bb::conformance::EstimatorConfidence;                                        \
  INSTANTIATE_TEST_SUITE_P(                                                            \
      prefix, EstimatorConformance,                                                    \
      ::testing::ValuesIn(::bb::conformance::ContractParams((registry), (options))),   \
      ::bb::conformance::ParamName);                                                   \
  INSTANTIATE_TEST_SUITE_P(                                                            \
      prefix, EstimatorGuarantee,                                                      \
      ::testing::ValuesIn(::bb::conformance::GuaranteeParams((registry), (options))),  \
      ::bb::conformance::ParamName);                                                   \
  INSTANTIATE_TEST_SUITE_P(                                                            \
      prefix, EstimatorConfidence,                                                     \
      ::testing::ValuesIn(::bb::conformance::ConfidenceParams((registry), (options))), \
      ::bb::conformance::ParamName)
