// A command asked to stop (SIGINT, SIGTERM) before its work was done.
#pragma once

#include <stdexcept>

namespace bb {

// Thrown by long operations (RunSuite) when their stop callback says so. Not an error of the input
// or of the code: the CLI removes what it staged (`run` keeps its results database, to be resumed)
// and exits with the signal's status.
class Interrupted : public std::runtime_error {
 public:
  Interrupted() : std::runtime_error("interrupted") {}
};

}  // namespace bb
