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

json Params(const std::vector<ReportParam>& params) {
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
      {"scenario_params", Params(cell.scenario_params)},
      {"noise", s.noise},
      {"noise_params", Params(cell.noise_params)},
      {"missing_probability", Number(cell.missing_probability)},
      {"estimator", s.estimator},
      {"estimator_type", cell.estimator_type},
      {"estimator_params", Params(cell.estimator_params)},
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

}  // namespace

nlohmann::ordered_json ResultsJson(const Report& report) {
  const RunInfo& run = report.run;
  json cells = json::array();
  for (const ReportCell& cell : report.cells) cells.push_back(Cell(cell));
  return {
      {"format", kResultsFormat},
      {"format_version", kResultsFormatVersion},
      {"beliefbench_version", run.version},
      {"suite",
       {{"name", run.suite_name},
        {"file", run.suite_file},
        {"description", run.description},
        {"seed", run.seed},
        {"trials", run.trials},
        {"steps", run.steps}}},
      {"run",
       {{"threads", run.threads},
        {"started_at", run.started_at},
        {"wall_seconds", Number(run.wall_seconds)}}},
      {"host",
       {{"hostname", run.host.hostname},
        {"os", run.host.os},
        {"cpus", run.host.cpus},
        {"compiler", run.host.compiler}}},
      {"cells", std::move(cells)},
  };
}

std::string FormatResultsJson(const Report& report) {
  // Replace rather than throw on invalid UTF-8: error messages may quote bytes from user files.
  return ResultsJson(report).dump(2, ' ', false, nlohmann::ordered_json::error_handler_t::replace) +
         "\n";
}

}  // namespace bb
