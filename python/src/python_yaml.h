// Python values as the YAML documents the file readers take, so that a model or a suite given as
// Python objects passes exactly the checks of its file and fails with the same messages (without
// a line and column: the document has none).
//
//   dict (str keys)           -> mapping
//   list, tuple, numpy array  -> sequence (a 2-D array: a list of rows)
//   bool, numpy bool          -> true / false
//   int, float, numpy number  -> the number's text (doubles round-trip exact; nan, inf as such,
//                                which the readers refuse as "not a finite number")
//   str                       -> a plain scalar
//   None                      -> null
#pragma once

#include <pybind11/pybind11.h>
#include <yaml-cpp/yaml.h>

#include <string>

namespace bb::python {

// ValueError "<where>: <key>: cannot be written in a document: <type>" for anything else.
YAML::Node ToYamlNode(const pybind11::handle& value, const std::string& where,
                      const std::string& key = "");

// The text of a scalar parameter value (bool true/false, numbers exact, str as is), for the
// estimators' and scenarios' **params; ValueError naming `key` for anything else.
std::string ParamText(const pybind11::handle& value, const std::string& key);

}  // namespace bb::python
