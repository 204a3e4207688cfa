// Declared, validated named parameters (estimators, scenarios, noise generators).
//
// Every tunable is declared once with a type, a default, a range and one line of help, so that
// `beliefbench list` can print it, suites can set it, and a typo is an error that lists the valid
// names instead of a silently ignored key.
#pragma once

#include <limits>
#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace bb {

enum class ParamType { kDouble, kInt, kBool, kChoice };

struct ParamSpec {
  std::string name;
  ParamType type = ParamType::kDouble;
  std::string default_value;
  double min = -std::numeric_limits<double>::infinity();  // inclusive, numeric types only
  double max = std::numeric_limits<double>::infinity();   // inclusive, numeric types only
  std::vector<std::string> choices;                       // kChoice only; empty: free text
  std::string help;

  static ParamSpec Double(std::string name, double default_value, double min, double max,
                          std::string help);
  static ParamSpec Int(std::string name, long long default_value, long long min, long long max,
                       std::string help);
  static ParamSpec Bool(std::string name, bool default_value, std::string help);
  static ParamSpec Choice(std::string name, std::string default_value,
                          std::vector<std::string> choices, std::string help);
  // Free single-line text (a file path, a matrix literal): a kChoice with no listed choices, which
  // accepts any text without a line break. Declared as a choice so that every consumer that
  // handles choices (reports, suites) handles it unchanged; the estimator parses the text itself.
  static ParamSpec Text(std::string name, std::string default_value, std::string help);

  // The columns `beliefbench list` prints: name, type, default, range, help
  // ("confidence", "double", "0.99", "[0.5, 0.999999]", "belief set = ...").
  std::vector<std::string> DescribeColumns() const;
  // The columns on one line, padded to fixed widths and always at least two blanks apart.
  std::string Describe() const;
};

using RawParams = std::map<std::string, std::string>;

// A complete, validated set of values for a list of specs (defaults filled in).
class ParamValues {
 public:
  ParamValues() = default;
  // Throws InputError(where, ...) for an unknown name (the message lists the valid ones), a value
  // that does not parse as the declared type, or a value outside its range or choices.
  static ParamValues Parse(const std::vector<ParamSpec>& specs, const RawParams& raw,
                           const std::string& where);

  // Throw std::out_of_range (a programming error) for a name that was not declared.
  double GetDouble(std::string_view name) const;
  long long GetInt(std::string_view name) const;
  bool GetBool(std::string_view name) const;
  const std::string& GetString(std::string_view name) const;

  // Every parameter with its (canonical) text value, defaults included; for reports.
  const std::map<std::string, std::string, std::less<>>& values() const { return values_; }

 private:
  const std::string& Raw(std::string_view name) const;
  std::map<std::string, std::string, std::less<>> values_;
};

}  // namespace bb
