// The beliefbench version, from CMake's PROJECT_VERSION.
#pragma once

#include <string_view>

namespace bb {

// "0.1.0": the project() version in the top-level CMakeLists.txt.
std::string_view Version();

// The git commit the build was made from ("1a2b3c4d5e6f", with "-dirty" when the working tree
// had changes), refreshed at every build; "unknown" outside a git checkout.
std::string_view GitCommit();

}  // namespace bb
