#include "bb/core/params.h"

#include <fmt/format.h>

#include <cstdint>
#include <limits>
#include <stdexcept>

#include "bb/core/error.h"
#include "bb/core/number_text.h"
#include "bb/core/quote.h"

namespace bb {
namespace {

std::string_view TypeName(ParamType type) {
  switch (type) {
    case ParamType::kDouble:
      return "double";
    case ParamType::kInt:
      return "int";
    case ParamType::kBool:
      return "bool";
    case ParamType::kChoice:
      return "choice";
  }
  return "?";
}

std::string Join(const std::vector<std::string>& items, std::string_view sep) {
  std::string out;
  for (const auto& item : items) {
    if (!out.empty()) out += sep;
    out += item;
  }
  return out;
}

// An integer spec's bounds are stored as doubles (ParamSpec::Int takes long long, so they are
// whole); back to int64, saturating at the type's ends.
std::int64_t IntBound(double bound) {
  constexpr double kTwoTo63 = 9223372036854775808.0;
  if (bound >= kTwoTo63) return std::numeric_limits<std::int64_t>::max();
  if (bound <= -kTwoTo63) return std::numeric_limits<std::int64_t>::min();
  return static_cast<std::int64_t>(bound);
}

// Canonical text of a value: what reports show and what Get* parse back.
std::string Canonical(const ParamSpec& spec, const std::string& text, const std::string& where) {
  const std::string field = where + ": " + spec.name;
  switch (spec.type) {
    case ParamType::kDouble:
      // fmt's shortest round-trip text: GetDouble reads back exactly this value.
      return fmt::format("{}", ParseDouble(text, spec.min, spec.max, field));
    case ParamType::kInt:
      return fmt::format("{}", ParseInteger(text, IntBound(spec.min), IntBound(spec.max), field));
    case ParamType::kBool:
      if (text == "true" || text == "1" || text == "yes" || text == "on") return "true";
      if (text == "false" || text == "0" || text == "no" || text == "off") return "false";
      throw InputError(field,
                       fmt::format("{} is not a boolean (true or false)", QuoteExcerpt(text)));
    case ParamType::kChoice:
      if (spec.choices.empty()) {
        if (text.find_first_of("\n\r") != std::string::npos) {
          throw InputError(field, "must be a single line of text");
        }
        return text;
      }
      for (const auto& choice : spec.choices) {
        if (choice == text) return text;
      }
      throw InputError(
          field, fmt::format("{} is not one of: {}", QuoteExcerpt(text), Join(spec.choices, ", ")));
  }
  return text;
}

}  // namespace

ParamSpec ParamSpec::Double(std::string name, double default_value, double min, double max,
                            std::string help) {
  ParamSpec spec;
  spec.name = std::move(name);
  spec.type = ParamType::kDouble;
  spec.default_value = fmt::format("{}", default_value);
  spec.min = min;
  spec.max = max;
  spec.help = std::move(help);
  return spec;
}

ParamSpec ParamSpec::Int(std::string name, long long default_value, long long min, long long max,
                         std::string help) {
  ParamSpec spec;
  spec.name = std::move(name);
  spec.type = ParamType::kInt;
  spec.default_value = fmt::format("{}", default_value);
  spec.min = static_cast<double>(min);
  spec.max = static_cast<double>(max);
  spec.help = std::move(help);
  return spec;
}

ParamSpec ParamSpec::Bool(std::string name, bool default_value, std::string help) {
  ParamSpec spec;
  spec.name = std::move(name);
  spec.type = ParamType::kBool;
  spec.default_value = default_value ? "true" : "false";
  spec.help = std::move(help);
  return spec;
}

ParamSpec ParamSpec::Text(std::string name, std::string default_value, std::string help) {
  return Choice(std::move(name), std::move(default_value), {}, std::move(help));
}

ParamSpec ParamSpec::Choice(std::string name, std::string default_value,
                            std::vector<std::string> choices, std::string help) {
  ParamSpec spec;
  spec.name = std::move(name);
  spec.type = ParamType::kChoice;
  spec.default_value = std::move(default_value);
  spec.choices = std::move(choices);
  spec.help = std::move(help);
  return spec;
}

std::vector<std::string> ParamSpec::DescribeColumns() const {
  std::string range;
  switch (type) {
    case ParamType::kDouble:
      range = fmt::format("[{}, {}]", min, max);
      break;
    case ParamType::kInt:
      range = fmt::format("[{}, {}]", IntBound(min), IntBound(max));
      break;
    case ParamType::kBool:
      range = "true|false";
      break;
    case ParamType::kChoice:
      range = choices.empty() ? "text" : Join(choices, "|");
      break;
  }
  const std::string_view type_name =
      type == ParamType::kChoice && choices.empty() ? "text" : TypeName(type);
  return {name, std::string(type_name), default_value, range, help};
}

std::string ParamSpec::Describe() const {
  const std::vector<std::string> columns = DescribeColumns();
  // Minimum widths of the first four columns; a longer value pushes the rest right.
  constexpr std::size_t kWidths[] = {24, 7, 10, 24};
  std::string out;
  for (std::size_t i = 0; i < 4; ++i) {
    out += fmt::format("{:<{}}  ", columns[i], kWidths[i]);
  }
  return out + columns[4];
}

ParamValues ParamValues::Parse(const std::vector<ParamSpec>& specs, const RawParams& raw,
                               const std::string& where) {
  ParamValues out;
  for (const auto& [name, text] : raw) {
    bool known = false;
    for (const auto& spec : specs) known = known || spec.name == name;
    if (!known) {
      std::vector<std::string> valid;
      valid.reserve(specs.size());
      for (const auto& spec : specs) valid.push_back(spec.name);
      throw InputError(where, fmt::format("unknown parameter {} (valid: {})", QuoteExcerpt(name),
                                          valid.empty() ? "none" : Join(valid, ", ")));
    }
  }
  for (const auto& spec : specs) {
    auto it = raw.find(spec.name);
    const std::string& text = it == raw.end() ? spec.default_value : it->second;
    out.values_[spec.name] = Canonical(spec, text, where);
  }
  return out;
}

const std::string& ParamValues::Raw(std::string_view name) const {
  auto it = values_.find(name);
  if (it == values_.end()) {
    throw std::out_of_range(fmt::format("parameter '{}' was not declared", name));
  }
  return it->second;
}

// The stored text is canonical (written by Canonical above), so these parse without failing; the
// project's one parser reads it back (std::stod would throw on a subnormal value).
double ParamValues::GetDouble(std::string_view name) const {
  return ParseDouble(Raw(name), std::string(name));
}
long long ParamValues::GetInt(std::string_view name) const {
  return ParseInteger(Raw(name), std::numeric_limits<std::int64_t>::min(),
                      std::numeric_limits<std::int64_t>::max(), std::string(name));
}
bool ParamValues::GetBool(std::string_view name) const { return Raw(name) == "true"; }
const std::string& ParamValues::GetString(std::string_view name) const { return Raw(name); }

}  // namespace bb
