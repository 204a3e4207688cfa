// What every fuzz target checks besides the sanitizers (docs/fuzzing.md): a reader either returns
// a value that holds together or throws the one exception of its error contract, bb::InputError,
// with a one-line message that names the input. Anything else is a finding: an invariant that
// fails aborts with a message, and another exception type escapes LLVMFuzzerTestOneInput, which
// libFuzzer reports as a crash (std::terminate names the type and its what()).
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <utility>

#include "bb/core/error.h"

namespace bb::fuzz {

// The name every target gives its input, as a reader names the file in its messages.
inline constexpr const char* kWhere = "fuzz-input";

[[noreturn]] inline void Finding(const std::string& what) {
  std::fprintf(stderr, "fuzz finding: %s\n", what.c_str());
  std::abort();
}

inline void Check(bool holds, const char* what) {
  if (!holds) Finding(what);
}

inline std::string Text(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

// BB_FUZZ_SAY=1 in the environment: each input's outcome on stderr ("accepted" or the message),
// for checking what a new corpus file exercises (docs/fuzzing.md).
inline bool SayOutcome() {
  static const bool say = std::getenv("BB_FUZZ_SAY") != nullptr;
  return say;
}

// Calls read(); an InputError must be one line that starts with kWhere. Returns whether read()
// returned (the input was accepted).
template <typename Read>
bool AcceptsOrRejectsCleanly(Read&& read) {
  try {
    std::forward<Read>(read)();
    if (SayOutcome()) std::fprintf(stderr, "accepted\n");
    return true;
  } catch (const InputError& e) {
    const std::string message = e.what();
    if (SayOutcome()) std::fprintf(stderr, "rejected: %s\n", message.c_str());
    if (message.find_first_of("\n\r") != std::string::npos) {
      Finding("the InputError is not one line: " + message);
    }
    if (message.rfind(kWhere, 0) != 0) {
      Finding("the InputError does not name the input: " + message);
    }
    return false;
  }
}

}  // namespace bb::fuzz
