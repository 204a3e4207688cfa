// Which instance of a set-membership estimator a registry entry builds (sm-ellipsoid, sbm): one
// with the state dimension known at compile time for linear dynamics with n in {2, 3, 4, 6} (the
// sizes SetPredictorT, which both share, is compiled for), the dynamic-size one otherwise; the
// `impl` parameter overrides the choice. One rule, one parameter text and one error for both.
#pragma once

#include <fmt/format.h>

#include <Eigen/Core>
#include <memory>
#include <string>

#include "bb/core/error.h"
#include "bb/core/params.h"
#include "bb/core/system_model.h"
#include "bb/estimators/estimator.h"

namespace bb::set_membership_internal {

inline ParamSpec ImplParam() {
  return ParamSpec::Choice("impl", "auto", {"auto", "fixed", "dynamic"},
                           "auto: compile-time sizes for linear dynamics with n in {2, 3, 4, 6}, "
                           "else dynamic; same filter to round-off");
}

// EstimatorT<N>(model, options) for the instance `impl` asks for. `impl` = "fixed" where no
// instance exists is an InputError naming "estimator <name>: impl".
template <template <int> class EstimatorT, typename Options>
std::unique_ptr<Estimator> MakeInstance(const std::string& name, const SystemModel& model,
                                        const Options& options, const std::string& impl) {
  if (impl != "dynamic" && model.has_linear_dynamics()) {
    switch (model.state_dim()) {
      case 2:
        return std::make_unique<EstimatorT<2>>(model, options);
      case 3:
        return std::make_unique<EstimatorT<3>>(model, options);
      case 4:
        return std::make_unique<EstimatorT<4>>(model, options);
      case 6:
        return std::make_unique<EstimatorT<6>>(model, options);
      default:
        break;
    }
  }
  if (impl == "fixed") {
    throw InputError(
        fmt::format("estimator {}: impl", name),
        fmt::format("no fixed-size instance for n = {}{} (use auto or dynamic; "
                    "docs/estimators/{}.md lists the sizes)",
                    model.state_dim(),
                    model.has_linear_dynamics() ? "" : " with nonlinear dynamics", name));
  }
  return std::make_unique<EstimatorT<Eigen::Dynamic>>(model, options);
}

}  // namespace bb::set_membership_internal
