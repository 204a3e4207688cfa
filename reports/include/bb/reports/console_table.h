// The console table of a run: one row per scenario x noise x estimator.
#pragma once

#include <string>

#include "bb/reports/report.h"

namespace bb {

// Columns: scenario, noise, estimator, guarantee ("guaranteed" or "conf <level>"), held (yes/NO,
// CellSummary::guarantee_held), contained [95% CI], misses/steps, max dist, mean trace, RMSE,
// time med and time p99 (wall time of predict + update per step, in ns, us, ms or s), flags (the
// nonzero counts of inconsistent, unresolved, diverged, degenerate and solver-failed steps, e.g.
// "incons 3, unres 1": why a row is held NO when it has no misses). Non-finite values read
// "nan", "inf", "-inf".
// Columns are padded to their widest entry; text left-aligned, numbers right-aligned; rounded for
// reading (results.json and summary.csv carry the exact values). A failed cell shows
// "error: <message>" after its labels. Every line ends with "\n".
std::string FormatConsoleTable(const Report& report);

// Two or three lines that explain the columns, for printing under the table.
std::string FormatTableLegend();

// The table's "guarantee" entry: "guaranteed" or "conf <level>".
std::string FormatGuarantee(const CellSummary& summary);
// The table's "flags" entry: the nonzero counts that explain a verdict ("incons 3, unres 1").
std::string FormatFlags(const CellSummary& summary);

}  // namespace bb
