#include "bb/policies/learned_policy.h"

#include <fmt/format.h>

#include <cmath>

#include "bb/core/error.h"
#include "bb/policies/learned_input.h"

namespace bb {

LearnedPolicy::LearnedPolicy(std::shared_ptr<const PolicyFile> file, bool stochastic,
                             std::string where)
    : Policy("file"),
      file_(std::move(file)),
      stochastic_(stochastic),
      where_(std::move(where)),
      agent_(file_->MakeAgent()),
      workspace_(agent_.actor(), 1),
      input_(Vec::Zero(file_->input_dim)),
      normalized_(Mat::Zero(file_->input_dim, 1)) {}

void LearnedPolicy::DoReset(const ControlContext& context, const PolicySources& sources) {
  const PolicyFile& f = *file_;
  if (sources.features != f.features || sources.feature_dim != f.feature_dim) {
    throw InputError(where_,
                     fmt::format("trained on {} features of length {} (task {} behind estimator "
                                 "{}), this run gives {} features of length {}",
                                 ToString(f.features), f.feature_dim, f.task, f.estimator,
                                 ToString(sources.features), sources.feature_dim));
  }
  if (context.actions.dim != f.action_dim) {
    throw InputError(where_, fmt::format("trained on {} action components (task {}), this task "
                                         "has {}",
                                         f.action_dim, f.task, context.actions.dim));
  }
  if (context.target.size() != 2) {
    throw InputError(where_, "the task has no planar target, which the policy's input needs");
  }
}

void LearnedPolicy::DoAct(const PolicyInput& input, Rng& rng, Eigen::Ref<Vec> action) {
  if (input.features == nullptr) throw std::invalid_argument("policy file: no features");
  WriteLearnedInput(file_->features, *input.features, *input.context, input_);
  file_->normalizer.Normalize(input_, normalized_.col(0));
  agent_.actor().Forward(file_->params.data() + agent_.actor_offset(), normalized_, workspace_);
  action = workspace_.output.col(0);
  if (stochastic_) {
    for (Eigen::Index i = 0; i < action.size(); ++i) {
      action(i) += std::exp(file_->params(agent_.log_std_offset() + i)) * StandardNormal(rng);
    }
  }
}

namespace policies_internal {

PolicyInfo FilePolicyInfo() {
  PolicyInfo info;
  info.name = "file";
  info.description =
      "a trained policy read from a policy file (beliefbench train): the actor network's mean "
      "action on the normalised features, or a sample with stochastic";
  info.params = {
      ParamSpec::Text("path", "", "the policy file (JSON) written by beliefbench train"),
      ParamSpec::Bool("stochastic", false,
                      "sample the Gaussian policy instead of acting on its mean"),
  };
  info.factory = [](const ParamValues& params) -> std::unique_ptr<Policy> {
    const std::string& path = params.GetString("path");
    if (path.empty()) throw InputError("policy file", "params.path is required");
    auto file = std::make_shared<const PolicyFile>(ReadPolicyFile(path));
    return std::make_unique<LearnedPolicy>(std::move(file), params.GetBool("stochastic"),
                                           "policy " + path);
  };
  return info;
}

}  // namespace policies_internal
}  // namespace bb
