#include "bb/suites/suite_file.h"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <set>
#include <utility>

#include "bb/core/error.h"
#include "bb/core/quote.h"
#include "bb/yaml/strict_yaml.h"

namespace bb {
namespace {

// Whether two filter lists (empty: every label) admit a common label.
bool Overlap(const std::vector<std::string>& a, const std::vector<std::string>& b) {
  if (a.empty() || b.empty()) return true;
  return std::any_of(a.begin(), a.end(), [&](const std::string& x) {
    return std::find(b.begin(), b.end(), x) != b.end();
  });
}

using yaml::JoinKey;
using YamlFields = yaml::StrictReader;

// [A-Za-z0-9._+-], 1 to 64 characters: labels that are safe in tables, CSV and folder names.
bool IsLabel(const std::string& text) {
  return !text.empty() && text.size() <= 64 && std::all_of(text.begin(), text.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' ||
           c == '_' || c == '-' || c == '+';
  });
}

std::string Label(const YamlFields& fields, const YAML::Node& node, const std::string& path) {
  std::string text = fields.Text(node, path);
  if (!IsLabel(text)) {
    fields.Fail(
        node, path,
        fmt::format("{} is not a valid name (1 to 64 of A-Z a-z 0-9 . _ - +)", QuoteExcerpt(text)));
  }
  return text;
}

// A label in a message: as it is when it is a valid name, else quoted. An entry without a name is
// labelled by its type, which is any text until ValidateSuite looks it up.
std::string ShownLabel(const std::string& label) {
  return IsLabel(label) ? label : QuoteExcerpt(label);
}

const std::vector<std::string> kTopKeys = {"name",       "description", "seed",        "trials",
                                           "steps",      "threads",     "scenarios",   "tasks",
                                           "estimators", "policies",    "record_steps"};
const std::vector<std::string> kScenarioKeys = {"name", "type", "params", "noise",
                                                "missing_probability"};
const std::vector<std::string> kNoiseKeys = {"type", "params"};
const std::vector<std::string> kEstimatorKeys = {"name", "type", "params"};
const std::vector<std::string> kTaskKeys = {"name", "type", "params", "noise"};
const std::vector<std::string> kPolicyKeys = {"name",   "type",  "params",
                                              "shield", "tasks", "estimators"};

YAML::Node List(const YamlFields& fields, const YAML::Node& node, const std::string& path) {
  if (!node.IsSequence() || node.size() == 0) {
    fields.Fail(node, path,
                fmt::format("expected a non-empty list, got {}",
                            node.IsSequence() ? "an empty list" : yaml::Describe(node)));
  }
  return node;
}

// `noise: NAME` or `noise: {type: NAME, params: {...}}`.
void ParseNoise(const YamlFields& fields, const YAML::Node& noise, const std::string& path,
                std::string& name, RawParams& params) {
  if (noise.IsMap()) {
    fields.Keys(noise, path, kNoiseKeys, {"type"});
    name = fields.Text(noise["type"], JoinKey(path, "type"));
    params = fields.TextMap(noise["params"], JoinKey(path, "params"));
  } else if (noise.IsScalar()) {
    name = noise.Scalar();
  } else {
    fields.Fail(noise, path,
                "expected a noise generator name or a mapping {type: NAME, params: {...}}");
  }
}

ScenarioEntry ParseScenario(const YamlFields& fields, const YAML::Node& node,
                            const std::string& path) {
  fields.Keys(node, path, kScenarioKeys, {"type", "noise"});
  ScenarioEntry entry;
  entry.where = fields.Where(node, path);
  entry.type = fields.Text(node["type"], JoinKey(path, "type"));
  entry.name = node["name"] ? Label(fields, node["name"], JoinKey(path, "name")) : entry.type;
  entry.params = fields.TextMap(node["params"], JoinKey(path, "params"));
  ParseNoise(fields, node["noise"], JoinKey(path, "noise"), entry.noise, entry.noise_params);
  if (node["missing_probability"]) {
    entry.missing_probability =
        fields.Number(node["missing_probability"], JoinKey(path, "missing_probability"), 0, 1);
  }
  return entry;
}

EstimatorEntry ParseEstimator(const YamlFields& fields, const YAML::Node& node,
                              const std::string& path) {
  fields.Keys(node, path, kEstimatorKeys, {"type"});
  EstimatorEntry entry;
  entry.where = fields.Where(node, path);
  entry.type = fields.Text(node["type"], JoinKey(path, "type"));
  // The baseline without an estimator is labelled after what its policy reads.
  const std::string default_name = entry.type == kNoEstimator ? "observation" : entry.type;
  entry.name = node["name"] ? Label(fields, node["name"], JoinKey(path, "name")) : default_name;
  entry.params = fields.TextMap(node["params"], JoinKey(path, "params"));
  return entry;
}

TaskEntry ParseTask(const YamlFields& fields, const YAML::Node& node, const std::string& path) {
  fields.Keys(node, path, kTaskKeys, {"type", "noise"});
  TaskEntry entry;
  entry.where = fields.Where(node, path);
  entry.type = fields.Text(node["type"], JoinKey(path, "type"));
  entry.name = node["name"] ? Label(fields, node["name"], JoinKey(path, "name")) : entry.type;
  entry.params = fields.TextMap(node["params"], JoinKey(path, "params"));
  ParseNoise(fields, node["noise"], JoinKey(path, "noise"), entry.noise, entry.noise_params);
  return entry;
}

// A non-empty list of labels, each one of `known` (the labels of the suite's entries of `kind`).
std::vector<std::string> LabelList(const YamlFields& fields, const YAML::Node& node,
                                   const std::string& path, const std::set<std::string>& known,
                                   const char* kind) {
  if (!node.IsSequence() || node.size() == 0) {
    fields.Fail(node, path,
                fmt::format("expected a non-empty list of {} labels, got {}", kind,
                            node.IsSequence() ? "an empty list" : yaml::Describe(node)));
  }
  std::vector<std::string> labels;
  for (std::size_t i = 0; i < node.size(); ++i) {
    const std::string item_path = fmt::format("{}[{}]", path, i);
    const std::string label = fields.Text(node[i], item_path);
    if (known.count(label) == 0) {
      std::vector<std::string> shown;
      shown.reserve(known.size());
      for (const std::string& name : known) shown.push_back(ShownLabel(name));
      fields.Fail(node[i], item_path,
                  fmt::format("no {} entry is labelled {} (labels: {})", kind, QuoteExcerpt(label),
                              fmt::join(shown, ", ")));
    }
    labels.push_back(label);
  }
  return labels;
}

// `shield: true | false` or `shield: {name: value, ...}` (shielded, with those parameters).
PolicyEntry ParsePolicy(const YamlFields& fields, const YAML::Node& node, const std::string& path,
                        const std::set<std::string>& tasks,
                        const std::set<std::string>& estimators) {
  fields.Keys(node, path, kPolicyKeys, {"type"});
  PolicyEntry entry;
  entry.where = fields.Where(node, path);
  entry.type = fields.Text(node["type"], JoinKey(path, "type"));
  entry.params = fields.TextMap(node["params"], JoinKey(path, "params"));
  if (const YAML::Node shield = node["shield"]) {
    if (shield.IsMap()) {
      entry.shield = true;
      entry.shield_params = fields.TextMap(shield, JoinKey(path, "shield"));
    } else {
      entry.shield = fields.Boolean(shield, JoinKey(path, "shield"));
    }
  }
  const std::string default_name = entry.shield ? entry.type + "+shield" : entry.type;
  entry.name = node["name"] ? Label(fields, node["name"], JoinKey(path, "name")) : default_name;
  if (node["tasks"]) {
    entry.tasks = LabelList(fields, node["tasks"], JoinKey(path, "tasks"), tasks, "task");
  }
  if (node["estimators"]) {
    entry.estimators =
        LabelList(fields, node["estimators"], JoinKey(path, "estimators"), estimators, "estimator");
  }
  return entry;
}

// Open loop (scenarios, steps) or closed loop (tasks, policies): the keys of one kind only.
void CheckSuiteKind(const YamlFields& fields, const YAML::Node& root) {
  const bool open_loop = static_cast<bool>(root["scenarios"]);
  const bool closed_loop = static_cast<bool>(root["tasks"]);
  if (open_loop && closed_loop) {
    fields.Fail(root["tasks"], "tasks",
                "a suite has scenarios (open loop) or tasks (closed loop), not both; split it "
                "into two suites");
  }
  if (!open_loop && !closed_loop) {
    fields.Fail(root, "scenarios", "missing (required: scenarios, or tasks for a closed loop)");
  }
  if (open_loop) {
    if (root["policies"]) {
      fields.Fail(root["policies"], "policies",
                  "policies act on tasks (closed loop); an open-loop suite with scenarios has "
                  "none");
    }
    if (!root["steps"]) fields.Fail(root, "steps", "missing (required)");
  } else {
    if (root["steps"]) {
      fields.Fail(root["steps"], "steps",
                  "a closed-loop suite runs each task to its own horizon (set it per task with "
                  "params: {horizon: N}); remove steps");
    }
    if (!root["policies"]) fields.Fail(root, "policies", "missing (required with tasks)");
  }
}

}  // namespace

