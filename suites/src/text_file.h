// Reading a whole text file (private to suites/).
#pragma once

#include <string>

namespace bb::suites_internal {

// The file's bytes. InputError(path, reason) when it is missing, a directory or unreadable.
std::string ReadTextFile(const std::string& path);

}  // namespace bb::suites_internal
