#include "bb/estimators/registry.h"

#include <fmt/format.h>

#include <algorithm>
#include <stdexcept>

#include "bb/core/error.h"
#include "bb/core/quote.h"
#include "bb/estimators/gaussian/ekf.h"
#include "bb/estimators/gaussian/kf.h"
#include "bb/estimators/gaussian/ukf.h"
#include "bb/estimators/particle/pf.h"
#include "bb/estimators/set_membership/sbm.h"
#include "bb/estimators/set_membership/sm_box.h"
#include "bb/estimators/set_membership/sm_ellipsoid.h"
#include "bb/estimators/set_membership/sm_sdp.h"

namespace bb {

void Registry::Add(EstimatorInfo info) {
  if (info.name.empty()) throw std::invalid_argument("Registry::Add: empty estimator name");
  if (Contains(info.name)) {
    throw std::invalid_argument(
        fmt::format("Registry::Add: '{}' is already registered", info.name));
  }
  if (!info.factory) {
    throw std::invalid_argument(fmt::format("Registry::Add: '{}' has no factory", info.name));
  }
  entries_.push_back(std::move(info));
}

bool Registry::Contains(std::string_view name) const {
  return std::any_of(entries_.begin(), entries_.end(),
                     [&](const EstimatorInfo& e) { return e.name == name; });
}

std::vector<std::string> Registry::names() const {
  std::vector<std::string> out;
  for (const auto& entry : entries_) out.push_back(entry.name);
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<std::string> Registry::NonlinearNames() const {
  std::vector<std::string> out;
  for (const auto& entry : entries_) {
    if (entry.accepts_nonlinear) out.push_back(entry.name);
  }
  std::sort(out.begin(), out.end());
  return out;
}

const EstimatorInfo& Registry::Info(std::string_view name) const {
  for (const auto& entry : entries_) {
    if (entry.name == name) return entry;
  }
  throw InputError("estimator", fmt::format("unknown estimator {} (valid: {})", QuoteExcerpt(name),
                                            fmt::join(names(), ", ")));
}

std::unique_ptr<Estimator> Registry::Create(std::string_view name, const SystemModel& model,
                                            const RawParams& raw) const {
  const EstimatorInfo& info = Info(name);
  const ParamValues params =
      ParamValues::Parse(info.params, raw, fmt::format("estimator {}", name));
  model.Validate();
  if (!model.is_linear() && !info.accepts_nonlinear) {
    throw InputError(fmt::format("estimator {}", name),
                     fmt::format("needs a linear model; this model is nonlinear (estimators that "
                                 "accept one: {})",
                                 fmt::join(NonlinearNames(), ", ")));
  }
  return info.factory(model, params);
}

void RegisterBuiltinEstimators(Registry& registry) {
  RegisterSmEllipsoid(registry);
  RegisterSmSdp(registry);
  RegisterSbm(registry);
  RegisterSmBox(registry);
  RegisterKalmanFilter(registry);
  RegisterExtendedKalmanFilter(registry);
  RegisterUnscentedKalmanFilter(registry);
  RegisterParticleFilter(registry);
}

const Registry& BuiltinRegistry() {
  static const Registry registry = [] {
    Registry r;
    RegisterBuiltinEstimators(r);
    return r;
  }();
  return registry;
}

}  // namespace bb
