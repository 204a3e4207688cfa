#include "bb/suites/suite_file.h"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <set>
#include <utility>

#include "bb/core/error.h"
#include "yaml_fields.h"

namespace bb {
namespace {

using suites_internal::JoinPath;
using suites_internal::YamlFields;

const std::vector<std::string> kTopKeys = {"name",  "description", "seed",      "trials",
                                           "steps", "threads",     "scenarios", "estimators"};
const std::vector<std::string> kScenarioKeys = {"name", "type", "params", "noise",
                                                "missing_probability"};
const std::vector<std::string> kNoiseKeys = {"type", "params"};
const std::vector<std::string> kEstimatorKeys = {"name", "type", "params"};

YAML::Node List(const YamlFields& fields, const YAML::Node& node, const std::string& path) {
  if (!node.IsSequence() || node.size() == 0) fields.Fail(path, "expected a non-empty list");
  return node;
}

ScenarioEntry ParseScenario(const YamlFields& fields, const YAML::Node& node,
                            const std::string& path) {
  fields.CheckMap(node, path, kScenarioKeys, {"type", "noise"});
  ScenarioEntry entry;
  entry.where = fmt::format("{}: {}", fields.file(), path);
  entry.type = fields.Text(node["type"], JoinPath(path, "type"));
  entry.name = node["name"] ? fields.Label(node["name"], JoinPath(path, "name")) : entry.type;
  entry.params = fields.Params(node["params"], JoinPath(path, "params"));
  const YAML::Node noise = node["noise"];
  const std::string noise_path = JoinPath(path, "noise");
  if (noise.IsMap()) {
    fields.CheckMap(noise, noise_path, kNoiseKeys, {"type"});
    entry.noise = fields.Text(noise["type"], JoinPath(noise_path, "type"));
    entry.noise_params = fields.Params(noise["params"], JoinPath(noise_path, "params"));
  } else if (noise.IsScalar()) {
    entry.noise = noise.Scalar();
  } else {
    fields.Fail(noise_path, "expected a noise generator name or a map {type: NAME, params: {...}}");
  }
  if (node["missing_probability"]) {
    entry.missing_probability =
        fields.Number(node["missing_probability"], JoinPath(path, "missing_probability"), 0, 1);
  }
  return entry;
}

EstimatorEntry ParseEstimator(const YamlFields& fields, const YAML::Node& node,
                              const std::string& path) {
  fields.CheckMap(node, path, kEstimatorKeys, {"type"});
  EstimatorEntry entry;
  entry.where = fmt::format("{}: {}", fields.file(), path);
  entry.type = fields.Text(node["type"], JoinPath(path, "type"));
  entry.name = node["name"] ? fields.Label(node["name"], JoinPath(path, "name")) : entry.type;
  entry.params = fields.Params(node["params"], JoinPath(path, "params"));
  return entry;
}

}  // namespace

Suite ParseSuite(const std::string& yaml_text, const std::string& file) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw InputError(fmt::format("{}:{}:{}", file, e.mark.line + 1, e.mark.column + 1),
                     fmt::format("not valid YAML: {}", e.msg));
  }
  const YamlFields fields(file);
  fields.CheckMap(root, "", kTopKeys,
                  {"name", "seed", "trials", "steps", "scenarios", "estimators"});

  Suite suite;
  suite.file = file;
  suite.name = fields.Label(root["name"], "name");
  if (root["description"]) suite.description = fields.Text(root["description"], "description");
  suite.seed = fields.Unsigned64(root["seed"], "seed");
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
      fields.Fail(path, fmt::format("another scenario entry is also named '{}' with noise '{}'; "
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
      fields.Fail(path, fmt::format("another estimator entry is also named '{}'; give one of "
                                    "them a distinct name",
                                    entry.name));
    }
    suite.estimators.push_back(std::move(entry));
  }
  return suite;
}

}  // namespace bb
