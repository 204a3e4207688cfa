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

using yaml::JoinKey;
using YamlFields = yaml::StrictReader;

// [A-Za-z0-9._+-], 1 to 64 characters: labels that are safe in tables, CSV and folder names.
std::string Label(const YamlFields& fields, const YAML::Node& node, const std::string& path) {
  const std::string text = fields.Text(node, path);
  const bool ok =
      !text.empty() && text.size() <= 64 && std::all_of(text.begin(), text.end(), [](char c) {
        return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
               c == '.' || c == '_' || c == '-' || c == '+';
      });
  if (!ok) {
    fields.Fail(
        node, path,
        fmt::format("{} is not a valid name (1 to 64 of A-Z a-z 0-9 . _ - +)", QuoteExcerpt(text)));
  }
  return text;
}

const std::vector<std::string> kTopKeys = {"name",  "description", "seed",      "trials",
                                           "steps", "threads",     "scenarios", "estimators"};
const std::vector<std::string> kScenarioKeys = {"name", "type", "params", "noise",
                                                "missing_probability"};
const std::vector<std::string> kNoiseKeys = {"type", "params"};
const std::vector<std::string> kEstimatorKeys = {"name", "type", "params"};

YAML::Node List(const YamlFields& fields, const YAML::Node& node, const std::string& path) {
  if (!node.IsSequence() || node.size() == 0) {
    fields.Fail(node, path,
                fmt::format("expected a non-empty list, got {}",
                            node.IsSequence() ? "an empty list" : yaml::Describe(node)));
  }
  return node;
}

ScenarioEntry ParseScenario(const YamlFields& fields, const YAML::Node& node,
                            const std::string& path) {
  fields.Keys(node, path, kScenarioKeys, {"type", "noise"});
  ScenarioEntry entry;
  entry.where = fields.Where(node, path);
  entry.type = fields.Text(node["type"], JoinKey(path, "type"));
  entry.name = node["name"] ? Label(fields, node["name"], JoinKey(path, "name")) : entry.type;
  entry.params = fields.TextMap(node["params"], JoinKey(path, "params"));
  const YAML::Node noise = node["noise"];
  const std::string noise_path = JoinKey(path, "noise");
  if (noise.IsMap()) {
    fields.Keys(noise, noise_path, kNoiseKeys, {"type"});
    entry.noise = fields.Text(noise["type"], JoinKey(noise_path, "type"));
    entry.noise_params = fields.TextMap(noise["params"], JoinKey(noise_path, "params"));
  } else if (noise.IsScalar()) {
    entry.noise = noise.Scalar();
  } else {
    fields.Fail(noise, noise_path,
                "expected a noise generator name or a mapping {type: NAME, params: {...}}");
  }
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
  entry.name = node["name"] ? Label(fields, node["name"], JoinKey(path, "name")) : entry.type;
  entry.params = fields.TextMap(node["params"], JoinKey(path, "params"));
  return entry;
}

}  // namespace

Suite ParseSuite(const std::string& yaml_text, const std::string& file) {
  const YAML::Node root = yaml::Load(yaml_text, file);
  const YamlFields fields(file);
  fields.Keys(root, "", kTopKeys, {"name", "seed", "trials", "steps", "scenarios", "estimators"});

  Suite suite;
  suite.file = file;
  suite.name = Label(fields, root["name"], "name");
  if (root["description"]) suite.description = fields.Text(root["description"], "description");
  suite.seed = fields.Seed(root["seed"], "seed");
  suite.trials = static_cast<int>(fields.Integer(root["trials"], "trials", 1, kMaxTrials));
  suite.steps = static_cast<int>(fields.Integer(root["steps"], "steps", 1, kMaxSteps));
  if (root["threads"]) {
    suite.threads = static_cast<int>(fields.Integer(root["threads"], "threads", 1, kMaxThreads));
  }

  const YAML::Node scenarios = List(fields, root["scenarios"], "scenarios");
  std::set<std::pair<std::string, std::string>> rows;
  for (std::size_t i = 0; i < scenarios.size(); ++i) {
    const std::string path = fmt::format("scenarios[{}]", i);
    ScenarioEntry entry = ParseScenario(fields, scenarios[i], path);
    if (!rows.emplace(entry.name, entry.noise).second) {
      fields.Fail(scenarios[i], path,
                  fmt::format("another scenario entry is also named '{}' with noise '{}'; "
                              "give one of them a distinct name",
                              entry.name, entry.noise));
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
                  fmt::format("another estimator entry is also named '{}'; give one of "
                              "them a distinct name",
                              entry.name));
    }
    suite.estimators.push_back(std::move(entry));
  }
  return suite;
}

}  // namespace bb
