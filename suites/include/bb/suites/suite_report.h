// Turning a suite and its run into the plain Report that reports/ writes.
#pragma once

#include "bb/estimators/registry.h"
#include "bb/reports/report.h"
#include "bb/suites/runner.h"
#include "bb/suites/suite.h"

namespace bb {

// RunInfo from the suite and the run (version, host, start time, threads, wall time) and one
// ReportCell per cell in run order, with every parameter of the scenario, noise generator and
// estimator (defaults filled in, typed from their ParamSpecs).
Report MakeSuiteReport(const Suite& suite, const SuiteRun& run,
                       const Registry& registry = BuiltinRegistry());

// One cell of the report, as MakeSuiteReport makes it: for writing a cell as soon as it is done.
ReportCell MakeReportCell(const Suite& suite, const CellResult& result,
                          const Registry& registry = BuiltinRegistry());
ClosedLoopReportCell MakeClosedLoopReportCell(const Suite& suite,
                                              const ClosedLoopCellResult& result,
                                              const Registry& registry = BuiltinRegistry());

// Every declared parameter with its canonical value, in declaration order.
std::vector<ReportParam> ToReportParams(const std::vector<ParamSpec>& specs,
                                        const ParamValues& values);

}  // namespace bb
