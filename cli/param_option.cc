#include "param_option.h"

#include <fmt/format.h>

#include "bb/core/error.h"
#include "bb/core/quote.h"

namespace bb::cli {

RawParams ParseParamOption(const ParsedArgs& parsed, const std::string& option) {
  RawParams raw;
  if (!parsed.has(option)) return raw;
  for (const std::string& text : parsed.values.at(option)) {
    const std::size_t eq = text.find('=');
    if (eq == std::string::npos || eq == 0) {
      throw InputError("--" + option,
                       fmt::format("{} is not of the form name=value", QuoteExcerpt(text)));
    }
    const std::string name = text.substr(0, eq);
    if (!raw.emplace(name, text.substr(eq + 1)).second) {
      throw InputError(fmt::format("--{} {}", option, name), "given more than once");
    }
  }
  return raw;
}

}  // namespace bb::cli
