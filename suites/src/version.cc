#include "bb/suites/version.h"

#include "bb_git_commit.h"  // generated at build time (suites/CMakeLists.txt)

#ifndef BB_VERSION
#error "BB_VERSION must be defined by the build (suites/CMakeLists.txt)"
#endif

namespace bb {

std::string_view Version() { return BB_VERSION; }

std::string_view GitCommit() { return BB_GIT_COMMIT; }

}  // namespace bb
