#include "yaml_fields.h"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <set>

#include "bb/core/error.h"

namespace bb::suites_internal {
namespace {

std::string_view KindName(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Null:
      return "nothing";
    case YAML::NodeType::Scalar:
      return "a single value";
    case YAML::NodeType::Sequence:
      return "a list";
    case YAML::NodeType::Map:
      return "a map";
    case YAML::NodeType::Undefined:
      return "nothing";
  }
  return "?";
}

}  // namespace

std::string JoinPath(const std::string& prefix, const std::string& key) {
  return prefix.empty() ? key : prefix + "." + key;
}

void YamlFields::Fail(const std::string& path, const std::string& what) const {
  throw InputError(path.empty() ? file_ : file_ + ": " + path, what);
}

void YamlFields::CheckMap(const YAML::Node& node, const std::string& path,
                          const std::vector<std::string>& valid,
                          const std::vector<std::string>& required) const {
  if (!node.IsMap()) {
    Fail(path, fmt::format("expected a map with keys {}, got {}", fmt::join(valid, ", "),
                           KindName(node)));
  }
  std::set<std::string> seen;
  for (const auto& item : node) {
    if (!item.first.IsScalar()) Fail(path, "a key must be a plain name");
    const std::string key = item.first.Scalar();
    if (std::find(valid.begin(), valid.end(), key) == valid.end()) {
      Fail(JoinPath(path, key), fmt::format("unknown key (valid: {})", fmt::join(valid, ", ")));
    }
    if (!seen.insert(key).second) Fail(JoinPath(path, key), "duplicate key");
  }
  for (const std::string& key : required) {
    if (!seen.count(key)) Fail(path, fmt::format("missing key '{}'", key));
  }
}

std::string YamlFields::Text(const YAML::Node& node, const std::string& path) const {
  if (!node.IsScalar()) Fail(path, fmt::format("expected a value, got {}", KindName(node)));
  return node.Scalar();
}

std::string YamlFields::Label(const YAML::Node& node, const std::string& path) const {
  const std::string text = Text(node, path);
  const bool ok =
      !text.empty() && text.size() <= 64 && std::all_of(text.begin(), text.end(), [](char c) {
        return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
               c == '.' || c == '_' || c == '-' || c == '+';
      });
  if (!ok) {
    Fail(path, fmt::format("'{}' is not a valid name (1 to 64 of A-Z a-z 0-9 . _ - +)", text));
  }
  return text;
}

std::int64_t YamlFields::Integer(const YAML::Node& node, const std::string& path, std::int64_t min,
                                 std::int64_t max) const {
  const std::string text = Text(node, path);
  std::int64_t value = 0;
  const char* end = text.data() + text.size();
  auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (ec != std::errc() || ptr != end || value < min || value > max) {
    Fail(path, fmt::format("expected an integer in [{}, {}], got '{}'", min, max, text));
  }
  return value;
}

std::uint64_t YamlFields::Unsigned64(const YAML::Node& node, const std::string& path) const {
  const std::string text = Text(node, path);
  std::uint64_t value = 0;
  const char* end = text.data() + text.size();
  // from_chars for unsigned types accepts no sign, so "-1" is rejected rather than wrapped.
  auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (ec != std::errc() || ptr != end) {
    Fail(path, fmt::format("expected an integer in [0, 18446744073709551615], got '{}'", text));
  }
  return value;
}

double YamlFields::Number(const YAML::Node& node, const std::string& path, double min,
                          double max) const {
  const std::string text = Text(node, path);
  double value = 0;
  const char* end = text.data() + text.size();
  auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (ec != std::errc() || ptr != end || !std::isfinite(value) || value < min || value > max) {
    Fail(path, fmt::format("expected a number in [{}, {}], got '{}'", min, max, text));
  }
  return value;
}

RawParams YamlFields::Params(const YAML::Node& node, const std::string& path) const {
  RawParams out;
  if (!node.IsDefined() || node.IsNull()) return out;
  if (!node.IsMap())
    Fail(path, fmt::format("expected a map of parameters, got {}", KindName(node)));
  for (const auto& item : node) {
    if (!item.first.IsScalar()) Fail(path, "a parameter name must be a plain name");
    const std::string key = item.first.Scalar();
    const std::string key_path = JoinPath(path, key);
    if (out.count(key)) Fail(key_path, "duplicate key");
    out[key] = Text(item.second, key_path);
  }
  return out;
}

}  // namespace bb::suites_internal
