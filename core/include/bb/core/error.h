// Errors for bad input. Expected outcomes of a step (inconsistent data, a degenerate shape) are a
// StepStatus, never an exception; exceptions are for misuse and bad input only.
#pragma once

#include <stdexcept>
#include <string>

namespace bb {

// Bad input from a user: a file, a key, a row, a parameter. what() is one line that names where
// the problem is ("model.yaml: A: expected 2 x 2, got 2 x 3"). The CLI prints it and exits 2.
class InputError : public std::runtime_error {
 public:
  // `where` names the file, key, row or parameter ("data.csv:14", "model.yaml: C").
  InputError(const std::string& where, const std::string& what)
      : std::runtime_error(where.empty() ? what : where + ": " + what) {}
};

}  // namespace bb
