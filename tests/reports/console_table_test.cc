#include "bb/reports/console_table.h"

#include <gtest/gtest.h>

#include <sstream>

#include "sample_report.h"

namespace bb {
namespace {

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

TEST(ConsoleTable, OneRowPerCellAlignedColumns) {
  const Report report = testing::SampleReport();
  const std::string table = FormatConsoleTable(report);
  const auto lines = Lines(table);
  ASSERT_EQ(lines.size(), report.cells.size() + 1);
  EXPECT_EQ(lines[0].rfind("scenario", 0), 0u);

  // The held column starts at the same offset in the header and in every row that ran.
  const std::size_t held = lines[0].find("held");
  ASSERT_NE(held, std::string::npos);
  EXPECT_EQ(lines[1].substr(held, 3), "yes");
  EXPECT_EQ(lines[2].substr(held, 2), "NO");
  EXPECT_NE(lines[1].find("sm-ellipsoid"), std::string::npos);
  EXPECT_NE(lines[1].find("1.0000 [0.8843, 1.0000]"), std::string::npos) << lines[1];
  EXPECT_NE(lines[1].find("0/30"), std::string::npos);
  EXPECT_NE(lines[2].find("conf 0.99"), std::string::npos);
  EXPECT_NE(lines[2].find("inf"), std::string::npos);
  EXPECT_NE(lines[2].find("4/30"), std::string::npos);
  EXPECT_EQ(table.find("-nan"), std::string::npos) << table;
  EXPECT_NE(lines[2].find("nan"), std::string::npos);

  // Timings in a unit that fits; the flags say why a row without many misses is held NO.
  const std::size_t time_med = lines[0].find("time med");
  ASSERT_NE(time_med, std::string::npos);
  EXPECT_NE(lines[1].find("1.50 us"), std::string::npos) << lines[1];
  EXPECT_NE(lines[1].find("2.75 us"), std::string::npos) << lines[1];
  EXPECT_NE(lines[2].find("12.3 ms"), std::string::npos) << lines[2];
  EXPECT_NE(lines[2].find("2.50 s"), std::string::npos) << lines[2];
  const std::size_t flags = lines[0].find("flags");
  ASSERT_NE(flags, std::string::npos);
  EXPECT_EQ(lines[2].substr(flags), "incons 2, unres 1, diverged 3");
  EXPECT_EQ(lines[1].size(), flags - 2) << "zero counts are blank: " << lines[1];

  // A failed cell keeps its labels aligned and shows the message where the guarantee would be.
  const std::size_t guarantee = lines[0].find("guarantee");
  EXPECT_EQ(lines[3].substr(guarantee), "error: trial 2: solver exploded, badly");
  EXPECT_EQ(lines[3].find("broken"), lines[0].find("estimator"));
  for (const auto& line : lines) EXPECT_NE(line.back(), ' ') << "trailing blanks: " << line;
}

TEST(ConsoleTable, LegendExplainsHeld) {
  EXPECT_NE(FormatTableLegend().find("held"), std::string::npos);
  EXPECT_NE(FormatTableLegend().find("unres"), std::string::npos);
  EXPECT_NE(FormatTableLegend().find("diverged"), std::string::npos);
}

}  // namespace
}  // namespace bb
