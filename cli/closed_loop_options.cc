#include "closed_loop_options.h"

#include "param_option.h"

namespace bb::cli {

std::vector<OptionSpec> TaskAndEstimatorOptions() {
  return {{"task"},      {"task-param", /*repeatable=*/true},
          {"noise"},     {"noise-param", /*repeatable=*/true},
          {"estimator"}, {"param", /*repeatable=*/true}};
}

TaskEntry TaskEntryFromOptions(const ParsedArgs& parsed) {
  TaskEntry task;
  task.name = task.type = parsed.Required("task");
  task.params = ParseParamOption(parsed, "task-param");
  task.noise = parsed.has("noise") ? parsed.Required("noise") : "uniform";
  task.noise_params = ParseParamOption(parsed, "noise-param");
  task.where = "--task";
  return task;
}

EstimatorEntry EstimatorEntryFromOptions(const ParsedArgs& parsed) {
  EstimatorEntry estimator;
  estimator.name = estimator.type = parsed.Required("estimator");
  estimator.params = ParseParamOption(parsed, "param");
  estimator.where = "--estimator";
  return estimator;
}

}  // namespace bb::cli
