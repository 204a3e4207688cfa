// A parameter's description as a Python dict, the one shape of the catalog listings
// (estimators(), tasks()): name, type (double, int, bool, choice, text), default, min and max
// (numbers) or choices, help.
#pragma once

#include <pybind11/pybind11.h>

#include <vector>

#include "bb/core/params.h"

namespace bb::python {

pybind11::dict ParamDict(const ParamSpec& spec);
// ParamDict of each, in order.
pybind11::list ParamList(const std::vector<ParamSpec>& specs);

}  // namespace bb::python
