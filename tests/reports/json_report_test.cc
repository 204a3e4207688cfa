#include "bb/reports/json_report.h"

#include <gtest/gtest.h>

#include "sample_report.h"

namespace bb {
namespace {

using nlohmann::json;

TEST(ResultsJson, ParsesBackWithEveryField) {
  const Report report = testing::SampleReport();
  const std::string text = FormatResultsJson(report);
  ASSERT_EQ(text.back(), '\n');
  const json doc = json::parse(text);

  EXPECT_EQ(doc["format"], kResultsFormat);
  EXPECT_EQ(doc["format_version"], kResultsFormatVersion);
  EXPECT_EQ(doc["beliefbench_version"], "0.1.0");
  EXPECT_EQ(doc["suite"]["name"], "unit");
  EXPECT_EQ(doc["suite"]["file"], "suites/unit.yaml");
  EXPECT_EQ(doc["suite"]["description"], report.run.description);
  EXPECT_EQ(doc["suite"]["seed"].get<std::uint64_t>(), 18446744073709551615ULL);
  EXPECT_EQ(doc["suite"]["trials"], 3);
  EXPECT_EQ(doc["suite"]["steps"], 10);
  EXPECT_EQ(doc["run"]["threads"], 2);
  EXPECT_EQ(doc["run"]["started_at"], "2024-05-01T12:00:00Z");
  EXPECT_EQ(doc["host"]["hostname"], "host");
  EXPECT_EQ(doc["host"]["cpus"], 2);
  EXPECT_EQ(doc["host"]["compiler"], "gcc 12");
  EXPECT_EQ(doc["host"]["instruction_set"], "x86-64-v3 (x86-64-v3: avx2 fma)");

  ASSERT_EQ(doc["cells"].size(), 3u);
  const json& sm = doc["cells"][0];
  EXPECT_EQ(sm["scenario"], "cv");
  EXPECT_EQ(sm["scenario_type"], "constant-velocity");
  EXPECT_EQ(sm["scenario_params"]["dt"].get<double>(), 0.1);
  EXPECT_EQ(sm["noise"], "uniform");
  EXPECT_TRUE(sm["noise_params"].is_object());
  EXPECT_EQ(sm["missing_probability"].get<double>(), 0.1);
  EXPECT_EQ(sm["estimator_params"]["criterion"], "trace");
  EXPECT_EQ(sm["guarantee"], "guaranteed");
  EXPECT_TRUE(sm["error"].is_null());
  EXPECT_EQ(sm["total_steps"], 30);
  EXPECT_FALSE(sm.contains("steps"));  // the suite's "steps" is per trial: named apart
  EXPECT_TRUE(sm["first_miss"].is_null());
  EXPECT_EQ(sm["max_distance"].get<double>(), 0.1 + 0.2);  // round-trip exact
  EXPECT_EQ(sm["mean_trace"].get<double>(), 1.0 / 3.0);
  EXPECT_EQ(sm["ci_low"].get<double>(), 0.88430123456789012);
  EXPECT_EQ(sm["ns_p99"].get<double>(), 2750.5);
  EXPECT_EQ(sm["guarantee_held"], true);
  for (const char* key : {"trials", "misses", "containment_rate", "ci_high", "max_trace", "rmse",
                          "inconsistent_steps", "degenerate_steps", "solver_failed_steps",
                          "diverged_steps", "unresolved_steps", "ns_median", "level"}) {
    EXPECT_TRUE(sm.contains(key)) << key;
  }

  const json& kf = doc["cells"][1];
  EXPECT_EQ(kf["guarantee"], "confidence");
  EXPECT_EQ(kf["level"].get<double>(), 0.99);
  EXPECT_EQ(kf["max_distance"], "inf");
  EXPECT_EQ(kf["rmse"], "nan");
  EXPECT_EQ(kf["guarantee_held"], false);
  EXPECT_EQ(kf["unresolved_steps"], 1);
  EXPECT_EQ(kf["diverged_steps"], 3);
  EXPECT_EQ(kf["mean_trace"], "nan");
  EXPECT_EQ(kf["first_miss"]["trial"], 4);
  EXPECT_EQ(kf["first_miss"]["t"], 17);
  EXPECT_EQ(kf["first_miss"]["distance"].get<double>(), 3.25);
  EXPECT_EQ(kf["first_miss"]["reason"], "miss");
  EXPECT_TRUE(kf["estimator_params"]["confidence"].is_number_float());
  EXPECT_TRUE(kf["estimator_params"]["joseph"].is_boolean());
  EXPECT_EQ(kf["estimator_params"]["iterations"], 3);

  const json& failed = doc["cells"][2];
  EXPECT_EQ(failed["error"], "trial 2: solver exploded, badly");
  EXPECT_TRUE(failed["total_steps"].is_null());
  EXPECT_TRUE(failed["first_miss"].is_null());
  EXPECT_TRUE(failed["containment_rate"].is_null());
}

TEST(ResultsJson, InvalidUtf8InAMessageDoesNotThrow) {
  Report report = testing::SampleReport();
  report.cells[2].error = "bad byte \xff here";
  EXPECT_NO_THROW(json::parse(FormatResultsJson(report)));
}

}  // namespace
}  // namespace bb
