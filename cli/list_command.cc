// beliefbench list
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <iostream>
#include <vector>

#include "args.h"
#include "bb/core/error.h"
#include "bb/core/quote.h"
#include "bb/envs/noise.h"
#include "bb/envs/scenario.h"
#include "bb/envs/task.h"
#include "bb/estimators/registry.h"
#include "bb/policies/ppo_config.h"
#include "bb/policies/registry.h"
#include "bb/policies/shield.h"
#include "bb/sparse/sparse_registry.h"
#include "commands.h"
#include "exit_codes.h"

namespace bb::cli {
namespace {

constexpr const char* kHelp = R"(usage: beliefbench list

Lists the estimators (then the sparse track's), scenarios, noise generators, closed-loop tasks
and policies (with the shield that wraps any of them) with their parameters: name, type, default,
range and help. These are the
names and parameters a suite file and `estimate --param` accept. Last, the PPO parameters of
`train --ppo-param`.

options:
  -h, --help   show this help
)";

// Widths of the name, type, default and range columns: the longest value of each over one
// section (estimators, scenarios, noise generators, tasks or policies), so the columns line up
// within it and a long value never runs into the next column.
using ColumnWidths = std::array<std::size_t, 4>;

template <typename Info>
ColumnWidths Widths(const std::vector<const Info*>& infos) {
  ColumnWidths widths{};
  for (const Info* info : infos) {
    for (const ParamSpec& spec : info->params) {
      const std::vector<std::string> columns = spec.DescribeColumns();
      for (std::size_t i = 0; i < widths.size(); ++i) {
        widths[i] = std::max(widths[i], columns[i].size());
      }
    }
  }
  return widths;
}

void PrintParams(const std::vector<ParamSpec>& params, const ColumnWidths& widths) {
  if (params.empty()) std::cout << "      (no parameters)\n";
  for (const ParamSpec& spec : params) {
    const std::vector<std::string> columns = spec.DescribeColumns();
    std::string line = "      ";
    for (std::size_t i = 0; i < widths.size(); ++i) {
      line += fmt::format("{:<{}}  ", columns[i], widths[i]);
    }
    std::cout << line << columns[4] << '\n';
  }
}

template <typename Info>
std::vector<const Info*> Pointers(const std::vector<Info>& infos) {
  std::vector<const Info*> out;
  out.reserve(infos.size());
  for (const Info& info : infos) out.push_back(&info);
  return out;
}

}  // namespace

int ListCommand(const std::vector<std::string>& args) {
  const ParsedArgs parsed = ParseArgs(args, {}, "list");
  if (parsed.help) {
    std::cout << kHelp;
    return kExitOk;
  }
  if (!parsed.positional.empty()) {
    throw InputError("list",
                     fmt::format("unexpected argument {}", QuoteExcerpt(parsed.positional[0])));
  }
  const Registry& registry = BuiltinRegistry();
  std::vector<const EstimatorInfo*> estimators;
  for (const std::string& name : registry.names()) estimators.push_back(&registry.Info(name));
  std::cout << "estimators:\n";
  const ColumnWidths estimator_widths = Widths(estimators);
  for (const EstimatorInfo* info : estimators) {
    std::cout << fmt::format("  {} ({}): {}\n", info->name, ToString(info->guarantee),
                             info->description);
    PrintParams(info->params, estimator_widths);
  }
  // The sparse track's estimators take a sparse model and run only under `beliefbench sparse`.
  const SparseRegistry& sparse = BuiltinSparseRegistry();
  std::vector<const SparseEstimatorInfo*> sparse_estimators;
  for (const std::string& name : sparse.names()) sparse_estimators.push_back(&sparse.Info(name));
  std::cout << "\nsparse-track estimators (beliefbench sparse, --estimator-param NAME:k=v):\n";
  const ColumnWidths sparse_widths = Widths(sparse_estimators);
  for (const SparseEstimatorInfo* info : sparse_estimators) {
    std::cout << fmt::format("  {} ({}): {}\n", info->name, ToString(info->guarantee),
                             info->description);
    PrintParams(info->params, sparse_widths);
  }
  std::cout << "\nscenarios:\n";
  const ColumnWidths scenario_widths = Widths(Pointers(Scenarios()));
  for (const ScenarioInfo& info : Scenarios()) {
    std::cout << fmt::format("  {}: {}\n", info.name, info.description);
    PrintParams(info.params, scenario_widths);
  }
  std::cout << "\nnoise generators (every sample stays inside the declared bound):\n";
  const ColumnWidths noise_widths = Widths(Pointers(NoiseGenerators()));
  for (const NoiseGeneratorInfo& info : NoiseGenerators()) {
    std::cout << fmt::format("  {}: {}\n", info.name, info.description);
    PrintParams(info.params, noise_widths);
  }
  std::cout << "\nclosed-loop tasks (parameters shared by every task: horizon, flicker, "
               "relative):\n";
  const ColumnWidths task_widths = Widths(Pointers(Tasks()));
  for (const TaskInfo& info : Tasks()) {
    std::cout << fmt::format("  {}: {}\n", info.name, info.description);
    PrintParams(info.params, task_widths);
  }
  const PolicyRegistry& policies = BuiltinPolicyRegistry();
  // The shield is listed with the policies: it wraps any of them and takes its own parameters.
  PolicyInfo shield;
  shield.name = "shield";
  shield.description = std::string(ShieldDescription());
  shield.params = ShieldParams();
  std::vector<const PolicyInfo*> policy_infos;
  for (const std::string& name : policies.names()) policy_infos.push_back(&policies.Info(name));
  policy_infos.push_back(&shield);
  std::cout << "\npolicies:\n";
  const ColumnWidths policy_widths = Widths(policy_infos);
  for (const PolicyInfo* info : policy_infos) {
    std::cout << fmt::format("  {}: {}\n", info->name, info->description);
    PrintParams(info->params, policy_widths);
  }
  // PPO's parameters, as `train --ppo-param` takes them (one section: they belong to no policy).
  PolicyInfo ppo;
  ppo.params = PpoParamSpecs();
  std::cout << "\nPPO training (beliefbench train --ppo-param name=value; defaults: CleanRL's "
               "ppo_continuous_action.py):\n";
  PrintParams(ppo.params, Widths(std::vector<const PolicyInfo*>{&ppo}));
  return kExitOk;
}

}  // namespace bb::cli