Suite ParseSuite(const std::string& yaml_text, const std::string& file) {
  return SuiteFromNode(yaml::Load(yaml_text, file), file);
}

Suite SuiteFromNode(const YAML::Node& root, const std::string& file) {
  const YamlFields fields(file);
  fields.Keys(root, "", kTopKeys, {"name", "seed", "trials", "estimators"});
  CheckSuiteKind(fields, root);

  Suite suite;
  suite.file = file;
  suite.name = Label(fields, root["name"], "name");
  if (root["description"]) suite.description = fields.Text(root["description"], "description");
  suite.seed = fields.Seed(root["seed"], "seed");
  suite.trials = static_cast<int>(fields.Integer(root["trials"], "trials", 1, kMaxTrials));
  if (root["steps"]) {
    suite.steps = static_cast<int>(fields.Integer(root["steps"], "steps", 1, kMaxSteps));
  }
  if (root["threads"]) {
    suite.threads = static_cast<int>(fields.Integer(root["threads"], "threads", 1, kMaxThreads));
  }
  if (const YAML::Node record = root["record_steps"]) {
    // true: every trial; false: none; N: the first N (a count above `trials` is every trial).
    if (record.IsScalar() && (record.Scalar() == "true" || record.Scalar() == "false")) {
      suite.record_steps = fields.Boolean(record, "record_steps") ? suite.trials : 0;
    } else if (record.IsScalar() && !record.Scalar().empty() &&
               std::all_of(record.Scalar().begin(), record.Scalar().end(),
                           [](char c) { return c >= '0' && c <= '9'; })) {
      suite.record_steps = static_cast<int>(std::min<std::int64_t>(
          fields.Integer(record, "record_steps", 1, kMaxTrials), suite.trials));
    } else {
      fields.Fail(
          record, "record_steps",
          fmt::format("expected true, false or a positive whole number of trials, got {}",
                      record.IsScalar() ? QuoteExcerpt(record.Scalar()) : yaml::Describe(record)));
    }
  }

  std::set<std::pair<std::string, std::string>> rows;
  std::set<std::string> task_labels;
  if (root["tasks"]) {
    const YAML::Node tasks = List(fields, root["tasks"], "tasks");
    for (std::size_t i = 0; i < tasks.size(); ++i) {
      const std::string path = fmt::format("tasks[{}]", i);
      TaskEntry entry = ParseTask(fields, tasks[i], path);
      if (!rows.emplace(entry.name, entry.noise).second) {
        fields.Fail(tasks[i], path,
                    fmt::format("another task entry is also named {} with noise {}; give "
                                "one of them a distinct name",
                                QuoteExcerpt(entry.name), QuoteExcerpt(entry.noise)));
      }
      task_labels.insert(entry.name);
      suite.tasks.push_back(std::move(entry));
    }
  }
  const YAML::Node scenarios =
      root["scenarios"] ? List(fields, root["scenarios"], "scenarios") : YAML::Node();
  for (std::size_t i = 0; i < scenarios.size(); ++i) {
    const std::string path = fmt::format("scenarios[{}]", i);
    ScenarioEntry entry = ParseScenario(fields, scenarios[i], path);
    if (!rows.emplace(entry.name, entry.noise).second) {
      fields.Fail(scenarios[i], path,
                  fmt::format("another scenario entry is also named {} with noise {}; "
                              "give one of them a distinct name",
                              QuoteExcerpt(entry.name), QuoteExcerpt(entry.noise)));
    }
    suite.scenarios.push_back(std::move(entry));
  }

  const YAML::Node estimators = List(fields, root["estimators"], "estimators");
  std::set<std::string> names;
  for (std::size_t i = 0; i < estimators.size(); ++i) {
    const std::string path = fmt::format("estimators[{}]", i);
    EstimatorEntry entry = ParseEstimator(fields, estimators[i], path);
    if (!names.insert(entry.name).second) {
      fields.Fail(estimators[i], path,
                  fmt::format("another estimator entry is also named {}; give one of "
                              "them a distinct name",
                              QuoteExcerpt(entry.name)));
    }
    suite.estimators.push_back(std::move(entry));
  }

  if (root["policies"]) {
    const YAML::Node policies = List(fields, root["policies"], "policies");
    for (std::size_t i = 0; i < policies.size(); ++i) {
      const std::string path = fmt::format("policies[{}]", i);
      PolicyEntry entry = ParsePolicy(fields, policies[i], path, task_labels, names);
      // A label names a row of the reports within a (task, estimator) pair, so two entries may
      // share one only where their task or estimator filters keep them apart (trained
      // policies: ppo-s1 behind each estimator).
      const bool clash =
          std::any_of(suite.policies.begin(), suite.policies.end(), [&](const PolicyEntry& other) {
            return other.name == entry.name && Overlap(other.tasks, entry.tasks) &&
                   Overlap(other.estimators, entry.estimators);
          });
      if (clash) {
        fields.Fail(policies[i], path,
                    fmt::format("another policy entry is also named {} and runs with the same "
                                "task and estimator; give one of them a distinct name",
                                QuoteExcerpt(entry.name)));
      }
      suite.policies.push_back(std::move(entry));
    }
  }
  return suite;
}

}  // namespace bb
