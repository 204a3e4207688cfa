// Built-in scenarios: a UBB system model (linear or nonlinear) with a known input schedule.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "bb/core/params.h"
#include "bb/core/system_model.h"

namespace bb {

class Scenario {
 public:
  virtual ~Scenario() = default;
  virtual const SystemModel& model() const = 0;
  // The known input u_t (input_dim entries; a deterministic excitation or zero). The built-ins
  // return u_j(t) = input_amplitude sin(2 pi t / input_period + phase_j) (phases per scenario, see
  // its description; all zero when input_amplitude = 0). Deterministic, defined for every t >= 0.
  virtual Vec Input(int t) const = 0;
  // Input(t) written into `u` (input_dim entries), the same values; the built-ins allocate
  // nothing here. The default copies Input(t).
  virtual void InputInto(int t, Eigen::Ref<Vec> u) const { u = Input(t); }
};

struct ScenarioInfo {
  std::string name;
  std::string description;
  std::vector<ParamSpec> params;
};

// constant-velocity, random-stable, scalar (linear); pendulum, van-der-pol (nonlinear).
const std::vector<ScenarioInfo>& Scenarios();
// Throws InputError(where, ...) for an unknown name (listing the valid ones) or a bad parameter.
std::unique_ptr<Scenario> MakeScenario(const std::string& name, const RawParams& raw,
                                       const std::string& where = "scenario");

}  // namespace bb
