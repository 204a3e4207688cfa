// beliefbench.Estimator: one C++ estimator with the model it was made for.
#pragma once

#include <memory>
#include <string>

#include "bb/estimators/estimator.h"
#include "bb/estimators/registry.h"
#include "model_binding.h"

namespace bb::python {

struct PyEstimator {
  std::shared_ptr<const SystemModel> model;  // the estimator may keep references into it
  std::unique_ptr<Estimator> estimator;
  const EstimatorInfo* info = nullptr;
  RawParams params;  // as given, for repr and for making the same estimator again
};

// Registry::Create with the keyword parameters, then Reset to the model's initial set.
PyEstimator MakeEstimator(const std::string& name, const PyModel& model, const RawParams& params);

}  // namespace bb::python
