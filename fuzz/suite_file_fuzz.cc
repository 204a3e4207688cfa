// libFuzzer target: the suite file's schema (ParseSuite, bb/suites/suite_file.h). The names in an
// accepted suite are not looked up here (ValidateSuite does that against the registries, which
// link every estimator); what the schema promises is checked: the kind of suite, the ranges of
// the numbers, unique and valid labels, policy filters that name existing entries.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <set>
#include <string>
#include <utility>

#include "bb/core/number_text.h"
#include "bb/suites/suite_file.h"
#include "fuzz_check.h"

namespace {

bool ValidLabel(const std::string& label) {
  return !label.empty() && label.size() <= 64 &&
         std::all_of(label.begin(), label.end(), [](char c) {
           return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                  c == '.' || c == '_' || c == '-' || c == '+';
         });
}

void CheckSuite(const bb::Suite& suite) {
  using bb::fuzz::Check;
  Check(suite.file == bb::fuzz::kWhere, "file is not the name given");
  Check(ValidLabel(suite.name), "the suite's name is not a valid label");
  Check(suite.seed <= bb::kMaxSeed, "seed above kMaxSeed");
  Check(suite.trials >= 1 && suite.trials <= bb::kMaxTrials, "trials out of range");
  Check(suite.steps >= 1 && suite.steps <= bb::kMaxSteps, "steps out of range");
  Check(!suite.threads || (*suite.threads >= 1 && *suite.threads <= bb::kMaxThreads),
        "threads out of range");
  Check(suite.record_steps >= 0 && suite.record_steps <= suite.trials,
        "record_steps outside [0, trials]");
  Check(suite.scenarios.empty() != suite.tasks.empty(), "not exactly one of scenarios, tasks");
  Check(suite.tasks.empty() == suite.policies.empty(), "policies without tasks or the reverse");
  Check(!suite.estimators.empty(), "no estimators");

  std::set<std::pair<std::string, std::string>> rows;
  for (const bb::ScenarioEntry& s : suite.scenarios) {
    Check(s.missing_probability >= 0 && s.missing_probability <= 1,
          "missing_probability outside [0, 1]");
    Check(rows.emplace(s.name, s.noise).second, "two scenario rows share name and noise");
  }
  std::set<std::string> task_labels;
  for (const bb::TaskEntry& t : suite.tasks) {
    Check(rows.emplace(t.name, t.noise).second, "two task rows share name and noise");
    task_labels.insert(t.name);
  }
  std::set<std::string> estimator_labels;
  for (const bb::EstimatorEntry& e : suite.estimators) {
    Check(estimator_labels.insert(e.name).second, "two estimators share a name");
  }
  for (const bb::PolicyEntry& p : suite.policies) {
    for (const std::string& label : p.tasks) {
      Check(task_labels.count(label) == 1, "a policy's task filter names no task");
    }
    for (const std::string& label : p.estimators) {
      Check(estimator_labels.count(label) == 1, "a policy's estimator filter names no estimator");
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = bb::fuzz::Text(data, size);
  bb::fuzz::AcceptsOrRejectsCleanly([&] { CheckSuite(bb::ParseSuite(text, bb::fuzz::kWhere)); });
  return 0;
}
