#include "param_dict.h"

#include <pybind11/stl.h>

#include <string>

namespace bb::python {

namespace py = pybind11;

py::dict ParamDict(const ParamSpec& spec) {
  py::dict out;
  out["name"] = spec.name;
  // The type's name as `beliefbench list` prints it (double, int, bool, choice): the second of
  // the listing's columns, so both say the same.
  out["type"] = spec.DescribeColumns()[1];
  out["default"] = spec.default_value;
  if (spec.type == ParamType::kDouble || spec.type == ParamType::kInt) {
    out["min"] = spec.min;
    out["max"] = spec.max;
  }
  if (spec.type == ParamType::kChoice && !spec.choices.empty()) out["choices"] = spec.choices;
  out["help"] = spec.help;
  return out;
}

py::list ParamList(const std::vector<ParamSpec>& specs) {
  py::list out;
  for (const ParamSpec& spec : specs) out.append(ParamDict(spec));
  return out;
}

}  // namespace bb::python
