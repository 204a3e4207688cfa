#include "bb/core/params.h"

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <stdexcept>

#include "bb/core/error.h"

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

bool ParseDouble(const std::string& text, double& out) {
  const char* end = text.data() + text.size();
  auto [ptr, ec] = std::from_chars(text.data(), end, out);
  return ec == std::errc() && ptr == end && std::isfinite(out);
}

bool ParseInt(const std::string& text, long long& out) {
  const char* end = text.data() + text.size();
  auto [ptr, ec] = std::from_chars(text.data(), end, out);
  return ec == std::errc() && ptr == end;
}

// Canonical text of a value: what reports show and what Get* parse back.
std::string Canonical(const ParamSpec& spec, const std::string& text, const std::string& where) {
  const std::string field = where + ": " + spec.name;
  switch (spec.type) {
    case ParamType::kDouble: {
      double value = 0;
      if (!ParseDouble(text, value)) {
        throw InputError(field, fmt::format("'{}' is not a finite number", text));
      }
      if (value < spec.min || value > spec.max) {
        throw InputError(field, fmt::format("{} is outside [{}, {}]", text, spec.min, spec.max));
      }
      return fmt::format("{}", value);
    }
    case ParamType::kInt: {
      long long value = 0;
      if (!ParseInt(text, value)) {
        throw InputError(field, fmt::format("'{}' is not an integer", text));
      }
      if (static_cast<double>(value) < spec.min || static_cast<double>(value) > spec.max) {
        throw InputError(field, fmt::format("{} is outside [{}, {}]", text, spec.min, spec.max));
      }
      return fmt::format("{}", value);
    }
    case ParamType::kBool:
      if (text == "true" || text == "1" || text == "yes" || text == "on") return "true";
      if (text == "false" || text == "0" || text == "no" || text == "off") return "false";
      throw InputError(field, fmt::format("'{}' is not a boolean (true or false)", text));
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
      throw InputError(field,
                       fmt::format("'{}' is not one of: {}", text, Join(spec.choices, ", ")));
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

std::string ParamSpec::Describe() const {
  std::string range;
  switch (type) {
    case ParamType::kDouble:
    case ParamType::kInt:
      range = fmt::format("[{}, {}]", min, max);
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
  return fmt::format("{:<24} {:<7} {:<10} {:<24} {}", name, type_name, default_value, range, help);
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
      throw InputError(where, fmt::format("unknown parameter '{}' (valid: {})", name,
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

double ParamValues::GetDouble(std::string_view name) const { return std::stod(Raw(name)); }
long long ParamValues::GetInt(std::string_view name) const { return std::stoll(Raw(name)); }
bool ParamValues::GetBool(std::string_view name) const { return Raw(name) == "true"; }
const std::string& ParamValues::GetString(std::string_view name) const { return Raw(name); }

}  // namespace bb
