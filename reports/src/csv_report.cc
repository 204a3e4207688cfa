#include "bb/reports/csv_report.h"

#include <fmt/format.h>

#include "bb/reports/csv.h"
#include "bb/reports/number_format.h"

namespace bb {
namespace {

std::string JoinParams(const std::vector<ReportParam>& params) {
  std::string out;
  for (const ReportParam& p : params) {
    if (!out.empty()) out += ';';
    out += p.name + "=" + p.value;
  }
  return out;
}

std::string Int(std::int64_t value) { return fmt::format("{}", value); }

}  // namespace

const std::vector<std::string>& SummaryCsvColumns() {
  static const std::vector<std::string> columns = {"scenario",
                                                   "scenario_type",
                                                   "scenario_params",
                                                   "noise",
                                                   "noise_params",
                                                   "missing_probability",
                                                   "estimator",
                                                   "estimator_type",
                                                   "estimator_params",
                                                   "guarantee",
                                                   "level",
                                                   "trials",
                                                   "total_steps",
                                                   "misses",
                                                   "containment_rate",
                                                   "ci_low",
                                                   "ci_high",
                                                   "max_distance",
                                                   "mean_trace",
                                                   "max_trace",
                                                   "rmse",
                                                   "inconsistent_steps",
                                                   "degenerate_steps",
                                                   "solver_failed_steps",
                                                   "diverged_steps",
                                                   "unresolved_steps",
                                                   "ns_median",
                                                   "ns_p99",
                                                   "guarantee_held",
                                                   "error"};
  return columns;
}

const std::vector<std::string>& ClosedLoopSummaryCsvColumns() {
  static const std::vector<std::string> columns = {"task",
                                                   "task_type",
                                                   "task_params",
                                                   "noise",
                                                   "noise_params",
                                                   "estimator",
                                                   "estimator_type",
                                                   "estimator_params",
                                                   "policy",
                                                   "policy_type",
                                                   "policy_params",
                                                   "shield",
                                                   "shield_params",
                                                   "guarantee",
                                                   "level",
                                                   "episodes",
                                                   "total_steps",
                                                   "return_mean",
                                                   "return_std",
                                                   "return_ci_low",
                                                   "return_ci_high",
                                                   "cost_mean",
                                                   "violation_episodes",
                                                   "violation_steps",
                                                   "shield_interventions",
                                                   "shield_infeasible_steps",
                                                   "environment_ns",
                                                   "estimator_ns",
                                                   "policy_ns",
                                                   "misses",
                                                   "containment_rate",
                                                   "ci_low",
                                                   "ci_high",
                                                   "max_distance",
                                                   "mean_trace",
                                                   "rmse",
                                                   "inconsistent_steps",
                                                   "unresolved_steps",
                                                   "diverged_steps",
                                                   "guarantee_held",
                                                   "error"};
  return columns;
}

namespace {

std::string FormatClosedLoopSummaryCsv(const Report& report) {
  std::string out = CsvLine(ClosedLoopSummaryCsvColumns());
  for (const ClosedLoopReportCell& cell : report.closed_loop_cells) {
    const ClosedLoopCellSummary& s = cell.summary;
    const CellSummary& c = s.containment;
    std::vector<std::string> row = {s.task,
                                    cell.task_type,
                                    JoinParams(cell.task_params),
                                    s.noise,
                                    JoinParams(cell.noise_params),
                                    s.estimator,
                                    cell.estimator_type,
                                    JoinParams(cell.estimator_params),
                                    s.policy,
                                    cell.policy_type,
                                    JoinParams(cell.policy_params),
                                    cell.shield ? "true" : "false",
                                    JoinParams(cell.shield_params),
                                    s.has_estimator ? std::string(ToString(c.guarantee)) : "",
                                    s.has_estimator ? FormatNumber(c.level) : ""};
    if (cell.error.empty()) {
      for (std::string field :
           {Int(s.episodes), Int(s.steps), FormatNumber(s.return_mean), FormatNumber(s.return_std),
            FormatNumber(s.return_ci_low), FormatNumber(s.return_ci_high),
            FormatNumber(s.cost_mean), Int(s.violation_episodes), Int(s.violation_steps),
            Int(s.shield_interventions), Int(s.shield_infeasible_steps),
            FormatNumber(s.environment_ns), FormatNumber(s.estimator_ns),
            FormatNumber(s.policy_ns)}) {
        row.push_back(std::move(field));
      }
      if (s.has_estimator) {
        for (std::string field :
             {Int(c.misses), FormatNumber(c.containment_rate), FormatNumber(c.ci_low),
              FormatNumber(c.ci_high), FormatNumber(c.max_distance), FormatNumber(c.mean_trace),
              FormatNumber(c.rmse), Int(c.inconsistent_steps), Int(c.unresolved_steps),
              Int(c.diverged_steps), std::string(c.guarantee_held ? "true" : "false")}) {
          row.push_back(std::move(field));
        }
      }
    }
    row.resize(ClosedLoopSummaryCsvColumns().size() - 1);
    row.push_back(cell.error);
    out += CsvLine(row);
  }
  return out;
}

}  // namespace

std::string FormatSummaryCsv(const Report& report) {
  if (report.closed_loop()) return FormatClosedLoopSummaryCsv(report);
  std::string out = CsvLine(SummaryCsvColumns());
  for (const ReportCell& cell : report.cells) {
    const CellSummary& s = cell.summary;
    std::vector<std::string> row = {s.scenario,
                                    cell.scenario_type,
                                    JoinParams(cell.scenario_params),
                                    s.noise,
                                    JoinParams(cell.noise_params),
                                    FormatNumber(cell.missing_probability),
                                    s.estimator,
                                    cell.estimator_type,
                                    JoinParams(cell.estimator_params),
                                    std::string(ToString(s.guarantee)),
                                    FormatNumber(s.level)};
    if (cell.error.empty()) {
      for (std::string field :
           {Int(s.trials), Int(s.steps), Int(s.misses), FormatNumber(s.containment_rate),
            FormatNumber(s.ci_low), FormatNumber(s.ci_high), FormatNumber(s.max_distance),
            FormatNumber(s.mean_trace), FormatNumber(s.max_trace), FormatNumber(s.rmse),
            Int(s.inconsistent_steps), Int(s.degenerate_steps), Int(s.solver_failed_steps),
            Int(s.diverged_steps), Int(s.unresolved_steps), FormatNumber(s.ns_median),
            FormatNumber(s.ns_p99), std::string(s.guarantee_held ? "true" : "false")}) {
        row.push_back(std::move(field));
      }
    } else {
      row.resize(SummaryCsvColumns().size() - 1);
    }
    row.push_back(cell.error);
    out += CsvLine(row);
  }
  return out;
}

}  // namespace bb
