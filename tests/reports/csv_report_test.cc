#include "bb/reports/csv_report.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <sstream>

#include "sample_report.h"

namespace bb {
namespace {

// A minimal RFC 4180 reader (quoted fields, doubled quotes), to read the output back.
std::vector<std::vector<std::string>> ParseCsv(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::vector<std::string> row;
  std::string field;
  bool quoted = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (quoted) {
      if (c == '"' && i + 1 < text.size() && text[i + 1] == '"') {
        field += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        field += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      row.push_back(field);
      field.clear();
    } else if (c == '\n') {
      row.push_back(field);
      field.clear();
      rows.push_back(row);
      row.clear();
    } else {
      field += c;
    }
  }
  EXPECT_TRUE(field.empty() && row.empty()) << "last line not terminated";
  return rows;
}

std::size_t Column(const std::string& name) {
  const auto& cols = SummaryCsvColumns();
  const auto it = std::find(cols.begin(), cols.end(), name);
  EXPECT_NE(it, cols.end()) << name;
  return static_cast<std::size_t>(it - cols.begin());
}

TEST(SummaryCsv, DocumentedHeader) {
  // The header is a file format users parse: spell it out so a change is deliberate.
  const std::string expected =
      "scenario,scenario_type,scenario_params,noise,noise_params,missing_probability,estimator,"
      "estimator_type,estimator_params,guarantee,level,trials,total_steps,misses,"
      "containment_rate,ci_low,ci_high,max_distance,mean_trace,max_trace,rmse,inconsistent_steps,"
      "degenerate_steps,solver_failed_steps,diverged_steps,unresolved_steps,ns_median,ns_p99,"
      "guarantee_held,error\n";
  const std::string csv = FormatSummaryCsv(testing::SampleReport());
  EXPECT_EQ(csv.substr(0, csv.find('\n') + 1), expected);
}

TEST(SummaryCsv, OneRowPerCellWithExactValues) {
  const Report report = testing::SampleReport();
  const auto rows = ParseCsv(FormatSummaryCsv(report));
  ASSERT_EQ(rows.size(), report.cells.size() + 1);
  for (const auto& row : rows) EXPECT_EQ(row.size(), SummaryCsvColumns().size());

  const auto& sm = rows[1];
  EXPECT_EQ(sm[Column("scenario")], "cv");
  EXPECT_EQ(sm[Column("estimator")], "sm-ellipsoid");
  EXPECT_EQ(sm[Column("scenario_params")], "dt=0.1");
  EXPECT_EQ(sm[Column("guarantee")], "guaranteed");
  EXPECT_EQ(sm[Column("guarantee_held")], "true");
  EXPECT_EQ(sm[Column("total_steps")], "30");
  EXPECT_EQ(std::strtod(sm[Column("max_distance")].c_str(), nullptr), 0.1 + 0.2);
  EXPECT_EQ(std::strtod(sm[Column("mean_trace")].c_str(), nullptr), 1.0 / 3.0);
  EXPECT_EQ(std::strtod(sm[Column("ci_low")].c_str(), nullptr), 0.88430123456789012);
  EXPECT_EQ(sm[Column("error")], "");

  const auto& kf = rows[2];
  EXPECT_EQ(kf[Column("guarantee")], "confidence");
  EXPECT_EQ(kf[Column("level")], "0.99");
  EXPECT_EQ(kf[Column("max_distance")], "inf");
  EXPECT_EQ(kf[Column("rmse")], "nan");
  EXPECT_EQ(kf[Column("guarantee_held")], "false");
  EXPECT_EQ(kf[Column("unresolved_steps")], "1");
  EXPECT_EQ(kf[Column("diverged_steps")], "3");
  EXPECT_EQ(kf[Column("mean_trace")], "nan");
  EXPECT_EQ(kf[Column("estimator_params")], "confidence=0.99;joseph=true;iterations=3");

  const auto& failed = rows[3];
  EXPECT_EQ(failed[Column("error")], "trial 2: solver exploded, badly");
  EXPECT_EQ(failed[Column("total_steps")], "");
  EXPECT_EQ(failed[Column("guarantee_held")], "");
}

}  // namespace
}  // namespace bb
