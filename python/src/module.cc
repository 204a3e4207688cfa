// beliefbench._core: the C++ side of the Python package (python/beliefbench/__init__.py re-exports
// it). docs/python.md is the user's reference.
#include <pybind11/pybind11.h>

#include "bindings.h"

PYBIND11_MODULE(_core, module) {
  module.doc() =
      "beliefbench's estimators, verification tools and closed-loop tasks (see docs/python.md)";
  bb::python::BindErrors(module);
  bb::python::BindModel(module);
  bb::python::BindEstimators(module);
  bb::python::BindEstimate(module);
  bb::python::BindSuite(module);
  bb::python::BindTasks(module);
  bb::python::BindFalsify(module);
}
