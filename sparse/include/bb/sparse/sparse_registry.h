// Sparse-track estimators by name: a factory over a SparseLinearModel, its declared parameters and
// its guarantee. The same shape and the same unknown-name message as bb::Registry
// (estimators/registry.h), kept apart because the factories take another model type.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "bb/core/belief.h"
#include "bb/core/params.h"
#include "bb/core/sparse_linear_model.h"
#include "bb/sparse/sparse_estimator.h"

namespace bb {

using SparseEstimatorFactory = std::function<std::unique_ptr<SparseEstimator>(
    const SparseLinearModel& model, const ParamValues& params)>;

struct SparseEstimatorInfo {
  std::string name;         // "sm-box"
  std::string description;  // one line
  Guarantee guarantee = Guarantee::kGuaranteed;
  std::vector<ParamSpec> params;
  SparseEstimatorFactory factory;
};

class SparseRegistry {
 public:
  // Throws std::invalid_argument if the name is empty or taken, or there is no factory.
  void Add(SparseEstimatorInfo info);
  bool Contains(std::string_view name) const;
  // Sorted.
  std::vector<std::string> names() const;
  // Throws InputError naming the unknown estimator and listing the valid ones.
  const SparseEstimatorInfo& Info(std::string_view name) const;
  // Validates `raw` against the declared parameters and the model (InputError), then calls the
  // factory.
  std::unique_ptr<SparseEstimator> Create(std::string_view name, const SparseLinearModel& model,
                                          const RawParams& raw = {}) const;

 private:
  std::vector<SparseEstimatorInfo> entries_;
};

// sm-box and kf-sparse.
const SparseRegistry& BuiltinSparseRegistry();

}  // namespace bb
