// The beliefbench version, from CMake's PROJECT_VERSION.
#pragma once

#include <string_view>

namespace bb {

// "0.1.0": the project() version in the top-level CMakeLists.txt.
std::string_view Version();

}  // namespace bb
