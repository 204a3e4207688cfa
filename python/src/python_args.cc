#include "python_args.h"

#include <fmt/format.h>

#include "array_convert.h"
#include "bb/core/error.h"
#include "bb/core/number_text.h"
#include "model_binding.h"

namespace bb::python {

namespace py = pybind11;

std::int64_t WholeNumber(const py::handle& value, std::int64_t min, std::int64_t max,
                         const std::string& where) {
  std::string text;
  if (py::isinstance<py::bool_>(value) || py::isinstance<py::float_>(value)) {
    // Their text ("True", "1.5", "20.0") is refused as the command line refuses it.
    text = py::str(value).cast<std::string>();
  } else if (PyIndex_Check(value.ptr()) != 0) {
    // The decimal text of the (arbitrarily large) integer: the parser reports a value beyond 64
    // bits as outside the range, like any other.
    const py::object index = py::reinterpret_steal<py::object>(PyNumber_Index(value.ptr()));
    if (!index) throw py::error_already_set();
    text = py::str(index).cast<std::string>();
  } else {
    throw InputError(where, fmt::format("expected a whole number, got {}", DescribeValue(value)));
  }
  return ParseInteger(text, min, max, where);
}

std::uint64_t SeedNumber(const py::handle& value, const std::string& where) {
  return static_cast<std::uint64_t>(
      WholeNumber(value, 0, static_cast<std::int64_t>(kMaxSeed), where));
}

std::string PathText(const py::handle& value, const std::string& where) {
  if (!py::isinstance<py::str>(value) && !py::hasattr(value, "__fspath__")) {
    throw InputError(
        where, fmt::format("expected a path (str or os.PathLike), got {}", DescribeValue(value)));
  }
  return py::str(py::module_::import("os").attr("fspath")(value));
}

RawParams ParamsFromDict(const py::handle& value, const std::string& argument,
                         const std::string& where) {
  if (value.is_none()) return {};
  if (!py::isinstance<py::dict>(value)) {
    throw InputError(argument,
                     fmt::format("expected a dict of parameters, got {}", DescribeValue(value)));
  }
  for (const auto& item : py::reinterpret_borrow<py::dict>(value)) {
    if (!py::isinstance<py::str>(item.first)) {
      throw InputError(argument, fmt::format("a parameter's name must be a str, got {}",
                                             DescribeValue(item.first)));
    }
  }
  return RawParamsFrom(py::reinterpret_borrow<py::kwargs>(value), where);
}

}  // namespace bb::python
