// The message a file reader gives for bad contents, checked for the shape every input error has:
// one line that starts with the file's path.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "bb/core/error.h"
#include "support/temp_dir.h"

namespace bb::testing {

// Writes `contents` to <dir>/<name>, calls read(path) and returns its InputError message with the
// path removed ("" and a test failure when it throws none, or when the message is not one line
// that starts with the path).
template <typename Read>
std::string FileErrorFor(const TempDir& dir, const std::string& name, const std::string& contents,
                         Read read) {
  const std::string path = dir.Write(name, contents);
  try {
    read(path);
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_EQ(message.find('\n'), std::string::npos) << "not one line: " << message;
    EXPECT_EQ(message.rfind(path, 0), 0u) << "does not name the file: " << message;
    return message.substr(std::min(message.size(), path.size()));
  }
  ADD_FAILURE() << "no InputError for:\n" << contents;
  return "";
}

}  // namespace bb::testing
