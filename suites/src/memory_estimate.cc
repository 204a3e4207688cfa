#include "bb/suites/memory_estimate.h"

#include <fmt/format.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <fstream>
#include <memory>
#include <sstream>

#include "bb/core/records.h"
#include "bb/core/trial_records.h"
#include "bb/envs/scenario.h"
#include "bb/suites/closed_loop_setup.h"
#include "bb/suites/runner.h"
#include "bb/verify/summarize.h"

namespace bb {
namespace {

constexpr std::uint64_t kDouble = sizeof(double);

// The `particles` parameter of an estimator entry, 0 when it has none.
std::uint64_t Particles(const EstimatorEntry& entry, const Registry& registry) {
  if (entry.type == kNoEstimator) return 0;
  const EstimatorInfo& info = registry.Info(entry.type);
  for (const ParamSpec& spec : info.params) {
    if (spec.name != "particles") continue;
    const ParamValues values = ParamValues::Parse(info.params, entry.params, entry.where);
    return static_cast<std::uint64_t>(std::max<long long>(values.GetInt("particles"), 0));
  }
  return 0;
}

std::optional<std::uint64_t> ReadNumber(const std::string& path) {
  std::ifstream in(path);
  std::uint64_t value = 0;
  if (in >> value) return value;
  return std::nullopt;
}

std::optional<std::uint64_t> MemAvailable() {
  std::ifstream in("/proc/meminfo");
  std::string key;
  std::uint64_t kilobytes = 0;
  std::string unit;
  while (in >> key >> kilobytes >> unit) {
    if (key == "MemAvailable:") return kilobytes * 1024;
  }
  return std::nullopt;
}

// The address space this process already uses (VmSize), for RLIMIT_AS.
std::uint64_t AddressSpaceUsed() {
  std::ifstream in("/proc/self/statm");
  std::uint64_t pages = 0;
  in >> pages;
  return pages * static_cast<std::uint64_t>(::sysconf(_SC_PAGESIZE));
}

}  // namespace

std::string FormatBytes(std::uint64_t bytes) {
  const char* units[] = {"B", "KB", "MB", "GB", "TB", "PB"};
  auto value = static_cast<double>(bytes);
  std::size_t unit = 0;
  while (value >= 1024 && unit + 1 < std::size(units)) {
    value /= 1024;
    ++unit;
  }
  return unit == 0 ? fmt::format("{} B", bytes) : fmt::format("{:.3g} {}", value, units[unit]);
}

namespace {

// The rows each cell keeps until the run ends (CellRecords): one per trial, and one per recorded
// step; twice their size, as a growing vector may hold.
std::uint64_t RowBytes(std::uint64_t cells, int trials, std::uint64_t recorded_steps) {
  return 2 * (cells * static_cast<std::uint64_t>(trials) * sizeof(TrialFigures) +
              recorded_steps * sizeof(StepFigures));
}

// A closed loop keeps no trajectory: each worker holds every cell's estimator, policy and runner
// and each task's noise for one episode (n + p draws and a flicker draw per step).
MemoryEstimate EstimateClosedLoopMemory(const Suite& suite, int threads, const Registry& registry) {
  const auto workers = static_cast<std::uint64_t>(std::max(threads, 1));
  std::uint64_t particles = 0;
  for (const EstimatorEntry& entry : suite.estimators) {
    particles = std::max(particles, Particles(entry, registry));
  }
  const std::vector<ClosedLoopCellSpec> cells = ExpandClosedLoopCells(suite);
  std::uint64_t per_worker = 0;
  std::uint64_t recorded_steps = 0;  // step rows over all cells
  for (std::size_t t = 0; t < suite.tasks.size(); ++t) {
    const std::unique_ptr<Task> task = MakeTaskFromEntry(suite.tasks[t]);
    const auto n = static_cast<std::uint64_t>(task->state_dim());
    const auto p = static_cast<std::uint64_t>(task->raw_observation_dim());
    const auto horizon = static_cast<std::uint64_t>(task->horizon());
    const auto task_cells = static_cast<std::uint64_t>(std::count_if(
        cells.begin(), cells.end(),
        [&](const ClosedLoopCellSpec& c) { return static_cast<std::size_t>(c.task) == t; }));
    const std::uint64_t episode = (n + p + 1) * (horizon + 1) * kDouble;
    const std::uint64_t workspace =
        (kWorkspaceMatrices * (n + p) * (n + p) + 4 * n * particles) * kDouble;
    per_worker += task_cells * (episode + workspace);
    recorded_steps += task_cells * static_cast<std::uint64_t>(suite.record_steps) * horizon;
  }
  const std::uint64_t accumulators =
      (RunBlockItems(threads) + 1) * cells.size() * kAccumulatorBytes;
  const std::uint64_t rows = RowBytes(cells.size(), suite.trials, recorded_steps);
  MemoryEstimate estimate;
  estimate.bytes = kBaseBytes + workers * per_worker + accumulators + rows;
  estimate.breakdown = fmt::format(
      "{} threads x {} for {} cells, accumulators {}, results.sqlite rows {}", workers,
      FormatBytes(per_worker), cells.size(), FormatBytes(accumulators), FormatBytes(rows));
  return estimate;
}

}  // namespace

MemoryEstimate EstimateRunMemory(const Suite& suite, int threads, const Registry& registry) {
  if (!suite.tasks.empty()) return EstimateClosedLoopMemory(suite, threads, registry);
  const auto steps = static_cast<std::uint64_t>(suite.steps);
  const auto workers = static_cast<std::uint64_t>(std::max(threads, 1));
  std::uint64_t particles = 0;
  for (const EstimatorEntry& entry : suite.estimators) {
    particles = std::max(particles, Particles(entry, registry));
  }
  const auto estimators = static_cast<std::uint64_t>(suite.estimators.size());
  std::uint64_t worst_item = 0;  // one work item of the largest scenario
  std::uint64_t models = 0;      // every scenario model, as one worker's cache holds them
  std::string worst;
  for (const ScenarioEntry& entry : suite.scenarios) {
    const std::unique_ptr<Scenario> scenario = MakeScenario(entry.type, entry.params, entry.where);
    const SystemModel& model = scenario->model();
    const auto n = static_cast<std::uint64_t>(model.state_dim());
    const auto p = static_cast<std::uint64_t>(model.obs_dim());
    const auto m = static_cast<std::uint64_t>(model.input_dim());
    // x, y, u and the times, as doubles, plus one observed flag per step.
    const std::uint64_t trajectory = (n + p + m + 1) * steps * kDouble + steps;
    const std::uint64_t workspace =
        estimators * (kWorkspaceMatrices * (n + p) * (n + p) + 4 * n * particles) * kDouble;
    // A, B, C, the two noise bounds and the initial set.
    models += (3 * n * n + n * m + p * n + p * p) * kDouble;
    if (trajectory + workspace > worst_item) {
      worst_item = trajectory + workspace;
      worst = fmt::format("trajectory {}, estimators {}", FormatBytes(trajectory),
                          FormatBytes(workspace));
    }
  }
  // Each outcome of a block keeps its trial's accumulator until the block is merged; each cell
  // keeps one accumulator.
  const std::uint64_t block = RunBlockItems(threads) * estimators * kAccumulatorBytes;
  const std::uint64_t cells = suite.scenarios.size() * estimators * kAccumulatorBytes;
  const std::uint64_t cell_count = suite.scenarios.size() * estimators;
  const std::uint64_t rows =
      RowBytes(cell_count, suite.trials,
               cell_count * static_cast<std::uint64_t>(suite.record_steps) * steps);
  MemoryEstimate estimate;
  estimate.bytes = kBaseBytes + workers * (worst_item + models) + block + cells + rows;
  estimate.breakdown = fmt::format(
      "{} threads x ({}), accumulators {} per block and {} for the cells, results.sqlite rows {}",
      workers, worst, FormatBytes(block), FormatBytes(cells), FormatBytes(rows));
  return estimate;
}

std::optional<std::uint64_t> AvailableMemory() {
  std::optional<std::uint64_t> available = MemAvailable();
  const auto take = [&](std::uint64_t limit) {
    available = available ? std::min(*available, limit) : limit;
  };
  rlimit limit{};
  if (::getrlimit(RLIMIT_AS, &limit) == 0 && limit.rlim_cur != RLIM_INFINITY) {
    const std::uint64_t used = AddressSpaceUsed();
    take(limit.rlim_cur > used ? limit.rlim_cur - used : 0);
  }
  // cgroup v2: memory.max is "max" (no limit, not a number) or a byte count.
  const std::optional<std::uint64_t> cgroup_max = ReadNumber("/sys/fs/cgroup/memory.max");
  if (cgroup_max) {
    const std::uint64_t used = ReadNumber("/sys/fs/cgroup/memory.current").value_or(0);
    take(*cgroup_max > used ? *cgroup_max - used : 0);
  }
  return available;
}

}  // namespace bb
