#include "python_yaml.h"

#include <fmt/format.h>
#include <pybind11/numpy.h>

#include <cmath>
#include <optional>

#include "array_convert.h"
#include "bb/core/error.h"

namespace bb::python {

namespace py = pybind11;

namespace {

std::string NumberText(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  return fmt::format("{}", value);
}

std::string JoinKey(const std::string& key, const std::string& part) {
  return key.empty() ? part : key + part;
}

bool IsNumpyBool(const py::handle& value) {
  return py::isinstance(value, py::module_::import("numpy").attr("bool_"));
}

bool IsNumpyInteger(const py::handle& value) {
  return py::isinstance(value, py::module_::import("numpy").attr("integer"));
}

// A scalar's text, or nothing for a value that is not a scalar.
std::optional<std::string> ScalarText(const py::handle& value) {
  if (py::isinstance<py::bool_>(value) || IsNumpyBool(value)) {
    return value.cast<bool>() ? "true" : "false";
  }
  if (py::isinstance<py::int_>(value) || IsNumpyInteger(value)) {
    return py::str(py::int_(py::reinterpret_borrow<py::object>(value))).cast<std::string>();
  }
  if (py::isinstance<py::float_>(value) ||
      py::isinstance(value, py::module_::import("numpy").attr("floating"))) {
    return NumberText(value.cast<double>());
  }
  if (py::isinstance<py::str>(value)) return value.cast<std::string>();
  return std::nullopt;
}

}  // namespace

YAML::Node ToYamlNode(const py::handle& value, const std::string& where, const std::string& key) {
  if (value.is_none()) return YAML::Node(YAML::NodeType::Null);
  if (const std::optional<std::string> text = ScalarText(value)) return YAML::Node(*text);
  if (py::isinstance<py::dict>(value)) {
    YAML::Node map(YAML::NodeType::Map);
    for (const auto& [name, item] : py::reinterpret_borrow<py::dict>(value)) {
      if (!py::isinstance<py::str>(name)) {
        throw InputError(where,
                         fmt::format("{}: a key must be a str, got {}",
                                     key.empty() ? "the top level" : key, DescribeValue(name)));
      }
      const std::string name_text = name.cast<std::string>();
      map[name_text] =
          ToYamlNode(item, where, key.empty() ? name_text : fmt::format("{}.{}", key, name_text));
    }
    return map;
  }
  if (py::isinstance<py::list>(value) || py::isinstance<py::tuple>(value)) {
    YAML::Node sequence(YAML::NodeType::Sequence);
    std::size_t i = 0;
    for (const py::handle item : value) {
      sequence.push_back(ToYamlNode(item, where, JoinKey(key, fmt::format("[{}]", i++))));
    }
    return sequence;
  }
  if (py::isinstance<py::array>(value)) {
    // Through tolist(): numpy's own conversion to nested lists of Python numbers.
    const py::array array = py::reinterpret_borrow<py::array>(value);
    const char kind = array.dtype().kind();
    if (kind == 'f' || kind == 'i' || kind == 'u' || kind == 'b') {
      return ToYamlNode(array.attr("tolist")(), where, key);
    }
  }
  throw InputError(where, fmt::format("{}: cannot be written in a document: {}",
                                      key.empty() ? "the top level" : key, DescribeValue(value)));
}

std::string ParamText(const py::handle& value, const std::string& key) {
  if (const std::optional<std::string> text = ScalarText(value)) return *text;
  throw InputError(key,
                   fmt::format("expected a number, a bool or a str, got {}", DescribeValue(value)));
}

}  // namespace bb::python
