// random: an action uniform over the task's action space (the bottom of the return scale).
#include <memory>

#include "bb/core/random.h"
#include "builtin_policies.h"

namespace bb::policies_internal {
namespace {

class RandomPolicy final : public Policy {
 public:
  RandomPolicy() : Policy("random") {}

 private:
  void DoReset(const ControlContext& /*context*/, const PolicySources& /*sources*/) override {}

  void DoAct(const PolicyInput& input, Rng& rng, Eigen::Ref<Vec> action) override {
    const ActionSpace& actions = input.context->actions;
    if (actions.kind == ActionSpace::Kind::kNormBall) {
      FillUniformInBall(rng, action);
      action *= actions.radius;
      return;
    }
    for (Eigen::Index i = 0; i < action.size(); ++i) {
      const double w = actions.half_widths(i);
      action(i) = Uniform(rng, -w, w);
    }
  }
};

}  // namespace

PolicyInfo RandomPolicyInfo() {
  PolicyInfo info;
  info.name = "random";
  info.description =
      "an action uniform over the action space (box or norm ball), from the "
      "episode's policy stream";
  info.factory = [](const ParamValues& /*params*/) -> std::unique_ptr<Policy> {
    return std::make_unique<RandomPolicy>();
  };
  return info;
}

}  // namespace bb::policies_internal
