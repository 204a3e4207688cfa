#include "args.h"

#include <fmt/format.h>

#include <algorithm>

#include "bb/core/error.h"
#include "bb/core/number_text.h"
#include "bb/core/quote.h"

namespace bb::cli {

const std::string& ParsedArgs::Required(const std::string& name) const {
  const auto it = values.find(name);
  if (it == values.end()) throw InputError("--" + name, "missing (required)");
  return it->second.front();
}

ParsedArgs ParseArgs(const std::vector<std::string>& args, const std::vector<OptionSpec>& specs,
                     const std::string& command) {
  ParsedArgs out;
  std::vector<std::string> valid;
  for (const OptionSpec& spec : specs) valid.push_back("--" + spec.name);
  valid.push_back("--help");
  bool options_ended = false;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& arg = args[i];
    if (options_ended || arg.empty() || arg[0] != '-' || arg == "-") {
      out.positional.push_back(arg);
      continue;
    }
    if (arg == "--") {
      options_ended = true;
      continue;
    }
    if (arg == "-h" || arg == "--help") {
      out.help = true;
      continue;
    }
    if (arg.rfind("--", 0) != 0) {
      throw InputError(command, fmt::format("unknown option {} (valid: {})", QuoteExcerpt(arg),
                                            fmt::join(valid, ", ")));
    }
    const std::size_t eq = arg.find('=');
    const std::string name = arg.substr(2, eq == std::string::npos ? std::string::npos : eq - 2);
    const auto spec = std::find_if(specs.begin(), specs.end(),
                                   [&](const OptionSpec& s) { return s.name == name; });
    if (spec == specs.end()) {
      throw InputError(command, fmt::format("unknown option {} (valid: {})",
                                            QuoteExcerpt("--" + name), fmt::join(valid, ", ")));
    }
    std::string value;
    if (spec->flag) {
      if (eq != std::string::npos) throw InputError("--" + name, "takes no value");
    } else if (eq != std::string::npos) {
      value = arg.substr(eq + 1);
    } else if (i + 1 < args.size()) {
      value = args[++i];
    } else {
      throw InputError("--" + name, "needs a value");
    }
    // No option of beliefbench takes empty text ("--out ''" would otherwise fail later, in a
    // message that names no option).
    if (!spec->flag && value.empty()) throw InputError("--" + name, "empty value");
    auto& slot = out.values[name];
    if (!slot.empty() && !spec->repeatable) throw InputError("--" + name, "given more than once");
    slot.push_back(std::move(value));
  }
  return out;
}

int ParseIntOption(const std::string& name, const std::string& text, int min, int max) {
  return static_cast<int>(ParseInteger(text, min, max, "--" + name));
}

std::uint64_t ParseSeedOption(const std::string& name, const std::string& text) {
  return ParseSeed(text, "--" + name);
}

}  // namespace bb::cli
