// The built-in scenarios (private to envs; the public entry points are in scenario.h).
#pragma once

#include <memory>
#include <vector>

#include "bb/core/params.h"
#include "bb/envs/scenario.h"

namespace bb::envs_internal {

// A model with the known input u_j(t) = amplitude sin(2 pi t / period + phase_j),
// j = 0..m-1 (zero when amplitude is 0). Every built-in scenario is one of these.
class SinusoidInputScenario final : public Scenario {
 public:
  // phases has input_dim entries. Throws std::invalid_argument on a size mismatch or an
  // invalid model.
  SinusoidInputScenario(SystemModel model, double amplitude, double period,
                        std::vector<double> phases);
  const SystemModel& model() const override { return model_; }
  Vec Input(int t) const override;
  void InputInto(int t, Eigen::Ref<Vec> u) const override;

 private:
  SystemModel model_;
  double amplitude_;
  double period_;
  std::vector<double> phases_;
};

struct ScenarioDef {
  ScenarioInfo info;
  std::unique_ptr<Scenario> (*make)(const ParamValues& params);
};

ScenarioDef ConstantVelocityScenario();  // scenario_constant_velocity.cc
ScenarioDef RandomStableScenario();      // scenario_random_stable.cc
ScenarioDef ScalarScenario();            // scenario_scalar.cc
ScenarioDef PendulumScenario();          // scenario_pendulum.cc
ScenarioDef VanDerPolScenario();         // scenario_van_der_pol.cc
ScenarioDef SparseGridScenario();        // scenario_sparse_grid.cc

}  // namespace bb::envs_internal
