#include "bb/envs/scenario.h"

#include <fmt/format.h>

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "bb/core/error.h"
#include "catalog.h"
#include "scenario_impl.h"

namespace bb {
namespace envs_internal {

SinusoidInputScenario::SinusoidInputScenario(SystemModel model, double amplitude, double period,
                                             std::vector<double> phases)
    : model_(std::move(model)), amplitude_(amplitude), period_(period), phases_(std::move(phases)) {
  if (static_cast<int>(phases_.size()) != model_.input_dim()) {
    throw std::invalid_argument("SinusoidInputScenario: one phase per input component");
  }
  if (!(period_ > 0)) throw std::invalid_argument("SinusoidInputScenario: period must be > 0");
  model_.Validate("scenario");
}

Vec SinusoidInputScenario::Input(int t) const {
  Vec u(model_.input_dim());
  InputInto(t, u);
  return u;
}

void SinusoidInputScenario::InputInto(int t, Eigen::Ref<Vec> u) const {
  if (amplitude_ == 0) {
    u.setZero();
    return;
  }
  for (int j = 0; j < u.size(); ++j) {
    u(j) = amplitude_ * std::sin(2 * std::numbers::pi * t / period_ + phases_[j]);
  }
}

}  // namespace envs_internal

namespace {

const std::vector<envs_internal::ScenarioDef>& Definitions() {
  static const std::vector<envs_internal::ScenarioDef> defs = {
      envs_internal::ConstantVelocityScenario(), envs_internal::RandomStableScenario(),
      envs_internal::ScalarScenario(),           envs_internal::PendulumScenario(),
      envs_internal::VanDerPolScenario(),        envs_internal::SparseGridScenario(),
  };
  return defs;
}

}  // namespace

const std::vector<ScenarioInfo>& Scenarios() {
  static const std::vector<ScenarioInfo> infos =
      envs_internal::InfosOf<ScenarioInfo>(Definitions());
  return infos;
}

std::unique_ptr<Scenario> MakeScenario(const std::string& name, const RawParams& raw,
                                       const std::string& where) {
  return envs_internal::MakeFromCatalog(Definitions(), "scenario", name, raw, where);
}

}  // namespace bb
