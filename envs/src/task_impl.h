// The built-in tasks (private to envs; the public entry points are in task.h).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "bb/core/params.h"
#include "bb/envs/noise.h"
#include "bb/envs/task.h"

namespace bb::envs_internal {

struct TaskDef {
  TaskInfo info;
  // `where` names the task for errors that no single parameter range can catch
  // ("suite.yaml: tasks[0] safe-nav"); the factory appends the parameter.
  std::unique_ptr<Task> (*make)(const ParamValues& params,
                                std::shared_ptr<const NoiseGenerator> noise,
                                const std::string& where);
};

// The parameters every task accepts, appended to a task's own: horizon (default
// `default_horizon`), flicker, relative.
std::vector<ParamSpec> WithCommonTaskParams(std::vector<ParamSpec> specs, int default_horizon);
// Copies the common parameters into `setup`.
void ApplyCommonTaskParams(const ParamValues& params, TaskSetup& setup);

TaskDef MountainHikeTask();  // task_mountain_hike.cc
TaskDef SafeNavTask();       // task_safe_nav.cc

}  // namespace bb::envs_internal
