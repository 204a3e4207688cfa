#include "param_dict.h"

#include <pybind11/stl.h>

#include <string>
#include <string_view>

namespace bb::python {

namespace py = pybind11;

namespace {

std::string_view TypeName(ParamType type) {
  switch (type) {
    case ParamType::kDouble:
      return "double";
    case ParamType::kInt:
      return "int";
    case ParamType::kBool:
      return "bool";
    case ParamType::kChoice:
      break;
  }
  return "choice";
}

}  // namespace

py::dict ParamDict(const ParamSpec& spec) {
  py::dict out;
  out["name"] = spec.name;
  out["type"] = std::string(TypeName(spec.type));
  out["default"] = spec.default_value;
  if (spec.type == ParamType::kDouble || spec.type == ParamType::kInt) {
    out["min"] = spec.min;
    out["max"] = spec.max;
  }
  if (spec.type == ParamType::kChoice) out["choices"] = spec.choices;
  out["help"] = spec.help;
  return out;
}

py::list ParamList(const std::vector<ParamSpec>& specs) {
  py::list out;
  for (const ParamSpec& spec : specs) out.append(ParamDict(spec));
  return out;
}

}  // namespace bb::python
