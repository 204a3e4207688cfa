#include "bb/reports/report_data.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <set>

#include "bb/reports/cell_comparison.h"
#include "bb/reports/learning_curves.h"
#include "bb/reports/trace_series.h"

namespace bb {
namespace {

using nlohmann::json;

// Okabe and Ito's colour-blind safe palette without its yellow (unreadable on white), then four
// darker tones; labels beyond these reuse them in order.
constexpr std::array<const char*, 11> kPalette = {"#0072B2", "#D55E00", "#009E73", "#CC79A7",
                                                  "#E69F00", "#56B4E9", "#000000", "#8C564B",
                                                  "#7F7F7F", "#6A3D9A", "#B15928"};

// Steps kept per belief-size band: enough for a smooth curve at the page's width.
constexpr std::size_t kMaxSeriesPoints = 300;

// A number for the page: JSON has no NaN or infinity, so those become null (the page shows "-").
json Number(double value) { return std::isfinite(value) ? json(value) : json(nullptr); }

json ContainmentJson(const ContainmentRecord& s) {
  return {{"guarantee", s.guarantee},
          {"level", Number(s.level)},
          {"trials", s.trials},
          {"total_steps", s.total_steps},
          {"misses", s.misses},
          {"containment_rate", Number(s.containment_rate)},
          {"ci_low", Number(s.ci_low)},
          {"ci_high", Number(s.ci_high)},
          {"max_distance", Number(s.max_distance)},
          {"mean_trace", Number(s.mean_trace)},
          {"max_trace", Number(s.max_trace)},
          {"rmse", Number(s.rmse)},
          {"inconsistent_steps", s.inconsistent_steps},
          {"degenerate_steps", s.degenerate_steps},
          {"solver_failed_steps", s.solver_failed_steps},
          {"diverged_steps", s.diverged_steps},
          {"unresolved_steps", s.unresolved_steps},
          {"ns_median", Number(s.ns_median)},
          {"ns_p99", Number(s.ns_p99)},
          {"guarantee_held", s.guarantee_held}};
}

json ClosedLoopJson(const ClosedLoopRecord& s) {
  return {{"episodes", s.episodes},
          {"total_steps", s.total_steps},
          {"return_mean", Number(s.return_mean)},
          {"return_std", Number(s.return_std)},
          {"return_ci_low", Number(s.return_ci_low)},
          {"return_ci_high", Number(s.return_ci_high)},
          {"cost_mean", Number(s.cost_mean)},
          {"violation_episodes", s.violation_episodes},
          {"violation_steps", s.violation_steps},
          {"shield_interventions", s.shield_interventions},
          {"shield_infeasible_steps", s.shield_infeasible_steps},
          {"environment_ns", Number(s.environment_ns)},
          {"estimator_ns", Number(s.estimator_ns)},
          {"policy_ns", Number(s.policy_ns)}};
}

json CellJson(const CellRecord& cell) {
  std::set<std::int64_t> recorded;
  for (const RecordedStep& step : cell.steps) recorded.insert(step.trial);
  json j = {{"index", cell.index},
            {"kind", cell.closed_loop ? "closed_loop" : "open_loop"},
            {"scenario", cell.scenario},
            {"scenario_type", cell.scenario_type},
            {"noise", cell.noise},
            {"estimator", cell.estimator},
            {"estimator_type", cell.estimator_type},
            {"policy", cell.policy},
            {"policy_type", cell.policy_type},
            {"shield", cell.shield},
            {"error", cell.error},
            {"state_dim", cell.state_dim ? json(*cell.state_dim) : json(nullptr)},
            {"obs_dim", cell.obs_dim ? json(*cell.obs_dim) : json(nullptr)},
            {"recorded_trials", recorded.size()}};
  j["containment"] = cell.containment ? ContainmentJson(*cell.containment) : json(nullptr);
  j["closed_loop"] =
      cell.closed_loop_summary ? ClosedLoopJson(*cell.closed_loop_summary) : json(nullptr);
  return j;
}

json TraceGroupsJson(const ResultsDatabase& results) {
  json groups = json::array();
  for (const TraceGroup& group : TraceGroups(results, kMaxSeriesPoints)) {
    json bands = json::array();
    for (const TraceBand& band : group.bands) {
      json median = json::array();
      json q25 = json::array();
      json q75 = json::array();
      for (std::size_t i = 0; i < band.t.size(); ++i) {
        median.push_back(Number(band.median[i]));
        q25.push_back(Number(band.q25[i]));
        q75.push_back(Number(band.q75[i]));
      }
      bands.push_back({{"estimator", band.estimator},
                       {"trials", band.trials},
                       {"t", band.t},
                       {"median", median},
                       {"q25", q25},
                       {"q75", q75}});
    }
    groups.push_back({{"scenario", group.scenario},
                      {"noise", group.noise},
                      {"policy", group.policy},
                      {"bands", bands}});
  }
  return groups;
}

json LearningCurvesJson(const ResultsDatabase& results) {
  json curves = json::array();
  for (const LearningCurve& curve : ReadLearningCurves(results, kMaxSeriesPoints)) {
    json mean_return = json::array();
    json eval_return = json::array();
    for (std::size_t i = 0; i < curve.steps.size(); ++i) {
      mean_return.push_back(Number(curve.mean_return[i]));
      eval_return.push_back(Number(curve.eval_return[i]));
    }
    curves.push_back({{"task", curve.task},
                      {"policy", curve.policy},
                      {"estimator", curve.estimator},
                      {"path", curve.path.string()},
                      {"steps", curve.steps},
                      {"mean_return", mean_return},
                      {"eval_return", eval_return}});
  }
  return curves;
}

json ResultsJson(const ResultsDatabase& results) {
  json columns = json::array();
  for (const ExperimentColumn& column : results.experiment.columns) {
    columns.push_back({column.name, column.null ? json(nullptr) : json(column.value)});
  }
  json falsification = json::array();
  for (const ExperimentColumn& column : results.falsification) {
    falsification.push_back({column.name, column.null ? json(nullptr) : json(column.value)});
  }
  json cells = json::array();
  for (const CellRecord& cell : results.cells) cells.push_back(CellJson(cell));
  return {{"source", results.path.string()},
          {"schema_version", results.schema_version},
          {"has_step_table", results.has_step_table},
          {"experiment",
           {{"kind", results.experiment.kind},
            {"suite_name", results.experiment.suite_name},
            {"description", results.experiment.description},
            {"columns", columns}}},
          {"falsification", falsification},
          {"cells", cells},
          {"trace_groups", TraceGroupsJson(results)},
          {"learning_curves", LearningCurvesJson(results)}};
}

// The figures of one side of a comparison.
json SideJson(const CellRecord& cell) {
  json side = json::object();
  if (cell.containment) {
    const ContainmentRecord& s = *cell.containment;
    side["containment_rate"] = Number(s.containment_rate);
    side["ci_low"] = Number(s.ci_low);
    side["ci_high"] = Number(s.ci_high);
    side["guarantee_held"] = s.guarantee_held;
    side["mean_trace"] = Number(s.mean_trace);
    side["ns_median"] = Number(s.ns_median);
  }
  if (cell.closed_loop_summary) {
    const ClosedLoopRecord& s = *cell.closed_loop_summary;
    side["return_mean"] = Number(s.return_mean);
    side["return_ci_low"] = Number(s.return_ci_low);
    side["return_ci_high"] = Number(s.return_ci_high);
  }
  return side;
}

double ContainmentField(const CellRecord& cell, double ContainmentRecord::*field) {
  return cell.containment ? (*cell.containment).*field : std::nan("");
}

json ComparisonJson(const ResultsDatabase& base, const ResultsDatabase& other,
                    std::size_t other_index) {
  const CellComparison comparison = CompareCells(base, other);
  json rows = json::array();
  for (const CellPair& pair : comparison.pairs) {
    const CellRecord& a = *pair.base;
    const CellRecord& b = *pair.other;
    const double return_a =
        a.closed_loop_summary ? a.closed_loop_summary->return_mean : std::nan("");
    const double return_b =
        b.closed_loop_summary ? b.closed_loop_summary->return_mean : std::nan("");
    rows.push_back(
        {{"kind", a.closed_loop ? "closed_loop" : "open_loop"},
         {"scenario", a.scenario},
         {"noise", a.noise},
         {"estimator", a.estimator},
         {"policy", a.policy},
         {"a", SideJson(a)},
         {"b", SideJson(b)},
         {"ratio",
          {{"containment_rate",
            Number(Ratio(ContainmentField(a, &ContainmentRecord::containment_rate),
                         ContainmentField(b, &ContainmentRecord::containment_rate)))},
           {"mean_trace", Number(Ratio(ContainmentField(a, &ContainmentRecord::mean_trace),
                                       ContainmentField(b, &ContainmentRecord::mean_trace)))},
           {"ns_median", Number(Ratio(ContainmentField(a, &ContainmentRecord::ns_median),
                                      ContainmentField(b, &ContainmentRecord::ns_median)))},
           {"return_mean", Number(Ratio(return_a, return_b))}}}});
  }
  return {{"base", 0},
          {"other", other_index},
          {"rows", rows},
          {"only_base", comparison.only_base},
          {"only_other", comparison.only_other}};
}

}  // namespace

std::map<std::string, std::string> EstimatorColours(const std::vector<ResultsDatabase>& results) {
  std::set<std::string> labels;
  for (const ResultsDatabase& r : results) {
    for (const CellRecord& cell : r.cells) labels.insert(cell.estimator);
  }
  std::map<std::string, std::string> colours;
  std::size_t i = 0;
  for (const std::string& label : labels) colours[label] = kPalette[i++ % kPalette.size()];
  return colours;
}

nlohmann::json ReportPageData(const std::vector<ResultsDatabase>& results,
                              const std::string& generator) {
  json data = {{"generator", generator}, {"colours", EstimatorColours(results)}};
  data["results"] = json::array();
  for (const ResultsDatabase& r : results) data["results"].push_back(ResultsJson(r));
  data["comparisons"] = json::array();
  for (std::size_t i = 1; i < results.size(); ++i) {
    data["comparisons"].push_back(ComparisonJson(results[0], results[i], i));
  }
  return data;
}

}  // namespace bb
