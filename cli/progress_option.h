// The --quiet option and the progress line on stderr that it turns off (reports/progress.h).
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "args.h"
#include "bb/reports/progress.h"

namespace bb::cli {

inline const OptionSpec kQuietOption = {"quiet", /*repeatable=*/false, /*flag=*/true};

// A reporter on std::cerr: off with --quiet, in place when stderr is a terminal, plain lines
// otherwise. `already_done`: work an interrupted run finished (ProgressOptions::already_done).
std::unique_ptr<ProgressReporter> MakeProgress(const ParsedArgs& parsed, const std::string& label,
                                               const std::string& unit, std::int64_t total,
                                               std::int64_t already_done = 0);

}  // namespace bb::cli
