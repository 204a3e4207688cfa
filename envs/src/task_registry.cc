// The task catalog (Tasks, MakeTask) and the parameters every task shares.
#include <fmt/format.h>

#include <stdexcept>

#include "bb/envs/task.h"
#include "catalog.h"
#include "task_impl.h"

namespace bb {
namespace envs_internal {

std::vector<ParamSpec> WithCommonTaskParams(std::vector<ParamSpec> specs, int default_horizon) {
  specs.push_back(ParamSpec::Int("horizon", default_horizon, 1, 1000000, "steps per episode"));
  specs.push_back(ParamSpec::Double(
      "flicker", 0, 0, 1,
      "probability that the whole observation of a step is blanked (estimators get "
      "UpdateMissing, a raw-observation policy zeros)"));
  specs.push_back(ParamSpec::Double(
      "relative", 0, 0, 1e6,
      "0: observation noise as the generator draws it; > 0: component i scaled to at most "
      "relative |h_i(x)| (proportional to the state, never outside the declared bound)"));
  return specs;
}

void ApplyCommonTaskParams(const ParamValues& params, TaskSetup& setup) {
  setup.horizon = static_cast<int>(params.GetInt("horizon"));
  setup.flicker = params.GetDouble("flicker");
  setup.relative = params.GetDouble("relative");
}

}  // namespace envs_internal

namespace {

const std::vector<envs_internal::TaskDef>& Definitions() {
  static const std::vector<envs_internal::TaskDef> defs = {
      envs_internal::MountainHikeTask(),
      envs_internal::SafeNavTask(),
  };
  return defs;
}

}  // namespace

const std::vector<TaskInfo>& Tasks() {
  static const std::vector<TaskInfo> infos = envs_internal::InfosOf<TaskInfo>(Definitions());
  return infos;
}

std::unique_ptr<Task> MakeTask(const std::string& name, const RawParams& raw,
                               std::shared_ptr<const NoiseGenerator> noise,
                               const std::string& where) {
  if (!noise) throw std::invalid_argument("MakeTask: a noise generator is required");
  return envs_internal::MakeFromCatalog(Definitions(), "task", name, raw, where, std::move(noise),
                                        fmt::format("{} {}", where, name));
}

}  // namespace bb
