#include "bb/reports/csv.h"

#include <gtest/gtest.h>

namespace bb {
namespace {

TEST(Csv, QuotesOnlyWhenNeeded) {
  EXPECT_EQ(CsvField("plain"), "plain");
  EXPECT_EQ(CsvField(""), "");
  EXPECT_EQ(CsvField("a,b"), "\"a,b\"");
  EXPECT_EQ(CsvField("say \"hi\""), "\"say \"\"hi\"\"\"");
  EXPECT_EQ(CsvField("two\nlines"), "\"two\nlines\"");
}

TEST(Csv, Line) { EXPECT_EQ(CsvLine({"a", "b,c", ""}), "a,\"b,c\",\n"); }

}  // namespace
}  // namespace bb
