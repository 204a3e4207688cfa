#include "progress_option.h"

#include <unistd.h>

#include <iostream>

namespace bb::cli {

std::unique_ptr<ProgressReporter> MakeProgress(const ParsedArgs& parsed, const std::string& label,
                                               const std::string& unit, std::int64_t total,
                                               std::int64_t already_done) {
  ProgressOptions options;
  options.already_done = already_done;
  options.enabled = !parsed.has("quiet");
  options.terminal = ::isatty(STDERR_FILENO) == 1;
  return std::make_unique<ProgressReporter>(label, unit, total, std::cerr, options);
}

}  // namespace bb::cli
