#include "bb/yaml/strict_yaml.h"

#include <fmt/format.h>
#include <yaml-cpp/depthguard.h>

#include <algorithm>
#include <string_view>

#include "bb/core/error.h"
#include "bb/core/number_text.h"
#include "bb/core/quote.h"

namespace bb::yaml {
namespace {

// yaml-cpp marks are 0-based; editors count from 1.
std::string Position(const std::string& file, const YAML::Mark& mark) {
  return fmt::format("{}:{}:{}", file, mark.line + 1, mark.column + 1);
}

// A key as it appears in a key path: as written when it is a short printable name (every key of
// the schemas), else as a quoted excerpt, so that a key path is always one short line.
std::string KeyText(const std::string& key) {
  const std::string quoted = QuoteExcerpt(key);
  return quoted.size() == key.size() + 2 && quoted.find('\\') == std::string::npos ? key : quoted;
}

// The offset of the first byte that is not part of a well-formed UTF-8 sequence (no overlong
// forms, no surrogates, nothing above U+10FFFF), or npos.
std::size_t FirstInvalidUtf8(std::string_view text) {
  std::size_t i = 0;
  while (i < text.size()) {
    const auto lead = static_cast<unsigned char>(text[i]);
    std::size_t length = 0;
    unsigned char low = 0x80, high = 0xBF;  // the range of the second byte
    if (lead < 0x80) {
      ++i;
      continue;
    } else if (lead >= 0xC2 && lead <= 0xDF) {
      length = 2;
    } else if (lead >= 0xE0 && lead <= 0xEF) {
      length = 3;
      if (lead == 0xE0) low = 0xA0;   // overlong
      if (lead == 0xED) high = 0x9F;  // surrogates
    } else if (lead >= 0xF0 && lead <= 0xF4) {
      length = 4;
      if (lead == 0xF0) low = 0x90;   // overlong
      if (lead == 0xF4) high = 0x8F;  // above U+10FFFF
    } else {
      return i;
    }
    for (std::size_t k = 1; k < length; ++k) {
      if (i + k >= text.size()) return i;
      const auto next = static_cast<unsigned char>(text[i + k]);
      if (next < (k == 1 ? low : 0x80) || next > (k == 1 ? high : 0xBF)) return i;
    }
    i += length;
  }
  return std::string_view::npos;
}

// YAML text is Unicode. yaml-cpp decodes UTF-16 and UTF-32 that start with their byte-order mark;
// everything else it takes as UTF-8 but passes malformed bytes through into the values, which
// then come out changed when written again: yaml-cpp's emitter turns them into U+FFFD in a value
// it quotes (a gain file's training record), nlohmann's dump refuses or replaces them.
void CheckUtf8(const std::string& text, const std::string& file) {
  const std::string_view view(text);
  if (view.starts_with("\xFE\xFF") || view.starts_with("\xFF\xFE") ||
      view.starts_with(std::string_view("\0\0\xFE\xFF", 4))) {
    return;
  }
  const std::size_t bad = FirstInvalidUtf8(view);
  if (bad == std::string_view::npos) return;
  // 1-based line and byte column, as editors show them for ASCII text.
  const std::string_view before = view.substr(0, bad);
  const std::size_t newline = before.rfind('\n');
  const std::size_t column = newline == std::string_view::npos ? bad : bad - newline - 1;
  const auto line = std::count(before.begin(), before.end(), '\n');
  throw InputError(
      fmt::format("{}:{}:{}", file, line + 1, column + 1),
      fmt::format("not valid YAML: byte 0x{:02x} is not UTF-8 (save the file as UTF-8)",
                  static_cast<unsigned char>(text[bad])));
}

}  // namespace

YAML::Node Load(const std::string& text, const std::string& file) {
  CheckUtf8(text, file);
  try {
    return YAML::Load(text);
  } catch (const YAML::DeepRecursion& e) {
    throw InputError(Position(file, e.mark),
                     fmt::format("not valid YAML: nested too deep (more than {} levels of lists "
                                 "or mappings)",
                                 e.depth()));
  } catch (const YAML::ParserException& e) {
    throw InputError(Position(file, e.mark), "not valid YAML: " + OneLineMessage(e.msg, 200));
  } catch (const YAML::Exception& e) {
    throw InputError(file, "not valid YAML: " + OneLineMessage(e.msg, 200));
  }
}

std::string Describe(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Sequence:
      return "a list";
    case YAML::NodeType::Map:
      return "a mapping";
    case YAML::NodeType::Scalar:
      return QuoteExcerpt(node.Scalar());
    case YAML::NodeType::Null:
    case YAML::NodeType::Undefined:
      break;
  }
  return "nothing";
}

std::string JoinKey(const std::string& prefix, const std::string& key) {
  return prefix.empty() ? key : prefix + "." + key;
}

std::string StrictReader::Where(const YAML::Node& node, const std::string& key) const {
  // An absent key's node is invalid in yaml-cpp: Mark() would throw, IsDefined() is false.
  const YAML::Mark mark = node.IsDefined() ? node.Mark() : YAML::Mark::null_mark();
  const std::string place = mark.is_null() ? file_ : Position(file_, mark);
  return key.empty() ? place : place + ": " + key;
}

void StrictReader::Fail(const YAML::Node& node, const std::string& key,
                        const std::string& what) const {
  throw InputError(Where(node, key), what);
}

