// The parts of the Python module `beliefbench._core`, one function per file, called in order by
// module.cc. Each adds its classes and functions to the module.
#pragma once

#include <pybind11/pybind11.h>

namespace bb::python {

void BindErrors(pybind11::module_& module);
void BindModel(pybind11::module_& module);
void BindEstimators(pybind11::module_& module);
void BindEstimate(pybind11::module_& module);
void BindSuite(pybind11::module_& module);
void BindTasks(pybind11::module_& module);
void BindFalsify(pybind11::module_& module);

}  // namespace bb::python
