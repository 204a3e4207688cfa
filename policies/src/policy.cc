#include "bb/policies/policy.h"

#include <fmt/format.h>

#include <stdexcept>

#include "bb/core/error.h"

namespace bb {

void Policy::Reset(const ControlContext& context, const PolicySources& sources) {
  const ActionSpace& actions = context.actions;
  if (actions.dim < 1) {
    throw std::invalid_argument(fmt::format("policy {}: the action space has no dimension", name_));
  }
  if (actions.kind == ActionSpace::Kind::kBox && actions.half_widths.size() != actions.dim) {
    throw std::invalid_argument(
        fmt::format("policy {}: the action box has {} half-widths for {} components", name_,
                    actions.half_widths.size(), actions.dim));
  }
  if (sources.state_dim < 1) {
    throw std::invalid_argument(
        fmt::format("policy {}: state dimension {}", name_, sources.state_dim));
  }
  if (needs_true_state() && !sources.true_state) {
    throw InputError(fmt::format("policy {}", name_),
                     "needs the true state, which the run does not pass");
  }
  DoReset(context, sources);
  action_dim_ = actions.dim;
  sources_ = sources;
}

void Policy::Act(const PolicyInput& input, Rng& rng, Eigen::Ref<Vec> action) {
  if (input.context == nullptr) throw std::invalid_argument("Policy::Act: no context");
  if (action.size() != action_dim_ || input.context->actions.dim != action_dim_) {
    throw std::invalid_argument(
        fmt::format("policy {}: action of {} entries, the policy was reset "
                    "for {}",
                    name_, action.size(), action_dim_));
  }
  if (sources_.belief && input.belief == nullptr) {
    throw std::invalid_argument(fmt::format("policy {}: no belief at this step", name_));
  }
  if (needs_true_state() &&
      (input.true_state == nullptr || input.true_state->size() != sources_.state_dim)) {
    throw std::invalid_argument(fmt::format("policy {}: no true state at this step", name_));
  }
  DoAct(input, rng, action);
}

}  // namespace bb
