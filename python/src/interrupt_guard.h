// Ctrl-C during a long call that runs with the GIL released (run_suite, falsify): Python's own
// SIGINT handler only sets a flag that the interpreter reads when it next runs Python code, so for
// the call's duration a handler of ours records the signal for the C++ work loop to poll, and the
// call then raises KeyboardInterrupt. Only on Python's main thread, where the interpreter delivers
// signals; elsewhere the guard does nothing and the call runs to its end.
#pragma once

#include <csignal>

namespace bb::python {

class InterruptGuard {
 public:
  // Call with the GIL held (it asks the interpreter which thread this is).
  InterruptGuard();
  ~InterruptGuard();
  InterruptGuard(const InterruptGuard&) = delete;
  InterruptGuard& operator=(const InterruptGuard&) = delete;

  // Whether SIGINT arrived since the guard was made (always false off the main thread). Reads an
  // atomic: any thread may poll it.
  bool Requested() const;

 private:
  bool installed_ = false;
  struct sigaction previous_ {};
};

}  // namespace bb::python
