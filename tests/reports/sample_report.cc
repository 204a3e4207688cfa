#include "sample_report.h"

#include <limits>

namespace bb::testing {

Report SampleReport() {
  Report report;
  report.run.suite_name = "unit";
  report.run.suite_file = "suites/unit.yaml";
  report.run.description = "a \"quoted\", comma description";
  report.run.seed = 18446744073709551615ULL;  // the largest seed must survive JSON
  report.run.trials = 3;
  report.run.steps = 10;
  report.run.threads = 2;
  report.run.version = "0.1.0";
  report.run.host = {"host", "Linux 6 x86_64", 2, "gcc 12", "x86-64-v3 (x86-64-v3: avx2 fma)"};
  report.run.started_at = "2024-05-01T12:00:00Z";
  report.run.wall_seconds = 0.25;

  ReportCell sm;
  sm.summary.scenario = "cv";
  sm.summary.noise = "uniform";
  sm.summary.estimator = "sm-ellipsoid";
  sm.summary.trials = 3;
  sm.summary.steps = 30;
  sm.summary.misses = 0;
  sm.summary.containment_rate = 1.0;
  sm.summary.ci_low = 0.88430123456789012;
  sm.summary.ci_high = 1.0;
  sm.summary.max_distance = 0.1 + 0.2;  // not a short decimal: checks round-trip printing
  sm.summary.mean_trace = 1.0 / 3.0;
  sm.summary.max_trace = 2.5e-7;
  sm.summary.rmse = 123456.789;
  sm.summary.ns_median = 1500;
  sm.summary.ns_p99 = 2750.5;
  sm.scenario_type = "constant-velocity";
  sm.scenario_params = {{"dt", "0.1", ParamType::kDouble}};
  sm.noise_params = {};
  sm.missing_probability = 0.1;
  sm.estimator_type = "sm-ellipsoid";
  sm.estimator_params = {{"criterion", "trace", ParamType::kChoice}};

  ReportCell kf = sm;
  kf.summary.estimator = "kf";
  kf.summary.guarantee = Guarantee::kConfidence;
  kf.summary.level = 0.99;
  kf.summary.misses = 4;
  kf.summary.containment_rate = 26.0 / 30.0;
  kf.summary.max_distance = std::numeric_limits<double>::infinity();
  kf.summary.rmse = std::numeric_limits<double>::quiet_NaN();
  kf.summary.inconsistent_steps = 2;
  kf.summary.unresolved_steps = 1;
  kf.summary.diverged_steps = 3;
  kf.summary.mean_trace = -std::numeric_limits<double>::quiet_NaN();  // fmt would print "-nan"
  kf.summary.ns_median = 12345678;
  kf.summary.ns_p99 = 2.5e9;
  kf.summary.guarantee_held = false;
  kf.summary.first_miss = MissLocation{4, 17, 3.25, "miss"};
  kf.estimator_type = "kf";
  kf.estimator_params = {{"confidence", "0.99", ParamType::kDouble},
                         {"joseph", "true", ParamType::kBool},
                         {"iterations", "3", ParamType::kInt}};

  ReportCell failed = sm;
  failed.summary.estimator = "broken";
  failed.estimator_type = "sm-ellipsoid";
  failed.error = "trial 2: solver exploded, badly";

  report.cells = {sm, kf, failed};
  return report;
}

}  // namespace bb::testing
