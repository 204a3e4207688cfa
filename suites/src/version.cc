#include "bb/suites/version.h"

#ifndef BB_VERSION
#error "BB_VERSION must be defined by the build (suites/CMakeLists.txt)"
#endif

namespace bb {

std::string_view Version() { return BB_VERSION; }

}  // namespace bb
