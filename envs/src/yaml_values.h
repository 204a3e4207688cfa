// Strict reading of numbers, vectors and matrices from YAML nodes (private to envs).
//
// Every failure throws InputError naming the file and the key path ("model.yaml: A[1][0]").
#pragma once

#include <yaml-cpp/yaml.h>

#include <string>
#include <vector>

#include "bb/core/linalg.h"

namespace bb::envs_internal {

class YamlReader {
 public:
  explicit YamlReader(std::string file) : file_(std::move(file)) {}

  // InputError("<file>: <key>", what); key may be empty.
  [[noreturn]] void Fail(const std::string& key, const std::string& what) const;

  // A finite number (YAML .nan/.inf and out-of-range literals are errors).
  double Number(const YAML::Node& node, const std::string& key) const;
  // A non-empty list of numbers.
  Vec Vector(const YAML::Node& node, const std::string& key) const;
  // A non-empty list of non-empty rows of equal length.
  Mat Matrix(const YAML::Node& node, const std::string& key) const;
  // A mapping whose keys are all in `valid` and appear once; returns the keys in file order.
  // `prefix` is the key path of the mapping ("" at the top level).
  std::vector<std::string> Keys(const YAML::Node& node, const std::string& prefix,
                                const std::vector<std::string>& valid) const;

  const std::string& file() const { return file_; }

 private:
  std::string file_;
};

// "key" at the top level, "prefix.key" below it.
std::string JoinKey(const std::string& prefix, const std::string& key);

}  // namespace bb::envs_internal
