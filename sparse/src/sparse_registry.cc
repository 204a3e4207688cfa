#include "bb/sparse/sparse_registry.h"

#include <fmt/format.h>

#include <algorithm>
#include <stdexcept>

#include "bb/core/error.h"
#include "bb/core/quote.h"
#include "bb/sparse/kf_sparse.h"
#include "bb/sparse/sparse_sm_box.h"

namespace bb {

void SparseRegistry::Add(SparseEstimatorInfo info) {
  if (info.name.empty()) throw std::invalid_argument("SparseRegistry::Add: empty estimator name");
  if (Contains(info.name)) {
    throw std::invalid_argument(
        fmt::format("SparseRegistry::Add: '{}' is already registered", info.name));
  }
  if (!info.factory) {
    throw std::invalid_argument(fmt::format("SparseRegistry::Add: '{}' has no factory", info.name));
  }
  entries_.push_back(std::move(info));
}

bool SparseRegistry::Contains(std::string_view name) const {
  return std::any_of(entries_.begin(), entries_.end(),
                     [&](const SparseEstimatorInfo& e) { return e.name == name; });
}

std::vector<std::string> SparseRegistry::names() const {
  std::vector<std::string> out;
  for (const auto& entry : entries_) out.push_back(entry.name);
  std::sort(out.begin(), out.end());
  return out;
}

const SparseEstimatorInfo& SparseRegistry::Info(std::string_view name) const {
  for (const auto& entry : entries_) {
    if (entry.name == name) return entry;
  }
  throw InputError("estimator", fmt::format("unknown sparse estimator {} (valid: {})",
                                            QuoteExcerpt(name), fmt::join(names(), ", ")));
}

std::unique_ptr<SparseEstimator> SparseRegistry::Create(std::string_view name,
                                                        const SparseLinearModel& model,
                                                        const RawParams& raw) const {
  const SparseEstimatorInfo& info = Info(name);
  const ParamValues params =
      ParamValues::Parse(info.params, raw, fmt::format("estimator {}", name));
  model.Validate();
  return info.factory(model, params);
}

const SparseRegistry& BuiltinSparseRegistry() {
  static const SparseRegistry registry = [] {
    SparseRegistry r;
    RegisterSparseSmBox(r);
    RegisterKfSparse(r);
    return r;
  }();
  return registry;
}

}  // namespace bb
