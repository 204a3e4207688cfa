// The UBB system model every estimator and scenario shares:
//   x+ = f(x, u) + w,  y = h(x) + v,  w in W, v in V, x_0 in X_0.
// A linear model (f = A x + B u, h = C x) is the fast path: `dynamics` and `observation` are null
// and the matrices of `linear` are the model. For a nonlinear model `dynamics` and/or
// `observation` are set and then take precedence; `linear` still carries the noise bounds and the
// initial set, and its A, B, C are the Jacobians at the nominal point (the initial-set centre,
// u = 0): they fix the dimensions and may serve as a starting point, never as the model.
#pragma once

#include <memory>
#include <string>

#include "bb/core/linear_model.h"
#include "bb/core/smooth_map.h"

namespace bb {

struct SystemModel {
  SystemModel() = default;
  // A linear model is a system model (implicit on purpose: every linear call site stays valid).
  SystemModel(LinearModel linear_model)  // NOLINT(google-explicit-constructor)
      : linear(std::move(linear_model)) {}

  LinearModel linear;
  std::shared_ptr<const SmoothMap> dynamics;     // null: f(x, u) = A x + B u
  std::shared_ptr<const SmoothMap> observation;  // null: h(x) = C x (input_dim 0)

  bool is_linear() const { return !dynamics && !observation; }
  bool has_linear_dynamics() const { return !dynamics; }
  bool has_linear_observation() const { return !observation; }
  int state_dim() const { return linear.state_dim(); }
  int input_dim() const { return linear.input_dim(); }
  int obs_dim() const { return linear.obs_dim(); }
  const NoiseBound& process_noise() const { return linear.process_noise; }
  const NoiseBound& observation_noise() const { return linear.observation_noise; }
  const Ellipsoid& initial_set() const { return linear.initial_set; }

  // out = f(x, u) (n entries) and jac = df/dx (n x n). Allocation-free.
  void Propagate(const VecRef& x, const VecRef& u, Eigen::Ref<Vec> out) const;
  void DynamicsJacobian(const VecRef& x, const VecRef& u, Eigen::Ref<Mat> jac) const;
  // out = h(x) (p entries) and jac = dh/dx (p x n). Allocation-free.
  void Observe(const VecRef& x, Eigen::Ref<Vec> out) const;
  void ObservationJacobian(const VecRef& x, Eigen::Ref<Mat> jac) const;

  // LinearModel::Validate plus the dimensions of the maps. Throws InputError naming the field.
  void Validate(const std::string& where = "model") const;
};

}  // namespace bb
