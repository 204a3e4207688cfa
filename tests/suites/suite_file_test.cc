// The suite-file schema: a good file parses to the expected values; every class of bad key or
// value is an InputError that names the file and the key path.
#include "bb/suites/suite_file.h"

#include <gtest/gtest.h>

#include <regex>

#include "bb/core/error.h"

namespace bb {
namespace {

constexpr const char* kGood = R"(
name: unit
description: a unit-test suite
seed: 9007199254740991
trials: 3
steps: 20
threads: 2
scenarios:
  - name: cv
    type: constant-velocity
    params: {dt: 0.1, accel_bound: 1}
    noise: uniform
    missing_probability: 0.25
  - name: cv
    type: constant-velocity
    noise: {type: truncated-gaussian, params: {sigma: 0.5}}
  - type: scalar
    noise: {type: boundary}
estimators:
  - type: sm-ellipsoid
  - name: kf-90
    type: kf
    params:
      confidence: 0.9
)";

// The message ParseSuite throws, as is.
std::string ErrorAt(const std::string& yaml) {
  try {
    ParseSuite(yaml, "suite.yaml");
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

// The message with its position removed: "suite.yaml:4:7: seed: ..." -> "suite.yaml: seed: ...".
std::string ErrorOf(const std::string& yaml) {
  return std::regex_replace(ErrorAt(yaml), std::regex("^suite\\.yaml:[0-9]+:[0-9]+"), "suite.yaml");
}

// kGood with the first occurrence of `from` replaced by `to`.
std::string Good(const std::string& from, const std::string& to) {
  std::string text = kGood;
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

TEST(ParseSuite, GoodFile) {
  const Suite s = ParseSuite(kGood, "suite.yaml");
  EXPECT_EQ(s.file, "suite.yaml");
  EXPECT_EQ(s.name, "unit");
  EXPECT_EQ(s.description, "a unit-test suite");
  EXPECT_EQ(s.seed, 9007199254740991ULL);
  EXPECT_EQ(s.trials, 3);
  EXPECT_EQ(s.steps, 20);
  ASSERT_TRUE(s.threads.has_value());
  EXPECT_EQ(*s.threads, 2);

  ASSERT_EQ(s.scenarios.size(), 3u);
  EXPECT_EQ(s.scenarios[0].name, "cv");
  EXPECT_EQ(s.scenarios[0].type, "constant-velocity");
  EXPECT_EQ(s.scenarios[0].params, (RawParams{{"dt", "0.1"}, {"accel_bound", "1"}}));
  EXPECT_EQ(s.scenarios[0].noise, "uniform");
  EXPECT_TRUE(s.scenarios[0].noise_params.empty());
  EXPECT_DOUBLE_EQ(s.scenarios[0].missing_probability, 0.25);
  EXPECT_EQ(s.scenarios[0].where, "suite.yaml:9:5: scenarios[0]");
  EXPECT_EQ(s.scenarios[1].noise, "truncated-gaussian");
  EXPECT_EQ(s.scenarios[1].noise_params, (RawParams{{"sigma", "0.5"}}));
  EXPECT_EQ(s.scenarios[1].missing_probability, 0.0);
  EXPECT_EQ(s.scenarios[2].name, "scalar");  // defaults to the type
  EXPECT_EQ(s.scenarios[2].noise, "boundary");

  ASSERT_EQ(s.estimators.size(), 2u);
  EXPECT_EQ(s.estimators[0].name, "sm-ellipsoid");
  EXPECT_TRUE(s.estimators[0].params.empty());
  EXPECT_EQ(s.estimators[1].name, "kf-90");
  EXPECT_EQ(s.estimators[1].params, (RawParams{{"confidence", "0.9"}}));
  EXPECT_EQ(s.estimators[1].where, "suite.yaml:21:5: estimators[1]");
}

TEST(ParseSuite, ThreadsIsOptional) {
  EXPECT_FALSE(ParseSuite(Good("threads: 2\n", ""), "s.yaml").threads.has_value());
}

TEST(ParseSuite, UnknownKeysNameThePathAndTheValidKeys) {
  EXPECT_EQ(ErrorOf(Good("    noise: {type: truncated", "    nosie: {type: truncated")),
            "suite.yaml: scenarios[1].nosie: unknown key (valid: name, type, params, noise, "
            "missing_probability)");
  EXPECT_EQ(ErrorOf(Good("trials: 3", "trails: 3")),
            "suite.yaml: trails: unknown key (valid: name, description, seed, trials, steps, "
            "threads, scenarios, tasks, estimators, policies, record_steps)");
  EXPECT_EQ(ErrorOf(Good("{type: boundary}", "{type: boundary, parms: {}}")),
            "suite.yaml: scenarios[2].noise.parms: unknown key (valid: type, params)");
  EXPECT_EQ(ErrorOf(Good("  - type: sm-ellipsoid", "  - type: sm-ellipsoid\n    label: x")),
            "suite.yaml: estimators[0].label: unknown key (valid: name, type, params)");
}

TEST(ParseSuite, MissingKeys) {
  EXPECT_EQ(ErrorOf(Good("seed: 9007199254740991\n", "")), "suite.yaml: seed: missing (required)");
  EXPECT_EQ(ErrorOf(Good("    noise: uniform\n", "")),
            "suite.yaml: scenarios[0].noise: missing (required)");
  EXPECT_EQ(ErrorOf(Good("  - type: sm-ellipsoid", "  - name: sm")),
            "suite.yaml: estimators[0].type: missing (required)");
  EXPECT_EQ(ErrorOf(Good("{type: boundary}", "{params: {}}")),
            "suite.yaml: scenarios[2].noise.type: missing (required)");
}

TEST(ParseSuite, BadValues) {
  struct Case {
    const char* from;
    const char* to;
    const char* expected;
  };
  const Case cases[] = {
      {"trials: 3", "trials: 0", "suite.yaml: trials: '0' is outside [1, 10000000]"},
      {"trials: 3", "trials: three", "suite.yaml: trials: 'three' is not a whole number"},
      {"trials: 3", "trials: 2.5", "suite.yaml: trials: '2.5' is not a whole number"},
      {"steps: 20", "steps: [20]", "suite.yaml: steps: expected a whole number, got a list"},
      {"steps: 20", "steps:", "suite.yaml: steps: expected a whole number, got nothing"},
      {"threads: 2", "threads: 0", "suite.yaml: threads: '0' is outside [1, 1024]"},
      {"threads: 2", "threads: -3", "suite.yaml: threads: '-3' is outside [1, 1024]"},
      {"seed: 9007199254740991", "seed: -1",
       "suite.yaml: seed: '-1' is outside [0, 9007199254740991]"},
      // The one seed range of the project (kMaxSeed); 2^64 - 1 was accepted here and nowhere else.
      {"seed: 9007199254740991", "seed: 18446744073709551615",
       "suite.yaml: seed: '18446744073709551615' is outside [0, 9007199254740991]"},
      {"seed: 9007199254740991", "seed: 9007199254740992", "suite.yaml: seed: '9007199254740992' "},
      {"name: unit", "name: my suite", "suite.yaml: name: 'my suite' is not a valid name"},
      {"name: unit", "name: ../up", "suite.yaml: name: '../up' is not a valid name"},
      {"missing_probability: 0.25", "missing_probability: 1.5",
       "suite.yaml: scenarios[0].missing_probability: '1.5' is outside [0, 1]"},
      {"missing_probability: 0.25", "missing_probability: .nan",
       "suite.yaml: scenarios[0].missing_probability: '.nan' is not a finite number"},
      {"missing_probability: 0.25", "missing_probability: 1e-400",
       "suite.yaml: scenarios[0].missing_probability: '1e-400' is too close to zero"},
      {"params: {dt: 0.1, accel_bound: 1}", "params: [dt, 0.1]",
       "suite.yaml: scenarios[0].params: expected a mapping, got a list"},
      {"params: {dt: 0.1, accel_bound: 1}", "params: {dt: [0.1]}",
       "suite.yaml: scenarios[0].params.dt: expected a value, got a list"},
      {"confidence: 0.9", "confidence:",
       "suite.yaml: estimators[1].params.confidence: expected "
       "a value, got nothing"},
      {"noise: uniform", "noise: [uniform]",
       "suite.yaml: scenarios[0].noise: expected a noise "
       "generator name or a mapping"},
      {"  - name: cv\n    type: constant-velocity\n    params",
       "  - name: cv\n    type: [constant-velocity]\n    params",
       "suite.yaml: scenarios[0].type: expected a value, got a list"},
  };
  for (const Case& c : cases) {
    const std::string error = ErrorOf(Good(c.from, c.to));
    EXPECT_EQ(error.rfind(c.expected, 0), 0u) << c.to << "\n  got: " << error;
  }
}

TEST(ParseSuite, ListsMustBeNonEmptyLists) {
  const std::string no_estimators =
      std::string(kGood).substr(0, std::string(kGood).find("estimators:")) + "estimators: []\n";
  EXPECT_EQ(ErrorOf(no_estimators),
            "suite.yaml: estimators: expected a non-empty list, got an empty list");
  EXPECT_EQ(ErrorOf(Good("scenarios:\n", "scenarios: 3\nx:\n")).rfind("suite.yaml: x: unknown", 0),
            0u);
}

TEST(ParseSuite, DuplicatesAreErrors) {
  EXPECT_EQ(ErrorOf(Good("trials: 3\n", "trials: 3\ntrials: 4\n")),
            "suite.yaml: trials: duplicate key");
  EXPECT_EQ(ErrorOf(Good("{dt: 0.1, accel_bound: 1}", "{dt: 0.1, dt: 1}")),
            "suite.yaml: scenarios[0].params.dt: duplicate key");
  // Same name and same noise: two rows the table could not tell apart.
  EXPECT_EQ(ErrorOf(Good("{type: truncated-gaussian, params: {sigma: 0.5}}", "uniform"))
                .rfind("suite.yaml: scenarios[1]: another scenario entry is also named 'cv' with "
                       "noise 'uniform'",
                       0),
            0u);
  EXPECT_EQ(ErrorOf(Good("name: kf-90", "name: sm-ellipsoid"))
                .rfind("suite.yaml: estimators[1]: another estimator entry is also named", 0),
            0u);
}

// Found by fuzzing (fuzz/suite_file_fuzz): an entry without a name is labelled by its type, which
// is any text until ValidateSuite looks it up, and the messages that list or repeat labels showed
// it as it was: a type holding a CR or LF split the message over lines. They quote it now.
TEST(ParseSuite, LabelsFromTypesAreQuotedInMessages) {
  constexpr const char* kClosedLoop = R"(name: x
seed: 1
trials: 1
tasks:
  - {type: mountain-hike, noise: uniform}
estimators:
  - type: "sm-el\ripsoid"
  - type: kf
policies:
  - type: greedy
    estimators: [sm-ellipsoid]
)";
  EXPECT_EQ(ErrorOf(kClosedLoop),
            "suite.yaml: policies[0].estimators[0]: no estimator entry is labelled 'sm-ellipsoid' "
            "(labels: kf, 'sm-el\\ripsoid')");
  EXPECT_EQ(ErrorOf(Good("  - type: scalar\n    noise: {type: boundary}\n",
                         "  - type: \"a\\nb\"\n    noise: uniform\n  - type: \"a\\nb\"\n"
                         "    noise: uniform\n"))
                .rfind("suite.yaml: scenarios[3]: another scenario entry is also named 'a\\nb' "
                       "with noise 'uniform'",
                       0),
            0u);
  EXPECT_EQ(ErrorOf(Good("  - type: sm-ellipsoid\n", "  - type: \"\\t\"\n  - type: \"\\t\"\n"))
                .rfind("suite.yaml: estimators[1]: another estimator entry is also named '\\t'", 0),
            0u);
}

TEST(ParseSuite, SyntaxErrorsGiveLineAndColumn) {
  const std::string error = ErrorOf("name: x\nseed: [1, 2\ntrials: 3\n");
  EXPECT_EQ(error.rfind("suite.yaml:", 0), 0u) << error;
  EXPECT_NE(error.find("not valid YAML"), std::string::npos) << error;
  EXPECT_EQ(error.find('\n'), std::string::npos) << "one line: " << error;
}

TEST(ParseSuite, NotAMap) {
  EXPECT_EQ(ErrorOf("").rfind("suite.yaml: expected a mapping with keys name, description", 0), 0u);
  EXPECT_EQ(ErrorOf("- 1\n- 2\n").rfind("suite.yaml: expected a mapping", 0), 0u);
}

// The shape of every YAML reader's messages: "<file>:<line>:<column>: <key>: <what>".
TEST(ParseSuite, MessagesGiveThePositionOfTheValue) {
  EXPECT_EQ(ErrorAt(Good("trials: 3", "trials: 0")),
            "suite.yaml:5:9: trials: '0' is outside [1, 10000000]");
  EXPECT_EQ(ErrorAt(Good("confidence: 0.9", "confidence: [0.9]")),
            "suite.yaml:24:19: estimators[1].params.confidence: expected a value, got a list");
}

TEST(ParseSuite, DeepNestingSaysSo) {
  const std::string error =
      ErrorAt("name: x\ndescription: " + std::string(5000, '[') + std::string(5000, ']') + "\n");
  EXPECT_NE(error.find("not valid YAML: nested too deep"), std::string::npos) << error;
}

// A 10 MB value is quoted as a short excerpt.
TEST(ParseSuite, LongValuesAreQuotedShort) {
  const std::string long_value(std::size_t{10'000'000}, 'u');
  const std::string error = ErrorAt(Good("name: unit", "name: " + long_value));
  EXPECT_LT(error.size(), 150u) << error.substr(0, 300);
  EXPECT_NE(error.find("(10000000 bytes)"), std::string::npos) << error.substr(0, 300);
}

}  // namespace
}  // namespace bb
