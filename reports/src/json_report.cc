#include "bb/reports/json_report.h"

#include <cmath>
#include <optional>

#include "bb/reports/number_format.h"

namespace bb {
namespace {

using json = nlohmann::ordered_json;

json Number(double value) {
  if (std::isfinite(value)) return value;
  return FormatNumber(value);
}

json ParamsObject(const std::vector<ReportParam>& params) {
  json out = json::object();
  for (const ReportParam& p : params) {
    switch (p.type) {
      case ParamType::kDouble:
        out[p.name] = Number(std::stod(p.value));
        break;
      case ParamType::kInt:
        out[p.name] = std::stoll(p.value);
        break;
      case ParamType::kBool:
        out[p.name] = p.value == "true";
        break;
      case ParamType::kChoice:
        out[p.name] = p.value;
        break;
    }
  }
  return out;
}

}  // namespace

json ReportParamsJson(const std::vector<ReportParam>& params) { return ParamsObject(params); }

namespace {

json FirstMiss(const std::optional<MissLocation>& miss) {
  if (!miss) return nullptr;
  return {{"trial", miss->trial},
          {"t", miss->t},
          {"distance", Number(miss->distance)},
          {"reason", miss->reason}};
}

json Cell(const ReportCell& cell) {
  const CellSummary& s = cell.summary;
  json out = {
      {"scenario", s.scenario},
      {"scenario_type", cell.scenario_type},
      {"scenario_params", ParamsObject(cell.scenario_params)},
      {"noise", s.noise},
      {"noise_params", ParamsObject(cell.noise_params)},
      {"missing_probability", Number(cell.missing_probability)},
      {"estimator", s.estimator},
      {"estimator_type", cell.estimator_type},
      {"estimator_params", ParamsObject(cell.estimator_params)},
      {"guarantee", std::string(ToString(s.guarantee))},
      {"level", Number(s.level)},
      {"error", cell.error.empty() ? json(nullptr) : json(cell.error)},
  };
  const bool ran = cell.error.empty();
  auto stat = [&](const char* key, json value) {
    out[key] = ran ? std::move(value) : json(nullptr);
  };
  stat("trials", s.trials);
  stat("total_steps", s.steps);
  stat("misses", s.misses);
  stat("containment_rate", Number(s.containment_rate));
  stat("ci_low", Number(s.ci_low));
  stat("ci_high", Number(s.ci_high));
  stat("max_distance", Number(s.max_distance));
  stat("mean_trace", Number(s.mean_trace));
  stat("max_trace", Number(s.max_trace));
  stat("rmse", Number(s.rmse));
  stat("inconsistent_steps", s.inconsistent_steps);
  stat("degenerate_steps", s.degenerate_steps);
  stat("solver_failed_steps", s.solver_failed_steps);
  stat("diverged_steps", s.diverged_steps);
  stat("unresolved_steps", s.unresolved_steps);
  stat("ns_median", Number(s.ns_median));
  stat("ns_p99", Number(s.ns_p99));
  stat("guarantee_held", s.guarantee_held);
  stat("first_miss", FirstMiss(s.first_miss));
  return out;
}

json ClosedLoopCell(const ClosedLoopReportCell& cell) {
  const ClosedLoopCellSummary& s = cell.summary;
  const CellSummary& c = s.containment;
  json out = {
      {"task", s.task},
      {"task_type", cell.task_type},
      {"task_params", ParamsObject(cell.task_params)},
      {"noise", s.noise},
      {"noise_params", ParamsObject(cell.noise_params)},
      {"estimator", s.estimator},
      {"estimator_type", cell.estimator_type},
      {"estimator_params", ParamsObject(cell.estimator_params)},
      {"policy", s.policy},
      {"policy_type", cell.policy_type},
      {"policy_params", ParamsObject(cell.policy_params)},
      {"shield", cell.shield},
      {"shield_params", cell.shield ? ParamsObject(cell.shield_params) : json(nullptr)},
      {"error", cell.error.empty() ? json(nullptr) : json(cell.error)},
  };
  const bool ran = cell.error.empty();
  auto stat = [&](const char* key, json value) {
    out[key] = ran ? std::move(value) : json(nullptr);
  };
  stat("episodes", s.episodes);
  stat("total_steps", s.steps);
  stat("return_mean", Number(s.return_mean));
  stat("return_std", Number(s.return_std));
  stat("return_ci_low", Number(s.return_ci_low));
  stat("return_ci_high", Number(s.return_ci_high));
  stat("cost_mean", Number(s.cost_mean));
  stat("violation_episodes", s.violation_episodes);
  stat("violation_steps", s.violation_steps);
  stat("shield_interventions", s.shield_interventions);
  stat("shield_infeasible_steps", s.shield_infeasible_steps);
  stat("environment_ns", Number(s.environment_ns));
  stat("estimator_ns", Number(s.estimator_ns));
  stat("policy_ns", Number(s.policy_ns));
  // The belief's containment along the loop, with the open-loop cell's fields; null without an
  // estimator.
  json containment = nullptr;
  if (s.has_estimator) {
    containment = {{"guarantee", std::string(ToString(c.guarantee))},
                   {"level", Number(c.level)},
                   {"misses", c.misses},
                   {"containment_rate", Number(c.containment_rate)},
                   {"ci_low", Number(c.ci_low)},
                   {"ci_high", Number(c.ci_high)},
                   {"max_distance", Number(c.max_distance)},
                   {"mean_trace", Number(c.mean_trace)},
                   {"max_trace", Number(c.max_trace)},
                   {"rmse", Number(c.rmse)},
                   {"inconsistent_steps", c.inconsistent_steps},
                   {"degenerate_steps", c.degenerate_steps},
                   {"solver_failed_steps", c.solver_failed_steps},
                   {"diverged_steps", c.diverged_steps},
                   {"unresolved_steps", c.unresolved_steps},
                   {"ns_median", Number(c.ns_median)},
                   {"ns_p99", Number(c.ns_p99)},
                   {"guarantee_held", c.guarantee_held},
                   {"first_miss", FirstMiss(c.first_miss)}};
  }
  stat("containment", std::move(containment));
  return out;
}

}  // namespace

nlohmann::ordered_json ResultsJson(const Report& report) {
  const RunInfo& run = report.run;
  json cells = json::array();
  for (const ReportCell& cell : report.cells) cells.push_back(Cell(cell));
  json closed_loop_cells = json::array();
  for (const ClosedLoopReportCell& cell : report.closed_loop_cells) {
    closed_loop_cells.push_back(ClosedLoopCell(cell));
  }
  return {
      {"format", kResultsFormat},
      {"format_version", kResultsFormatVersion},
      {"beliefbench_version", run.version},
      {"suite",
       {{"name", run.suite_name},
        {"file", run.suite_file},
        {"description", run.description},
        {"kind", report.closed_loop() ? "closed-loop" : "open-loop"},
        {"seed", run.seed},
        {"trials", run.trials},
        {"steps", run.steps}}},
      {"run",
       {{"threads", run.threads},
        {"ranks", run.ranks},
        {"started_at", run.started_at},
        {"wall_seconds", Number(run.wall_seconds)}}},
      {"host",
       {{"hostname", run.host.hostname},
        {"os", run.host.os},
        {"cpus", run.host.cpus},
        {"compiler", run.host.compiler},
        {"instruction_set", run.host.instruction_set}}},
      {"cells", std::move(cells)},
      {"closed_loop_cells", std::move(closed_loop_cells)},
  };
}

std::string FormatResultsJson(const Report& report) {
  // Replace rather than throw on invalid UTF-8: error messages may quote bytes from user files.
  return ResultsJson(report).dump(2, ' ', false, nlohmann::ordered_json::error_handler_t::replace) +
         "\n";
}

}  // namespace bb
