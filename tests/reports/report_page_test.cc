// The pieces of `beliefbench report`: belief-size bands, cell matching, colours, the page and the
// Markdown, on the fixture database (support/results_fixture.h).
#include "bb/reports/report_page.h"

#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <string>

#include "bb/core/error.h"
#include "bb/reports/cell_comparison.h"
#include "bb/reports/learning_curves.h"
#include "bb/reports/report_data.h"
#include "bb/reports/report_markdown.h"
#include "bb/reports/trace_series.h"
#include "support/results_fixture.h"
#include "support/temp_dir.h"

namespace bb {
namespace {

using testing::TempDir;
using testing::WriteFixtureDatabase;

ResultsDatabase Fixture(const TempDir& dir, int version, const std::string& name = "r.sqlite") {
  WriteFixtureDatabase(dir.path() / name, version);
  return ReadResultsDatabase(dir.path() / name);
}

bool Has(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

TEST(TraceSeriesTest, QuantileInterpolatesBetweenOrderStatistics) {
  std::vector<double> values = {4, 1, 3, 2};
  EXPECT_DOUBLE_EQ(Quantile(values, 0.25), 1.75);
  EXPECT_DOUBLE_EQ(Quantile(values, 0.5), 2.5);
  EXPECT_DOUBLE_EQ(Quantile(values, 1), 4);
  std::vector<double> none;
  EXPECT_TRUE(std::isnan(Quantile(none, 0.5)));
}

TEST(TraceSeriesTest, BandsPerGroupAndEstimatorOverRecordedTrials) {
  TempDir dir("bb-page");
  const ResultsDatabase r = Fixture(dir, 2);
  const std::vector<TraceGroup> groups = TraceGroups(r, 300);
  ASSERT_EQ(groups.size(), 1u);  // scalar/uniform; the failed and the closed-loop cell have none
  EXPECT_EQ(groups[0].scenario, "scalar");
  ASSERT_EQ(groups[0].bands.size(), 2u);
  const TraceBand& sm = groups[0].bands[0];
  EXPECT_EQ(sm.estimator, "sm-ellipsoid");
  EXPECT_EQ(sm.trials, 2);
  ASSERT_EQ(sm.t.size(), 3u);
  // Trace 1 + t + k over trials k = 0, 1.
  EXPECT_DOUBLE_EQ(sm.median[2], 3.5);
  EXPECT_DOUBLE_EQ(sm.q25[2], 3.25);
  EXPECT_DOUBLE_EQ(sm.q75[2], 3.75);
  // kf's NULL trace at t = 2 leaves one value there.
  EXPECT_DOUBLE_EQ(groups[0].bands[1].median[2], 0.5);

  const std::vector<TraceGroup> thin = TraceGroups(r, 2);
  ASSERT_EQ(thin[0].bands[0].t.size(), 2u);
  EXPECT_EQ(thin[0].bands[0].t.front(), 0);
  EXPECT_EQ(thin[0].bands[0].t.back(), 2);  // the last step is kept
}

TEST(CellComparisonTest, MatchesByLabelsAndCountsTheRest) {
  TempDir dir("bb-page");
  const ResultsDatabase a = Fixture(dir, 2, "a.sqlite");
  ResultsDatabase b = Fixture(dir, 2, "b.sqlite");
  b.cells[1].estimator = "ukf";   // no longer matches a's kf
  b.cells.push_back(b.cells[0]);  // a repeated row has no partner
  const CellComparison c = CompareCells(a, b);
  ASSERT_EQ(c.pairs.size(), 3u);
  EXPECT_EQ(c.pairs[0].base, &a.cells[0]);
  EXPECT_EQ(c.pairs[0].other, &b.cells[0]);
  EXPECT_EQ(c.pairs[2].other, &b.cells[3]);
  EXPECT_EQ(c.only_base, 1u);
  EXPECT_EQ(c.only_other, 2u);
  EXPECT_DOUBLE_EQ(Ratio(2, 3), 1.5);
  EXPECT_TRUE(std::isnan(Ratio(0, 3)));
  EXPECT_TRUE(std::isnan(Ratio(std::nan(""), 3)));
}

TEST(ReportDataTest, ColoursFollowTheSortedLabels) {
  TempDir dir("bb-page");
  const std::vector<ResultsDatabase> results = {Fixture(dir, 2)};
  const auto colours = EstimatorColours(results);
  ASSERT_EQ(colours.size(), 3u);  // kf, pf, sm-ellipsoid
  EXPECT_EQ(colours.at("kf"), "#0072B2");
  EXPECT_EQ(colours.at("pf"), "#D55E00");
  EXPECT_EQ(colours.at("sm-ellipsoid"), "#009E73");
}

TEST(ReportDataTest, HoldsCellsBandsAndComparisons) {
  TempDir dir("bb-page");
  const std::vector<ResultsDatabase> results = {Fixture(dir, 2, "a.sqlite"),
                                                Fixture(dir, 1, "b.sqlite")};
  const nlohmann::json data = ReportPageData(results, "beliefbench test");
  ASSERT_EQ(data["results"].size(), 2u);
  const auto& a = data["results"][0];
  EXPECT_EQ(a["cells"].size(), 4u);
  EXPECT_TRUE(a["cells"][1]["containment"]["rmse"].is_null());  // NaN is null in JSON
  EXPECT_EQ(a["cells"][0]["state_dim"], 1);
  EXPECT_EQ(a["cells"][0]["recorded_trials"], 2);
  EXPECT_EQ(a["trace_groups"].size(), 1u);
  EXPECT_EQ(data["results"][1]["trace_groups"].size(), 0u);
  ASSERT_EQ(data["comparisons"].size(), 1u);
  const auto& rows = data["comparisons"][0]["rows"];
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_DOUBLE_EQ(rows[0]["ratio"]["containment_rate"].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(rows[3]["ratio"]["return_mean"].get<double>(), 1.0);
  EXPECT_TRUE(rows[2]["ratio"]["mean_trace"].is_null());  // the failed cell has none
}

TEST(LearningCurvesTest, ReadsTheCurveBesideEachPolicyFileOnce) {
  TempDir dir("bb-page");
  const auto db = dir.path() / "r.sqlite";
  WriteFixtureDatabase(db, 2);
  const auto policy = dir.path() / "hike.json";
  EXPECT_EQ(CurvePathOf(policy), dir.path() / "hike.curve.csv");
  testing::WriteFile(dir.path() / "hike.curve.csv",
                     "steps,wall_seconds,mean_return,eval_return,eval_cost\n"
                     "100,0.1,,,\n200,0.2,-300.5,,\n300,0.3,-250,-240,0\n400,0.4,-200,,\n");
  sqlite3* handle = nullptr;
  ASSERT_EQ(sqlite3_open(db.c_str(), &handle), SQLITE_OK);
  // Two cells on the same policy file: one curve. A file policy without a curve: none.
  testing::ExecSql(handle,
                   "UPDATE cell SET policy_type = 'file', policy = 'ppo', policy_params = "
                   "'{\"path\":\"" +
                       policy.string() +
                       "\"}' WHERE id = 13; "
                       "INSERT INTO cell (id, experiment_id, cell_index, kind, scenario, "
                       "scenario_type, scenario_params, noise, noise_params, estimator, "
                       "estimator_type, estimator_params, policy, policy_type, policy_params) "
                       "SELECT 14, 1, 4, kind, scenario, scenario_type, scenario_params, "
                       "'boundary', noise_params, estimator, estimator_type, estimator_params, "
                       "policy, policy_type, policy_params FROM cell WHERE id = 13; "
                       "INSERT INTO cell (id, experiment_id, cell_index, kind, scenario, "
                       "scenario_type, scenario_params, noise, noise_params, estimator, "
                       "estimator_type, estimator_params, policy, policy_type, policy_params) "
                       "VALUES (15, 1, 5, 'closed_loop', 'hike', 'mountain-hike', '{}', "
                       "'uniform', '{}', 'kf', 'kf', '{}', 'lost', 'file', "
                       "'{\"path\":\"/nonexistent/lost.json\"}')");
  sqlite3_close(handle);
  const ResultsDatabase r = ReadResultsDatabase(db);
  const std::vector<LearningCurve> curves = ReadLearningCurves(r, 300);
  ASSERT_EQ(curves.size(), 1u);
  EXPECT_EQ(curves[0].task, "hike");
  EXPECT_EQ(curves[0].policy, "ppo");
  EXPECT_EQ(curves[0].estimator, "kf");
  ASSERT_EQ(curves[0].steps.size(), 4u);
  EXPECT_DOUBLE_EQ(curves[0].steps[3], 400);
  EXPECT_TRUE(std::isnan(curves[0].mean_return[0]));
  EXPECT_DOUBLE_EQ(curves[0].mean_return[1], -300.5);
  EXPECT_DOUBLE_EQ(curves[0].eval_return[2], -240);
  EXPECT_TRUE(std::isnan(curves[0].eval_return[3]));
  // Thinned to 2 rows: the first, the evaluated one and the last are kept.
  const std::vector<LearningCurve> thin = ReadLearningCurves(r, 2);
  ASSERT_EQ(thin.size(), 1u);
  EXPECT_EQ(thin[0].steps, (std::vector<double>{100, 300, 400}));
}

TEST(ReportPageTest, InlinesEverythingAndEscapesScriptEnds) {
  TempDir dir("bb-page");
  const std::vector<ResultsDatabase> results = {Fixture(dir, 2)};
  const nlohmann::json data = ReportPageData(results, "beliefbench test");
  const std::string page =
      BuildReportPage(data, "/* chart stand-in */ var s = \"</SCRIPT>\"; window.Chart = {};");
  EXPECT_TRUE(Has(page, "/* chart stand-in */ var s = \"<\\/SCRIPT>\""));
  EXPECT_TRUE(Has(page, "id=\"report-status\" data-status=\"not-run\""));
  EXPECT_TRUE(Has(page, "bbErrorBars"));  // report.js
  EXPECT_TRUE(Has(page, "--ink"));        // report.css
  EXPECT_FALSE(Has(page, "http://"));
  EXPECT_FALSE(Has(page, "https://cdn"));
  // The description holds "</script>"; the data block still ends where it should and parses
  // back to the same data.
  const std::string open = "<script type=\"application/json\" id=\"report-data\">";
  const std::size_t begin = page.find(open) + open.size();
  const std::size_t end = page.find("</script>", begin);
  EXPECT_EQ(nlohmann::json::parse(page.substr(begin, end - begin)), data);
}

TEST(ReportPageTest, ChartJsIsFoundOrNamed) {
  TempDir dir("bb-page");
  EXPECT_EQ(ChartJsPath("/x/chart.js"), "/x/chart.js");
  ::setenv("BB_CHART_JS", "/y/chart.js", 1);
  EXPECT_EQ(ChartJsPath(""), "/y/chart.js");
  ::unsetenv("BB_CHART_JS");
  EXPECT_EQ(ChartJsPath(""), kDefaultChartJsPath);
  const auto missing = dir.path() / "missing.js";
  try {
    ReadChartJs(missing);
    ADD_FAILURE() << "no error for a missing file";
  } catch (const InputError& e) {
    EXPECT_TRUE(Has(e.what(), missing.string())) << e.what();
    EXPECT_TRUE(Has(e.what(), "libjs-chart.js")) << e.what();
  }
  testing::WriteFile(dir.path() / "c.js", "var Chart;");
  EXPECT_EQ(ReadChartJs(dir.path() / "c.js"), "var Chart;");
}

TEST(ReportMarkdownTest, SummarisesMetadataTablesAndComparison) {
  TempDir dir("bb-page");
  const std::vector<ResultsDatabase> results = {Fixture(dir, 2, "a.sqlite"),
                                                Fixture(dir, 2, "b.sqlite")};
  const std::string md = BuildReportMarkdown(results, "beliefbench test");
  EXPECT_TRUE(Has(md, "# beliefbench report: fixture")) << md;
  EXPECT_TRUE(Has(md, "- seed 7, 2 trials x 3 steps")) << md;
  EXPECT_TRUE(Has(md, "CPU CPU X, 2 cores, 1 threads")) << md;
  EXPECT_TRUE(Has(md,
                  "| scalar | uniform | - | sm-ellipsoid | guaranteed | yes | 1.0000 "
                  "[0.5400, 1.0000] | 0 / 6 |"))
      << md;
  EXPECT_TRUE(Has(md, "| scalar | uniform | - | kf | conf 0.99 | **no** | 0.6666 [0.2000, 0.9500]"))
      << md;
  EXPECT_TRUE(Has(md, "| scalar | boundary | - | pf | - | failed | pf: exploded |")) << md;
  EXPECT_TRUE(Has(md, "## Closed loop")) << md;
  EXPECT_TRUE(Has(md, "| hike | uniform | greedy | kf | -150.5 [-240.3, -60.7] | 0.25 | 1 / 2 |"))
      << md;
  EXPECT_TRUE(Has(md, "## Comparison: B = ")) << md;
  EXPECT_TRUE(Has(md, "4 cells matched")) << md;
  EXPECT_TRUE(Has(
      md,
      "| 1.000x | 1.000x | 1.000x | -150.5 [-240.3, -60.7] | -150.5 [-240.3, -60.7] | 1.000x |"))
      << md;
}

}  // namespace
}  // namespace bb
