// The files a command reads, wherever they were named, so that --out can never replace one.
#pragma once

#include <filesystem>
#include <vector>

#include "bb/core/params.h"
#include "bb/suites/suite.h"

namespace bb::cli {

// The values of `params` that name an existing file (relative to the working directory, as the
// estimators and scenarios read them: sbm's gain_file, for example). A value that merely looks
// like a number never names one unless such a file exists, and protecting it then does no harm.
void AddInputFiles(const RawParams& params, std::vector<std::filesystem::path>& inputs);

// The suite file and every file named by a parameter of its entries.
std::vector<std::filesystem::path> SuiteInputFiles(const Suite& suite);

}  // namespace bb::cli
