#include "bb/core/system_model.h"

#include <fmt/format.h>

#include "bb/core/error.h"

namespace bb {
namespace {

// The observation map takes no input; a size-0 vector wraps nothing and never allocates.
const Vec& NoInput() {
  static const Vec empty;
  return empty;
}

void CheckMap(const std::string& where, const char* field, const SmoothMap& map, int n, int m,
              int k) {
  if (map.state_dim() != n || map.input_dim() != m || map.out_dim() != k) {
    throw InputError(fmt::format("{}: {}", where, field),
                     fmt::format("map is ({} states, {} inputs) -> {}, expected ({}, {}) -> {}",
                                 map.state_dim(), map.input_dim(), map.out_dim(), n, m, k));
  }
}

}  // namespace

void SystemModel::Propagate(const VecRef& x, const VecRef& u, Eigen::Ref<Vec> out) const {
  if (dynamics) {
    dynamics->Evaluate(x, u, out);
    return;
  }
  out.noalias() = linear.A * x;
  if (linear.B.cols() > 0) out.noalias() += linear.B * u;
}

void SystemModel::DynamicsJacobian(const VecRef& x, const VecRef& u, Eigen::Ref<Mat> jac) const {
  if (dynamics) {
    dynamics->Jacobian(x, u, jac);
  } else {
    jac = linear.A;
  }
}

void SystemModel::Observe(const VecRef& x, Eigen::Ref<Vec> out) const {
  if (observation) {
    observation->Evaluate(x, NoInput(), out);
  } else {
    out.noalias() = linear.C * x;
  }
}

void SystemModel::ObservationJacobian(const VecRef& x, Eigen::Ref<Mat> jac) const {
  if (observation) {
    observation->Jacobian(x, NoInput(), jac);
  } else {
    jac = linear.C;
  }
}

void SystemModel::Validate(const std::string& where) const {
  linear.Validate(where);
  if (dynamics) CheckMap(where, "dynamics", *dynamics, state_dim(), input_dim(), state_dim());
  if (observation) CheckMap(where, "observation", *observation, state_dim(), 0, obs_dim());
}

}  // namespace bb
