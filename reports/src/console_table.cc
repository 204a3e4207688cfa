#include "bb/reports/console_table.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "bb/reports/number_format.h"
#include "bb/reports/text_table.h"

namespace bb {

std::string FormatFlags(const CellSummary& s) {
  std::vector<std::string> parts;
  const std::pair<const char*, std::int64_t> counts[] = {{"incons", s.inconsistent_steps},
                                                         {"unres", s.unresolved_steps},
                                                         {"diverged", s.diverged_steps},
                                                         {"degen", s.degenerate_steps},
                                                         {"failed", s.solver_failed_steps}};
  for (const auto& [name, count] : counts) {
    if (count > 0) parts.push_back(fmt::format("{} {}", name, count));
  }
  return fmt::format("{}", fmt::join(parts, ", "));
}

std::string FormatGuarantee(const CellSummary& s) {
  if (s.guarantee == Guarantee::kGuaranteed) return "guaranteed";
  return fmt::format("conf {}", s.level);
}

std::string FormatConsoleTable(const Report& report) {
  const std::vector<TableColumn> columns = {
      {"scenario", Align::kLeft},      {"noise", Align::kLeft},
      {"estimator", Align::kLeft},     {"guarantee", Align::kLeft},
      {"held", Align::kLeft},          {"contained [95% CI]", Align::kLeft},
      {"misses/steps", Align::kRight}, {"max dist", Align::kRight},
      {"mean trace", Align::kRight},   {"RMSE", Align::kRight},
      {"time med", Align::kRight},     {"time p99", Align::kRight},
      {"flags", Align::kLeft}};
  constexpr std::size_t kLabelColumns = 3;

  std::vector<std::vector<std::string>> rows;
  for (const ReportCell& cell : report.cells) {
    const CellSummary& s = cell.summary;
    std::vector<std::string> row = {s.scenario, s.noise, s.estimator};
    if (!cell.error.empty()) {
      row.push_back("error: " + cell.error);
    } else {
      row.insert(row.end(),
                 {FormatGuarantee(s), s.guarantee_held ? "yes" : "NO",
                  fmt::format("{} [{}, {}]", FormatRate(s.containment_rate), FormatRate(s.ci_low),
                              FormatRate(s.ci_high)),
                  fmt::format("{}/{}", s.misses, s.steps), FormatShort(s.max_distance),
                  FormatShort(s.mean_trace), FormatShort(s.rmse), FormatDuration(s.ns_median),
                  FormatDuration(s.ns_p99), FormatFlags(s)});
    }
    rows.push_back(std::move(row));
  }

  return FormatTextTable(columns, rows, kLabelColumns);
}

std::string FormatTableLegend() {
  return "held: a guaranteed set never misses the truth; a confidence set at level p is not\n"
         "  significantly below p (p <= upper end of the 95 % Clopper-Pearson interval)\n"
         "  (counting unresolved and diverged steps as misses); a guaranteed set also has no\n"
         "  incons, unres or diverged step\n"
         "max dist: largest (x - c)^T P^-1 (x - c) of the truth, <= 1 inside the set\n"
         "time: predict + update per step (median, 99th percentile)\n"
         "flags: steps whose data contradicted the bounds (incons), whose containment could not\n"
         "  be resolved in floating point (unres), whose set was not finite (diverged), was\n"
         "  degenerate (degen) or came from a failed solver (failed)\n";
}

}  // namespace bb
