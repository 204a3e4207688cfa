// Errors for bad input. Expected outcomes of a step (inconsistent data, a degenerate shape) are a
// StepStatus, never an exception; exceptions are for misuse and bad input only.
#pragma once

#include <exception>
#include <stdexcept>
#include <string>
#include <utility>

namespace bb {

// Bad input from a user: a file, a key, a row, a parameter. what() is one line that names where
// the problem is ("model.yaml: A: expected 2 x 2, got 2 x 3"). The CLI prints it and exits 2.
class InputError : public std::runtime_error {
 public:
  // `where` names the file, key, row or parameter ("data.csv:14", "model.yaml: C").
  InputError(const std::string& where, const std::string& what)
      : std::runtime_error(where.empty() ? what : where + ": " + what) {}
};

// Runs `make` and returns its result; any failure other than an InputError (which already names
// its place) becomes an InputError at `where`: factories reject a combination with
// std::invalid_argument or std::runtime_error, and in a file or on the command line that is the
// user's input at `where`.
template <typename F>
auto InputErrorAt(const std::string& where, F&& make) {
  try {
    return std::forward<F>(make)();
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {
    throw InputError(where, e.what());
  }
}

// The what() of the exception `error` holds, "unknown exception" for one of another type: for
// a run that records a failure and goes on.
inline std::string ExceptionMessage(const std::exception_ptr& error) {
  try {
    std::rethrow_exception(error);
  } catch (const std::exception& e) {
    return e.what();
  } catch (...) {
    return "unknown exception";
  }
}

}  // namespace bb
