// Reading a user's text file whole (private to envs).
#pragma once

#include <string>

namespace bb::envs_internal {

// The file's contents. InputError(path, ...) when it does not exist, is a directory or cannot be
// read.
std::string ReadTextFile(const std::string& path);

}  // namespace bb::envs_internal
