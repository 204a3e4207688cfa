// beliefbench.Model: a system model shared by the estimators, the data checks and the tasks made
// from it (the C++ objects keep references to it, so it is held by shared_ptr).
#pragma once

#include <pybind11/pybind11.h>

#include <memory>
#include <string>

#include "bb/core/params.h"
#include "bb/core/system_model.h"

namespace bb::python {

struct PyModel {
  std::shared_ptr<const SystemModel> model;
  std::string source;  // "Model(...)", the file, or "scenario NAME": for repr and messages
};

// The keyword arguments of an estimator or scenario call as the parameters' texts.
RawParams RawParamsFrom(const pybind11::kwargs& params, const std::string& where);

}  // namespace bb::python
