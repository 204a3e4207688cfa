#include "bb/reports/closed_loop_table.h"

#include <fmt/format.h>

#include <utility>
#include <vector>

#include "bb/reports/console_table.h"
#include "bb/reports/number_format.h"
#include "bb/reports/text_table.h"

namespace bb {

std::string FormatClosedLoopTable(const Report& report) {
  const std::vector<TableColumn> columns = {{"task", Align::kLeft},
                                            {"noise", Align::kLeft},
                                            {"estimator", Align::kLeft},
                                            {"policy", Align::kLeft},
                                            {"return [95% CI]", Align::kLeft},
                                            {"cost", Align::kRight},
                                            {"viol eps", Align::kRight},
                                            {"held", Align::kLeft},
                                            {"contained [95% CI]", Align::kLeft},
                                            {"misses/steps", Align::kRight},
                                            {"shield", Align::kRight},
                                            {"env", Align::kRight},
                                            {"est", Align::kRight},
                                            {"pol", Align::kRight},
                                            {"flags", Align::kLeft}};
  constexpr std::size_t kLabelColumns = 4;

  std::vector<std::vector<std::string>> rows;
  for (const ClosedLoopReportCell& cell : report.closed_loop_cells) {
    const ClosedLoopCellSummary& s = cell.summary;
    const CellSummary& c = s.containment;
    std::vector<std::string> row = {s.task, s.noise, s.estimator, s.policy};
    if (!cell.error.empty()) {
      row.push_back("error: " + cell.error);
      rows.push_back(std::move(row));
      continue;
    }
    row.insert(row.end(),
               {fmt::format("{} [{}, {}]", FormatShort(s.return_mean), FormatShort(s.return_ci_low),
                            FormatShort(s.return_ci_high)),
                FormatShort(s.cost_mean), fmt::format("{}/{}", s.violation_episodes, s.episodes)});
    if (s.has_estimator) {
      row.insert(row.end(), {c.guarantee_held ? "yes" : "NO",
                             fmt::format("{} [{}, {}]", FormatRate(c.containment_rate),
                                         FormatRate(c.ci_low), FormatRate(c.ci_high)),
                             fmt::format("{}/{}", c.misses, c.steps)});
    } else {
      row.insert(row.end(), {"-", "-", "-"});
    }
    row.push_back(cell.shield
                      ? fmt::format("{}/{}", s.shield_interventions, s.shield_infeasible_steps)
                      : "-");
    row.insert(row.end(), {FormatDuration(s.environment_ns), FormatDuration(s.estimator_ns),
                           FormatDuration(s.policy_ns), s.has_estimator ? FormatFlags(c) : ""});
    rows.push_back(std::move(row));
  }
  return FormatTextTable(columns, rows, kLabelColumns);
}

std::string FormatClosedLoopLegend() {
  return "return: mean undiscounted return per episode [95 % Student-t interval of the mean]\n"
         "cost: mean safety cost per episode; viol eps: episodes with any step of positive cost\n"
         "held, contained, misses: the belief's containment of the true state along the loop, as\n"
         "  in the open-loop table (a guaranteed set never misses; a confidence set is not\n"
         "  significantly below its level); '-' for the raw-observation baseline\n"
         "shield: steps whose action the shield changed / steps with no admissible action\n"
         "env, est, pol: mean wall time per step of the task, the estimator and the policy\n";
}

}  // namespace bb
