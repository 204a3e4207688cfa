// Command-line options of one command: "--name value", "--name=value", repeatable options,
// positional arguments, -h/--help. Every mistake is an InputError naming the option.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace bb::cli {

struct OptionSpec {
  std::string name;  // without the leading "--"
  bool repeatable = false;
  bool flag = false;  // takes no value ("--quiet"); has() tells whether it was given
};

struct ParsedArgs {
  std::vector<std::string> positional;
  std::map<std::string, std::vector<std::string>> values;  // option name -> values in order
  bool help = false;

  bool has(const std::string& name) const { return values.count(name) > 0; }
  // The single value of an option that must be present (InputError "--name: missing").
  const std::string& Required(const std::string& name) const;
};

// Options take a value unless they are flags. "--" ends the options. `command` prefixes messages
// ("run"). Errors: an unknown option (listing the valid ones), a missing or empty value, a repeated
// non-repeatable option, a stray "-x".
ParsedArgs ParseArgs(const std::vector<std::string>& args, const std::vector<OptionSpec>& specs,
                     const std::string& command);

// A whole number in [min, max] for the option `name` (InputError naming it otherwise).
int ParseIntOption(const std::string& name, const std::string& text, int min, int max);
// A seed in [0, kMaxSeed] (bb/core/number_text.h), the one seed range of every command.
std::uint64_t ParseSeedOption(const std::string& name, const std::string& text);

}  // namespace bb::cli
