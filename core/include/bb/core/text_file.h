// Reading a user's text file (model, data, suite, gain file) whole, with one-line errors.
#pragma once

#include <string>

namespace bb {

// The file's contents, byte for byte. InputError(path, ...) when it does not exist, is a
// directory, cannot be opened (with the system's reason) or fails while being read.
std::string ReadTextFile(const std::string& path);

}  // namespace bb
