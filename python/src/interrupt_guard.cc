#include "interrupt_guard.h"

#include <pybind11/pybind11.h>

#include <atomic>

namespace bb::python {
namespace {

std::atomic<bool> g_interrupted{false};
static_assert(std::atomic<bool>::is_always_lock_free);

void OnInterrupt(int /*signal*/) { g_interrupted.store(true); }

bool OnMainThread() {
  namespace py = pybind11;
  const py::module_ threading = py::module_::import("threading");
  return threading.attr("current_thread")().is(threading.attr("main_thread")());
}

}  // namespace

InterruptGuard::InterruptGuard() {
  if (!OnMainThread()) return;
  g_interrupted.store(false);
  struct sigaction action {};
  action.sa_handler = OnInterrupt;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESTART;
  installed_ = sigaction(SIGINT, &action, &previous_) == 0;
}

InterruptGuard::~InterruptGuard() {
  if (installed_) sigaction(SIGINT, &previous_, nullptr);
}

bool InterruptGuard::Requested() const { return installed_ && g_interrupted.load(); }

}  // namespace bb::python
