// A catalog of named definitions (an Info with name and declared params, and a factory taking
// validated ParamValues): the lookup shared by scenarios and noise generators.
#pragma once

#include <fmt/format.h>

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "bb/core/error.h"
#include "bb/core/params.h"
#include "bb/core/quote.h"

namespace bb::envs_internal {

// The infos of `defs`, in catalog order.
template <typename Info, typename Def>
std::vector<Info> InfosOf(const std::vector<Def>& defs) {
  std::vector<Info> out;
  for (const auto& def : defs) out.push_back(def.info);
  return out;
}

// Validates `raw` against the named definition's params and calls its factory (with `extra` after
// the parameters: a task's noise generator). Throws InputError naming `where` for an unknown name
// (listing the valid ones, `kind` says what they are) or a bad parameter.
template <typename Def, typename... Extra>
auto MakeFromCatalog(const std::vector<Def>& defs, const char* kind, const std::string& name,
                     const RawParams& raw, const std::string& where, Extra&&... extra) {
  std::vector<std::string> names;
  for (const auto& def : defs) {
    if (def.info.name == name) {
      return def.make(ParamValues::Parse(def.info.params, raw, fmt::format("{} {}", where, name)),
                      std::forward<Extra>(extra)...);
    }
    names.push_back(def.info.name);
  }
  throw InputError(where, fmt::format("unknown {} {} (valid: {})", kind, QuoteExcerpt(name),
                                      fmt::join(names, ", ")));
}

}  // namespace bb::envs_internal
