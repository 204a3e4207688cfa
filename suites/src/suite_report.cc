#include "bb/suites/suite_report.h"

#include <algorithm>

#include "bb/envs/noise.h"
#include "bb/envs/scenario.h"
#include "bb/envs/task.h"
#include "bb/estimators/registry.h"
#include "bb/policies/registry.h"
#include "bb/policies/shield.h"
#include "bb/reports/host_info.h"
#include "bb/suites/version.h"

namespace bb {
namespace {

template <typename Info>
const std::vector<ParamSpec>& SpecsOf(const std::vector<Info>& infos, const std::string& name) {
  static const std::vector<ParamSpec> kNone;
  const auto it =
      std::find_if(infos.begin(), infos.end(), [&](const Info& i) { return i.name == name; });
  return it == infos.end() ? kNone : it->params;
}

std::vector<ReportParam> Resolve(const std::vector<ParamSpec>& specs, const RawParams& raw,
                                 const std::string& where) {
  return ToReportParams(specs, ParamValues::Parse(specs, raw, where));
}

}  // namespace

std::vector<ReportParam> ToReportParams(const std::vector<ParamSpec>& specs,
                                        const ParamValues& values) {
  std::vector<ReportParam> out;
  out.reserve(specs.size());
  for (const ParamSpec& spec : specs) {
    out.push_back({spec.name, values.GetString(spec.name), spec.type});
  }
  return out;
}

ReportCell MakeReportCell(const Suite& suite, const CellResult& result, const Registry& registry) {
  const ScenarioEntry& s = suite.scenarios[static_cast<std::size_t>(result.cell.scenario)];
  const EstimatorEntry& e = suite.estimators[static_cast<std::size_t>(result.cell.estimator)];
  ReportCell cell;
  cell.summary = result.summary;
  cell.error = result.error;
  cell.scenario_type = s.type;
  cell.scenario_params = Resolve(SpecsOf(Scenarios(), s.type), s.params, s.where);
  cell.noise_params = Resolve(SpecsOf(NoiseGenerators(), s.noise), s.noise_params, s.where);
  cell.missing_probability = s.missing_probability;
  cell.estimator_type = e.type;
  cell.estimator_params = Resolve(registry.Info(e.type).params, e.params, e.where);
  return cell;
}

ClosedLoopReportCell MakeClosedLoopReportCell(const Suite& suite,
                                              const ClosedLoopCellResult& result,
                                              const Registry& registry) {
  const TaskEntry& t = suite.tasks[static_cast<std::size_t>(result.cell.task)];
  const EstimatorEntry& e = suite.estimators[static_cast<std::size_t>(result.cell.estimator)];
  const PolicyEntry& p = suite.policies[static_cast<std::size_t>(result.cell.policy)];
  ClosedLoopReportCell cell;
  cell.summary = result.summary;
  cell.error = result.error;
  cell.task_type = t.type;
  cell.task_params = Resolve(SpecsOf(Tasks(), t.type), t.params, t.where);
  cell.noise_params = Resolve(SpecsOf(NoiseGenerators(), t.noise), t.noise_params, t.where);
  cell.estimator_type = e.type;
  if (e.type != kNoEstimator) {
    cell.estimator_params = Resolve(registry.Info(e.type).params, e.params, e.where);
  }
  cell.policy_type = p.type;
  cell.policy_params = Resolve(BuiltinPolicyRegistry().Info(p.type).params, p.params, p.where);
  cell.shield = p.shield;
  if (p.shield) cell.shield_params = Resolve(ShieldParams(), p.shield_params, p.where);
  return cell;
}

Report MakeSuiteReport(const Suite& suite, const SuiteRun& run, const Registry& registry) {
  Report report;
  RunInfo& info = report.run;
  info.suite_name = suite.name;
  info.suite_file = suite.file;
  info.description = suite.description;
  info.seed = suite.seed;
  info.trials = suite.trials;
  info.steps = suite.tasks.empty() ? suite.steps : 0;  // a closed loop: each task its horizon
  info.threads = run.threads;
  info.ranks = run.ranks;
  info.version = std::string(Version());
  info.host = CurrentHost();
  info.started_at = run.started_at;
  info.wall_seconds = run.wall_seconds;

  for (const ClosedLoopCellResult& result : run.closed_loop_cells) {
    report.closed_loop_cells.push_back(MakeClosedLoopReportCell(suite, result, registry));
  }
  for (const CellResult& result : run.cells) {
    report.cells.push_back(MakeReportCell(suite, result, registry));
  }
  return report;
}

}  // namespace bb
