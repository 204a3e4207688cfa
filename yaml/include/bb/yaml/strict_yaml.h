// The one strict reader of YAML input (model files, suite files, sbm gain files).
//
// Strict: a mapping may hold only the keys its schema lists, each once; a number is a finite
// number (the project's one number parser, bb/core/number_text.h); a list has the length asked.
// Every failure throws InputError with one message shape, wherever the file is read:
//
//   <file>:<line>:<column>: <key path>: <what is wrong>
//
// where the position is that of the offending value (of the enclosing mapping for a missing key)
// and the key path is "A[1][0]", "scenarios[2].noise.type" ("" at the top level). Quoted user text
// is a short escaped excerpt (bb/core/quote.h).
#pragma once

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "bb/core/linalg.h"

namespace bb::yaml {

// `text` parsed as YAML. InputError "<file>:<line>:<column>: not valid YAML: <reason>" when it does
// not parse, "... nested too deep" when yaml-cpp's recursion guard stops it (yaml-cpp itself
// only says "bad file"). A leading UTF-8 byte-order mark is allowed (yaml-cpp skips it). The text
// must be UTF-8 (yaml-cpp also decodes UTF-16 and UTF-32 that start with their byte-order mark):
// "<file>:<line>:<column>: not valid YAML: byte 0x9c is not UTF-8 ..." at the first byte that is
// not.
YAML::Node Load(const std::string& text, const std::string& file);

// What a node is, for "expected a list, got ..." messages: "nothing", "a list", "a mapping" or the
// scalar quoted as a short excerpt.
std::string Describe(const YAML::Node& node);

// "key" at the top level, "prefix.key" below it.
std::string JoinKey(const std::string& prefix, const std::string& key);

class StrictReader {
 public:
  explicit StrictReader(std::string file) : file_(std::move(file)) {}

  // InputError("<file>:<line>:<column>: <key>", what), the position of `node` (without it when the
  // node is absent or carries no position); `key` may be empty.
  [[noreturn]] void Fail(const YAML::Node& node, const std::string& key,
                         const std::string& what) const;

  // `node` must be a mapping whose keys are scalars from `valid`, each once, with every key of
  // `required`. Returns the keys in file order. `prefix` is the key path of the mapping.
  std::vector<std::string> Keys(const YAML::Node& node, const std::string& prefix,
                                const std::vector<std::string>& valid,
                                const std::vector<std::string>& required = {}) const;

  // A scalar, as written.
  std::string Text(const YAML::Node& node, const std::string& key) const;
  // A finite number; with bounds, one in [min, max].
  double Number(const YAML::Node& node, const std::string& key) const;
  double Number(const YAML::Node& node, const std::string& key, double min, double max) const;
  // A whole number in [min, max].
  std::int64_t Integer(const YAML::Node& node, const std::string& key, std::int64_t min,
                       std::int64_t max) const;
  // `true` or `false`, as written (YAML 1.1's yes/no/on/off are refused: they read as text to a
  // reader who does not know them).
  bool Boolean(const YAML::Node& node, const std::string& key) const;
  // A seed in [0, kMaxSeed].
  std::uint64_t Seed(const YAML::Node& node, const std::string& key) const;
  // A non-empty list of numbers.
  Vec Vector(const YAML::Node& node, const std::string& key) const;
  // A non-empty list of non-empty rows of equal length.
  Mat Matrix(const YAML::Node& node, const std::string& key) const;
  // A mapping of scalar values, each key once (null or absent: empty).
  std::map<std::string, std::string> TextMap(const YAML::Node& node, const std::string& key) const;

  // "<file>:<line>:<column>: <key>" (or without the position, or without the key): the `where`
  // of an InputError about `node`, also for checks made later (a suite's parameters).
  std::string Where(const YAML::Node& node, const std::string& key) const;

  const std::string& file() const { return file_; }

 private:
  std::string file_;
};

}  // namespace bb::yaml
