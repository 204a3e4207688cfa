// C++ errors as Python exceptions, with the one-line message the command line would print:
// bad input (InputError, std::invalid_argument from a factory) is a ValueError, a stopped run
// (Interrupted, after Ctrl-C) a KeyboardInterrupt; anything else keeps pybind11's mapping
// (std::exception: RuntimeError).
#include <pybind11/pybind11.h>

#include <stdexcept>

#include "bb/core/error.h"
#include "bb/suites/interrupted.h"
#include "bindings.h"

namespace bb::python {

namespace py = pybind11;

void BindErrors(py::module_& /*module*/) {
  // By value: pybind11 takes a plain function pointer of exactly this signature.
  py::register_exception_translator(
      [](std::exception_ptr error) {  // NOLINT(performance-unnecessary-value-param)
        try {
          if (error) std::rethrow_exception(error);
        } catch (const Interrupted&) {
          PyErr_SetNone(PyExc_KeyboardInterrupt);
        } catch (const InputError& e) {
          PyErr_SetString(PyExc_ValueError, e.what());
        } catch (const std::invalid_argument& e) {
          PyErr_SetString(PyExc_ValueError, e.what());
        }
      });
}

}  // namespace bb::python
