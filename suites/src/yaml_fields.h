// Strict reading of suite-file fields from YAML nodes (private to suites/). Every failure throws
// InputError("<file>: <key path>", what).
#pragma once

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <string>
#include <vector>

#include "bb/core/params.h"

namespace bb::suites_internal {

class YamlFields {
 public:
  explicit YamlFields(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void Fail(const std::string& path, const std::string& what) const;

  // `node` must be a map whose keys are scalars from `valid`, each once; `required` must all be
  // present. Returns nothing: look the values up with node[key].
  void CheckMap(const YAML::Node& node, const std::string& path,
                const std::vector<std::string>& valid,
                const std::vector<std::string>& required) const;

  std::string Text(const YAML::Node& node, const std::string& path) const;
  // [A-Za-z0-9._+-], 1 to 64 characters: labels that are safe in tables, CSV and folder names.
  std::string Label(const YAML::Node& node, const std::string& path) const;
  std::int64_t Integer(const YAML::Node& node, const std::string& path, std::int64_t min,
                       std::int64_t max) const;
  std::uint64_t Unsigned64(const YAML::Node& node, const std::string& path) const;
  double Number(const YAML::Node& node, const std::string& path, double min, double max) const;
  // A map of scalar values (null or absent: empty).
  RawParams Params(const YAML::Node& node, const std::string& path) const;

  const std::string& file() const { return file_; }

 private:
  std::string file_;
};

// "key" at the top level, "prefix.key" below.
std::string JoinPath(const std::string& prefix, const std::string& key);

}  // namespace bb::suites_internal
