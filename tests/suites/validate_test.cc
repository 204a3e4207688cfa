// Suite validation against the registries, and the checked-in suites/default.yaml.
#include "bb/suites/validate.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <regex>

#include "bb/core/error.h"
#include "bb/suites/suite_file.h"

namespace bb {
namespace {

constexpr const char* kSuite = R"(
name: unit
seed: 1
trials: 2
steps: 5
scenarios:
  - type: constant-velocity
    params: {dt: 0.1}
    noise: {type: truncated-gaussian, params: {sigma: 0.5}}
estimators:
  - type: sm-ellipsoid
  - type: kf
    params: {confidence: 0.9}
)";

std::string ErrorOf(const std::string& from, const std::string& to) {
  std::string text = kSuite;
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  text.replace(at, from.size(), to);
  try {
    ValidateSuite(ParseSuite(text, "suite.yaml"));
  } catch (const InputError& e) {
    // The entry's position ("suite.yaml:9:5: scenarios[0]") is checked by the schema's tests.
    return std::regex_replace(e.what(), std::regex("^suite\\.yaml:[0-9]+:[0-9]+"), "suite.yaml");
  }
  return "(no error)";
}

bool StartsWith(const std::string& text, const std::string& prefix) {
  return text.rfind(prefix, 0) == 0;
}

TEST(ValidateSuite, GoodSuitePasses) {
  EXPECT_NO_THROW(ValidateSuite(ParseSuite(kSuite, "suite.yaml")));
}

TEST(ValidateSuite, UnknownNamesListTheValidOnes) {
  std::string e = ErrorOf("type: constant-velocity", "type: constant-velocityy");
  EXPECT_TRUE(StartsWith(e,
                         "suite.yaml: scenarios[0].type: unknown scenario 'constant-velocityy' "
                         "(valid: constant-velocity, random-stable, scalar, pendulum, "
                         "van-der-pol, sparse-grid)"))
      << e;
  e = ErrorOf("type: truncated-gaussian", "type: gaussian");
  EXPECT_TRUE(StartsWith(e,
                         "suite.yaml: scenarios[0].noise: unknown noise generator 'gaussian' "
                         "(valid: uniform, boundary"))
      << e;
  e = ErrorOf("type: kf", "type: kff");
  EXPECT_TRUE(StartsWith(e, "suite.yaml: estimators[1].type: unknown estimator 'kff' (valid: "))
      << e;
  EXPECT_NE(e.find("kf"), std::string::npos);
  EXPECT_NE(e.find("sm-ellipsoid"), std::string::npos);
}

TEST(ValidateSuite, ParametersAreCheckedAgainstTheirSpecs) {
  std::string e = ErrorOf("{dt: 0.1}", "{dtt: 0.1}");
  EXPECT_TRUE(StartsWith(e, "suite.yaml: scenarios[0].params: unknown parameter 'dtt' (valid: dt"))
      << e;
  e = ErrorOf("{dt: 0.1}", "{dt: -1}");
  EXPECT_TRUE(StartsWith(e, "suite.yaml: scenarios[0].params: dt: '-1' is outside")) << e;
  e = ErrorOf("{sigma: 0.5}", "{sigma: abc}");
  EXPECT_TRUE(StartsWith(e, "suite.yaml: scenarios[0].noise.params: sigma: 'abc' is not a number"))
      << e;
  e = ErrorOf("{confidence: 0.9}", "{confidence: 2}");
  EXPECT_TRUE(StartsWith(e, "suite.yaml: estimators[1].params: confidence: '2' is outside")) << e;
  e = ErrorOf("{confidence: 0.9}", "{confidance: 0.9}");
  EXPECT_TRUE(StartsWith(e, "suite.yaml: estimators[1].params: unknown parameter 'confidance'"))
      << e;
}

// A subnormal value validates like any number (it was "stod", with its prefix doubled); a value
// the estimator refuses is named once.
TEST(ValidateSuite, SubnormalValuesAreNumbers) {
  EXPECT_EQ(
      ErrorOf("{confidence: 0.9}", "{confidence: 0.9}\n  - type: pf\n    params: {floor: 1e-320}"),
      "(no error)");
  EXPECT_EQ(ErrorOf("{dt: 0.1}", "{dt: 0.1, accel_bound: 1e-320}"), "(no error)");
  const std::string e =
      ErrorOf("{confidence: 0.9}", "{confidence: 0.9}\n  - type: sbm\n    params: {eta: 1e-320}");
  EXPECT_TRUE(StartsWith(e,
                         "suite.yaml: estimators[2] on scenarios[0]: estimator sbm: eta: 1e-320 "
                         "is neither 0"))
      << e;
  EXPECT_EQ(e.find("suite.yaml", 1), std::string::npos) << "prefix doubled: " << e;
}

TEST(ValidateSuite, LinearOnlyEstimatorOnANonlinearScenarioNamesBothEntries) {
  const std::string e = ErrorOf("  - type: constant-velocity\n    params: {dt: 0.1}",
                                "  - type: pendulum\n    params: {dt: 0.05}");
  EXPECT_TRUE(StartsWith(e,
                         "suite.yaml: estimators[1] on scenarios[0]: estimator kf: needs a "
                         "linear model"))
      << e;
}

TEST(ValidateSuite, DefaultSuiteIsValid) {
  const Suite suite = ReadSuiteFile(BB_SOURCE_DIR "/suites/default.yaml");
  EXPECT_EQ(suite.name, "default");
  EXPECT_GE(suite.scenarios.size(), 6u);
  ASSERT_EQ(suite.estimators.size(), 2u);
  EXPECT_EQ(suite.estimators[0].type, "sm-ellipsoid");
  EXPECT_EQ(suite.estimators[1].type, "kf");
}

TEST(ValidateSuite, EveryCheckedInSuiteIsValid) {
  int suites = 0;
  for (const auto& entry : std::filesystem::directory_iterator(BB_SOURCE_DIR "/suites")) {
    if (entry.path().extension() != ".yaml") continue;
    ++suites;
    // Suites name their policy files relative to the repository root, as `run` takes them.
    const std::filesystem::path before = std::filesystem::current_path();
    std::filesystem::current_path(BB_SOURCE_DIR);
    EXPECT_NO_THROW(ValidateSuite(ReadSuiteFile(entry.path().string()))) << entry.path();
    std::filesystem::current_path(before);
  }
  EXPECT_GE(suites, 7);  // default, family, nonlinear, scaling, closed-loop, shield, policies
}

TEST(ReadSuiteFile, MissingFileNamesIt) {
  try {
    ReadSuiteFile("/nonexistent/suite.yaml");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_TRUE(StartsWith(e.what(), "/nonexistent/suite.yaml: no such file")) << e.what();
  }
}

}  // namespace
}  // namespace bb
