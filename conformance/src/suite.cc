// The TEST_P bodies of the conformance suite and the parameter generators the instantiation macro
// calls. They share this object file on purpose: the macro's reference to a generator is what
// makes the linker take this member of the static library, and with it the TEST_P registrations
// (see estimator_conformance.h).
#include <fmt/format.h>

#include <set>
#include <stdexcept>

#include "bb/conformance/estimator_conformance.h"
#include "runs.h"

namespace bb::conformance {
namespace {

ConformanceOptions Checked(std::string_view estimator, const ConformanceOptions& options) {
  ConformanceOptions resolved = options.ResolvedFor(estimator);
  std::string error;
  if (!options.IsValid(&error) || !resolved.IsValid(&error)) {
    throw std::invalid_argument(
        fmt::format("bb::conformance options for {}: {}", estimator, error));
  }
  return resolved;
}

// Makes every name unique within one instantiation (gtest requires it): "a-b" and "a_b" both
// sanitise to "a_b"; the second becomes "a_b_2".
void Uniquify(std::vector<ConformanceParam>& params) {
  std::set<std::string> taken;
  for (ConformanceParam& p : params) {
    std::string name = p.name;
    for (int k = 2; !taken.insert(name).second; ++k) name = fmt::format("{}_{}", p.name, k);
    p.name = name;
  }
}

std::vector<ConformanceParam> ScenarioParams(const Registry& registry,
                                             const ConformanceOptions& options,
                                             Guarantee guarantee) {
  std::vector<ConformanceParam> out;
  const std::vector<ScenarioCase> cases = ScenarioCases();
  for (const std::string& name : registry.names()) {
    if (registry.Info(name).guarantee != guarantee) continue;
    const ConformanceOptions resolved = Checked(name, options);
    for (const ScenarioCase& c : cases) {
      // Confidence sets are checked on linear scenarios only; guaranteed ones on all (a nonlinear
      // case of a linear-only estimator is a test that skips and says why).
      if (guarantee == Guarantee::kConfidence && !c.linear) continue;
      out.push_back({&registry, name, c, resolved,
                     internal::Sanitize(name) + "_on_" + internal::Sanitize(c.label)});
    }
  }
  Uniquify(out);
  return out;
}

}  // namespace

std::vector<ConformanceParam> ContractParams(const Registry& registry,
                                             const ConformanceOptions& options) {
  std::vector<ConformanceParam> out;
  for (const std::string& name : registry.names()) {
    out.push_back(
        {&registry, name, std::nullopt, Checked(name, options), internal::Sanitize(name)});
  }
  Uniquify(out);
  return out;
}

std::vector<ConformanceParam> GuaranteeParams(const Registry& registry,
                                              const ConformanceOptions& options) {
  return ScenarioParams(registry, options, Guarantee::kGuaranteed);
}

std::vector<ConformanceParam> ConfidenceParams(const Registry& registry,
                                               const ConformanceOptions& options) {
  return ScenarioParams(registry, options, Guarantee::kConfidence);
}

std::string ParamName(const ::testing::TestParamInfo<ConformanceParam>& info) {
  return info.param.name;
}

void PrintTo(const ConformanceParam& param, std::ostream* os) {
  *os << param.estimator;
  if (param.scenario) *os << " on " << param.scenario->label;
}

// A registry without guaranteed (or without confidence) estimators instantiates a suite with no
// parameters; that is not an error.
GTEST_ALLOW_UNINSTANTIATED_PARAMETERIZED_TEST(EstimatorConformance);
GTEST_ALLOW_UNINSTANTIATED_PARAMETERIZED_TEST(EstimatorGuarantee);
GTEST_ALLOW_UNINSTANTIATED_PARAMETERIZED_TEST(EstimatorConfidence);

TEST_P(EstimatorConformance, ApiContract) {
  CheckApiContract(*GetParam().registry, GetParam().estimator, GetParam().options);
}

TEST_P(EstimatorConformance, MissingObservationKeepsThePrediction) {
  CheckMissingObservation(*GetParam().registry, GetParam().estimator, GetParam().options);
}

TEST_P(EstimatorConformance, DeterministicForASeed) {
  CheckDeterminism(*GetParam().registry, GetParam().estimator, GetParam().options);
}

TEST_P(EstimatorConformance, ShapeIsFinitePsdAtEveryStep) {
  CheckShapes(*GetParam().registry, GetParam().estimator, GetParam().options);
}

TEST_P(EstimatorConformance, NoHeapAllocationPerStep) {
  CheckNoAllocation(*GetParam().registry, GetParam().estimator, GetParam().options);
}

TEST_P(EstimatorGuarantee, ZeroMissesUnderWorstCaseNoise) {
  CheckGuarantee(*GetParam().registry, GetParam().estimator, *GetParam().scenario,
                 GetParam().options);
}

TEST_P(EstimatorConfidence, ContainmentRateAboveFloor) {
  CheckConfidenceRate(*GetParam().registry, GetParam().estimator, *GetParam().scenario,
                      GetParam().options);
}

TEST_P(EstimatorConfidence, AneesInsideChiSquareBand) {
  CheckAnees(*GetParam().registry, GetParam().estimator, *GetParam().scenario, GetParam().options);
}

}  // namespace bb::conformance
