// Repeatable "--<option> name=value" options (estimator or scenario parameters).
#pragma once

#include <string>

#include "args.h"
#include "bb/core/params.h"

namespace bb::cli {

// The name=value pairs given to --<option>, in a map. InputError naming the option for a value
// without '=' or with an empty name, and for a name given twice.
RawParams ParseParamOption(const ParsedArgs& parsed, const std::string& option);

}  // namespace bb::cli
