// beliefbench list
#include <fmt/format.h>

#include <iostream>

#include "args.h"
#include "bb/core/error.h"
#include "bb/envs/noise.h"
#include "bb/envs/scenario.h"
#include "bb/estimators/registry.h"
#include "commands.h"
#include "exit_codes.h"

namespace bb::cli {
namespace {

constexpr const char* kHelp = R"(usage: beliefbench list

Lists the estimators, scenarios and noise generators with their parameters: name, type, default,
range and help. These are the names and parameters a suite file and `estimate --param` accept.

options:
  -h, --help   show this help
)";

void PrintParams(const std::vector<ParamSpec>& params) {
  if (params.empty()) std::cout << "      (no parameters)\n";
  for (const ParamSpec& spec : params) std::cout << "      " << spec.Describe() << '\n';
}

}  // namespace

int ListCommand(const std::vector<std::string>& args) {
  const ParsedArgs parsed = ParseArgs(args, {}, "list");
  if (parsed.help) {
    std::cout << kHelp;
    return kExitOk;
  }
  if (!parsed.positional.empty()) {
    throw InputError("list", fmt::format("unexpected argument '{}'", parsed.positional[0]));
  }
  const Registry& registry = BuiltinRegistry();
  std::cout << "estimators:\n";
  for (const std::string& name : registry.names()) {
    const EstimatorInfo& info = registry.Info(name);
    std::cout << fmt::format("  {} ({}): {}\n", info.name, ToString(info.guarantee),
                             info.description);
    PrintParams(info.params);
  }
  std::cout << "\nscenarios:\n";
  for (const ScenarioInfo& info : Scenarios()) {
    std::cout << fmt::format("  {}: {}\n", info.name, info.description);
    PrintParams(info.params);
  }
  std::cout << "\nnoise generators (every sample stays inside the declared bound):\n";
  for (const NoiseGeneratorInfo& info : NoiseGenerators()) {
    std::cout << fmt::format("  {}: {}\n", info.name, info.description);
    PrintParams(info.params);
  }
  return kExitOk;
}

}  // namespace bb::cli