std::vector<std::string> StrictReader::Keys(const YAML::Node& node, const std::string& prefix,
                                            const std::vector<std::string>& valid,
                                            const std::vector<std::string>& required) const {
  if (!node.IsMap()) {
    Fail(node, prefix,
         fmt::format("expected a mapping with keys {}, got {}", fmt::join(valid, ", "),
                     Describe(node)));
  }
  std::vector<std::string> keys;
  for (const auto& entry : node) {
    if (!entry.first.IsScalar()) Fail(entry.first, prefix, "a key must be a plain name");
    const std::string& key = entry.first.Scalar();
    if (std::find(valid.begin(), valid.end(), key) == valid.end()) {
      Fail(entry.first, JoinKey(prefix, KeyText(key)),
           fmt::format("unknown key (valid: {})", fmt::join(valid, ", ")));
    }
    if (std::find(keys.begin(), keys.end(), key) != keys.end()) {
      Fail(entry.first, JoinKey(prefix, KeyText(key)), "duplicate key");
    }
    keys.push_back(key);
  }
  for (const std::string& key : required) {
    if (std::find(keys.begin(), keys.end(), key) == keys.end()) {
      Fail(node, JoinKey(prefix, key), "missing (required)");
    }
  }
  return keys;
}

std::string StrictReader::Text(const YAML::Node& node, const std::string& key) const {
  if (!node.IsScalar()) Fail(node, key, fmt::format("expected a value, got {}", Describe(node)));
  return node.Scalar();
}

double StrictReader::Number(const YAML::Node& node, const std::string& key) const {
  if (!node.IsScalar()) Fail(node, key, fmt::format("expected a number, got {}", Describe(node)));
  return ParseDouble(node.Scalar(), Where(node, key));
}

double StrictReader::Number(const YAML::Node& node, const std::string& key, double min,
                            double max) const {
  if (!node.IsScalar()) Fail(node, key, fmt::format("expected a number, got {}", Describe(node)));
  return ParseDouble(node.Scalar(), min, max, Where(node, key));
}

std::int64_t StrictReader::Integer(const YAML::Node& node, const std::string& key, std::int64_t min,
                                   std::int64_t max) const {
  if (!node.IsScalar()) {
    Fail(node, key, fmt::format("expected a whole number, got {}", Describe(node)));
  }
  return ParseInteger(node.Scalar(), min, max, Where(node, key));
}

bool StrictReader::Boolean(const YAML::Node& node, const std::string& key) const {
  if (node.IsScalar() && node.Scalar() == "true") return true;
  if (node.IsScalar() && node.Scalar() == "false") return false;
  Fail(node, key, fmt::format("expected true or false, got {}", Describe(node)));
}

std::uint64_t StrictReader::Seed(const YAML::Node& node, const std::string& key) const {
  if (!node.IsScalar()) Fail(node, key, fmt::format("expected a seed, got {}", Describe(node)));
  return ParseSeed(node.Scalar(), Where(node, key));
}

Vec StrictReader::Vector(const YAML::Node& node, const std::string& key) const {
  if (!node.IsSequence()) {
    Fail(node, key, fmt::format("expected a list of numbers, got {}", Describe(node)));
  }
  if (node.size() == 0) Fail(node, key, "expected a list of numbers, got an empty list");
  Vec out(static_cast<Eigen::Index>(node.size()));
  for (std::size_t i = 0; i < node.size(); ++i) {
    out(static_cast<Eigen::Index>(i)) = Number(node[i], fmt::format("{}[{}]", key, i));
  }
  return out;
}

Mat StrictReader::Matrix(const YAML::Node& node, const std::string& key) const {
  if (!node.IsSequence()) {
    Fail(node, key, fmt::format("expected a matrix (a list of rows), got {}", Describe(node)));
  }
  if (node.size() == 0) Fail(node, key, "expected a matrix (a list of rows), got an empty list");
  const std::size_t rows = node.size();
  std::size_t cols = 0;
  for (std::size_t i = 0; i < rows; ++i) {
    const YAML::Node row = node[i];
    const std::string row_key = fmt::format("{}[{}]", key, i);
    if (!row.IsSequence()) {
      Fail(row, row_key, fmt::format("expected a row (a list of numbers), got {}", Describe(row)));
    }
    if (row.size() == 0) Fail(row, row_key, "empty row");
    if (i == 0) cols = row.size();
    if (row.size() != cols) {
      Fail(row, row_key,
           fmt::format("ragged rows: expected {} entries like {}[0], got {}", cols, key,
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

std::map<std::string, std::string> StrictReader::TextMap(const YAML::Node& node,
                                                         const std::string& key) const {
  std::map<std::string, std::string> out;
  if (!node.IsDefined() || node.IsNull()) return out;
  if (!node.IsMap()) Fail(node, key, fmt::format("expected a mapping, got {}", Describe(node)));
  for (const auto& entry : node) {
    if (!entry.first.IsScalar()) Fail(entry.first, key, "a key must be a plain name");
    const std::string& name = entry.first.Scalar();
    const std::string entry_key = JoinKey(key, KeyText(name));
    if (out.count(name) != 0) Fail(entry.first, entry_key, "duplicate key");
    out.emplace(name, Text(entry.second, entry_key));
  }
  return out;
}

}  // namespace bb::yaml
