#include "yaml_values.h"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <system_error>

#include "bb/core/error.h"

namespace bb::envs_internal {
namespace {

std::string Describe(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Null:
      return "nothing";
    case YAML::NodeType::Sequence:
      return "a list";
    case YAML::NodeType::Map:
      return "a mapping";
    case YAML::NodeType::Scalar:
      return fmt::format("'{}'", node.Scalar());
    case YAML::NodeType::Undefined:
      break;
  }
  return "nothing";
}

std::string Lower(std::string text) {
  std::transform(text.begin(), text.end(), text.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return text;
}

}  // namespace

std::string JoinKey(const std::string& prefix, const std::string& key) {
  return prefix.empty() ? key : prefix + "." + key;
}

void YamlReader::Fail(const std::string& key, const std::string& what) const {
  throw InputError(key.empty() ? file_ : file_ + ": " + key, what);
}

double YamlReader::Number(const YAML::Node& node, const std::string& key) const {
  if (!node.IsScalar()) Fail(key, fmt::format("expected a number, got {}", Describe(node)));
  const std::string& text = node.Scalar();
  std::string body = text;
  if (!body.empty() && (body[0] == '+' || body[0] == '-')) body.erase(0, 1);
  const std::string lower = Lower(body);
  if (lower == ".nan" || lower == "nan" || lower == ".inf" || lower == "inf" ||
      lower == "infinity" || lower == ".infinity") {
    Fail(key, fmt::format("'{}' is not finite (NaN or infinity)", text));
  }
  // from_chars does not take a leading '+'; YAML allows it.
  const std::string digits = !text.empty() && text[0] == '+' ? text.substr(1) : text;
  double value = 0;
  const char* end = digits.data() + digits.size();
  const auto [ptr, ec] = std::from_chars(digits.data(), end, value);
  if (ec == std::errc::result_out_of_range) {
    Fail(key, fmt::format("'{}' is outside the range of a double", text));
  }
  if (ec != std::errc() || ptr != end || digits.empty()) {
    Fail(key, fmt::format("expected a number, got '{}'", text));
  }
  if (!std::isfinite(value)) Fail(key, fmt::format("'{}' is not finite (NaN or infinity)", text));
  return value;
}

Vec YamlReader::Vector(const YAML::Node& node, const std::string& key) const {
  if (!node.IsSequence()) {
    Fail(key, fmt::format("expected a list of numbers, got {}", Describe(node)));
  }
  if (node.size() == 0) Fail(key, "expected a list of numbers, got an empty list");
  Vec out(static_cast<Eigen::Index>(node.size()));
  for (std::size_t i = 0; i < node.size(); ++i) {
    out(static_cast<Eigen::Index>(i)) = Number(node[i], fmt::format("{}[{}]", key, i));
  }
  return out;
}

Mat YamlReader::Matrix(const YAML::Node& node, const std::string& key) const {
  if (!node.IsSequence()) {
    Fail(key, fmt::format("expected a matrix (a list of rows), got {}", Describe(node)));
  }
  if (node.size() == 0) Fail(key, "expected a matrix (a list of rows), got an empty list");
  const std::size_t rows = node.size();
  std::size_t cols = 0;
  for (std::size_t i = 0; i < rows; ++i) {
    const YAML::Node row = node[i];
    const std::string row_key = fmt::format("{}[{}]", key, i);
    if (!row.IsSequence()) {
      Fail(row_key, fmt::format("expected a row (a list of numbers), got {}", Describe(row)));
    }
    if (row.size() == 0) Fail(row_key, "empty row");
    if (i == 0) cols = row.size();
    if (row.size() != cols) {
      Fail(row_key, fmt::format("ragged rows: expected {} entries like {}[0], got {}", cols, key,
                                row.size()));
    }
  }
  Mat out(static_cast<Eigen::Index>(rows), static_cast<Eigen::Index>(cols));
  for (std::size_t i = 0; i < rows; ++i) {
    for (std::size_t j = 0; j < cols; ++j) {
      out(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) =
          Number(node[i][j], fmt::format("{}[{}][{}]", key, i, j));
    }
  }
  return out;
}

std::vector<std::string> YamlReader::Keys(const YAML::Node& node, const std::string& prefix,
                                          const std::vector<std::string>& valid) const {
  if (!node.IsMap()) {
    Fail(prefix, fmt::format("expected a mapping with keys {}, got {}", fmt::join(valid, ", "),
                             Describe(node)));
  }
  std::vector<std::string> keys;
  for (const auto& entry : node) {
    if (!entry.first.IsScalar()) Fail(prefix, "a key is not a plain name");
    const std::string key = entry.first.Scalar();
    if (std::find(valid.begin(), valid.end(), key) == valid.end()) {
      Fail(JoinKey(prefix, key), fmt::format("unknown key (valid: {})", fmt::join(valid, ", ")));
    }
    if (std::find(keys.begin(), keys.end(), key) != keys.end()) {
      Fail(JoinKey(prefix, key), "duplicate key");
    }
    keys.push_back(key);
  }
  return keys;
}

}  // namespace bb::envs_internal
