// The console table of a closed-loop run: one row per task x noise x estimator x policy.
#pragma once

#include <string>

#include "bb/reports/report.h"

namespace bb {

// Columns: task, noise, estimator, policy, return [95% CI] (mean return and its Student-t
// interval), cost (mean per episode), viol eps (episodes with a positive cost / episodes), held
// and contained [95% CI] and misses/steps (the belief's containment along the loop, as in the
// open-loop table; "-" without an estimator), shield ("interventions/infeasible" steps; "-"
// without one), env, est and pol (mean wall time per step of the task, the estimator and the
// policy), flags (FormatFlags). Same layout rules as FormatConsoleTable.
std::string FormatClosedLoopTable(const Report& report);

// The lines that explain the columns, for printing under the table.
std::string FormatClosedLoopLegend();

}  // namespace bb
