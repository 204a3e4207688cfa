// libFuzzer target: the policy file reader (ParsePolicyFile, bb/policies/policy_file.h). An
// accepted policy must fit its architecture (as many finite weights as the networks have, a
// normaliser of the input's size) and must survive the writer: PolicyFileText, read back, gives
// the same weights and statistics bit for bit (the file format's promise).
#include <bit>
#include <cstddef>
#include <cstdint>
#include <string>

#include "bb/core/linalg.h"
#include "bb/policies/actor_critic.h"
#include "bb/policies/learned_input.h"
#include "bb/policies/policy_file.h"
#include "fuzz_check.h"

namespace {

bool SameBits(const bb::VecRef& a, const bb::VecRef& b) {
  if (a.size() != b.size()) return false;
  for (Eigen::Index i = 0; i < a.size(); ++i) {
    if (std::bit_cast<std::uint64_t>(a(i)) != std::bit_cast<std::uint64_t>(b(i))) return false;
  }
  return true;
}

void CheckPolicy(const bb::PolicyFile& policy) {
  using bb::fuzz::Check;
  Check(policy.input_dim == bb::LearnedInputDim(policy.feature_dim),
        "input_dim does not follow from the features");
  for (const int width : policy.hidden) Check(width >= 1, "a hidden width below 1");
  const bb::ActorCritic agent = policy.MakeAgent();
  Check(policy.params.size() == agent.param_count(), "weights do not fit the architecture");
  Check(bb::AllFinite(policy.params), "a weight is not finite");
  Check(policy.normalizer.dim() == policy.input_dim, "normaliser does not fit the input");
  Check(bb::AllFinite(policy.normalizer.mean()) && bb::AllFinite(policy.normalizer.var()),
        "normaliser statistics not finite");
  bb::PolicyFile again;
  try {
    again = bb::ParsePolicyFile(bb::PolicyFileText(policy), "round-trip");
  } catch (const bb::InputError& e) {
    bb::fuzz::Finding(std::string("PolicyFileText wrote a file the reader refuses: ") + e.what());
  }
  Check(SameBits(again.params, policy.params), "weights change through PolicyFileText");
  Check(SameBits(again.normalizer.mean(), policy.normalizer.mean()) &&
            SameBits(again.normalizer.var(), policy.normalizer.var()) &&
            std::bit_cast<std::uint64_t>(again.normalizer.count()) ==
                std::bit_cast<std::uint64_t>(policy.normalizer.count()) &&
            std::bit_cast<std::uint64_t>(again.normalizer.clip()) ==
                std::bit_cast<std::uint64_t>(policy.normalizer.clip()),
        "normaliser changes through PolicyFileText");
  Check(again.hidden == policy.hidden && again.features == policy.features &&
            again.estimator == policy.estimator &&
            again.estimator_params == policy.estimator_params && again.task == policy.task &&
            again.task_params == policy.task_params && again.noise == policy.noise &&
            again.noise_params == policy.noise_params && again.seed == policy.seed &&
            again.steps == policy.steps && again.updates == policy.updates &&
            std::bit_cast<std::uint64_t>(again.wall_seconds) ==
                std::bit_cast<std::uint64_t>(policy.wall_seconds) &&
            again.ppo_params == policy.ppo_params && again.partial == policy.partial &&
            again.git_commit == policy.git_commit &&
            again.beliefbench_version == policy.beliefbench_version,
        "a field changes through PolicyFileText");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = bb::fuzz::Text(data, size);
  bb::fuzz::AcceptsOrRejectsCleanly(
      [&] { CheckPolicy(bb::ParsePolicyFile(text, bb::fuzz::kWhere)); });
  return 0;
}
