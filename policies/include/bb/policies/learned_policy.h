// A trained policy acting: the input (learned_input.h) normalised with the frozen statistics of
// training, the actor network, and its Gaussian's mean as the action (deterministic, the default
// for evaluation) or a sample from the episode's policy stream (stochastic, as in training).
//
// Registered as `file` with parameters `path` (a policy file, policy_file.h) and `stochastic`.
// Reset refuses a run whose feature map, feature length, state or action dimension differs from
// the ones the policy was trained on, with one line saying what does not match.
#pragma once

#include <memory>
#include <string>

#include "bb/policies/actor_critic.h"
#include "bb/policies/mlp.h"
#include "bb/policies/policy.h"
#include "bb/policies/policy_file.h"
#include "bb/policies/registry.h"

namespace bb {

class LearnedPolicy final : public Policy {
 public:
  // `where` names the policy in messages (its file path).
  LearnedPolicy(std::shared_ptr<const PolicyFile> file, bool stochastic, std::string where);

  const PolicyFile& file() const { return *file_; }

 private:
  void DoReset(const ControlContext& context, const PolicySources& sources) override;
  void DoAct(const PolicyInput& input, Rng& rng, Eigen::Ref<Vec> action) override;

  std::shared_ptr<const PolicyFile> file_;
  bool stochastic_;
  std::string where_;
  ActorCritic agent_;
  Mlp::Workspace workspace_;
  Vec input_;
  Mat normalized_;  // one column: the network's batch of one
};

namespace policies_internal {
PolicyInfo FilePolicyInfo();
}  // namespace policies_internal

}  // namespace bb
