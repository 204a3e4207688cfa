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

std::string FormatSummaryCsv(const Report& report) {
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
