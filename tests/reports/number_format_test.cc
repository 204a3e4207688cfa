#include "bb/reports/number_format.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <limits>

namespace bb {
namespace {

TEST(FormatNumber, ShortestRoundTrip) {
  EXPECT_EQ(FormatNumber(0.5), "0.5");
  EXPECT_EQ(FormatNumber(3.0), "3");
  EXPECT_EQ(FormatNumber(0.1 + 0.2), "0.30000000000000004");
  for (double v : {1.0 / 3.0, 2.5e-300, 1.7976931348623157e308, -123.456e-7, 4.9e-324}) {
    EXPECT_EQ(std::strtod(FormatNumber(v).c_str(), nullptr), v) << FormatNumber(v);
  }
}

TEST(FormatNumber, NonFinite) {
  EXPECT_EQ(FormatNumber(std::numeric_limits<double>::infinity()), "inf");
  EXPECT_EQ(FormatNumber(-std::numeric_limits<double>::infinity()), "-inf");
  EXPECT_EQ(FormatNumber(std::numeric_limits<double>::quiet_NaN()), "nan");
  EXPECT_EQ(FormatNumber(-std::numeric_limits<double>::quiet_NaN()), "nan");  // never "-nan"
}

TEST(FormatDuration, UnitThatFitsWithThreeSignificantDigits) {
  EXPECT_EQ(FormatDuration(0), "0 ns");
  EXPECT_EQ(FormatDuration(850), "850 ns");
  EXPECT_EQ(FormatDuration(850.4), "850 ns");  // whole nanoseconds
  EXPECT_EQ(FormatDuration(999.6), "1.00 us");
  EXPECT_EQ(FormatDuration(1500), "1.50 us");
  EXPECT_EQ(FormatDuration(12345), "12.3 us");
  EXPECT_EQ(FormatDuration(123456), "123 us");
  EXPECT_EQ(FormatDuration(12345678), "12.3 ms");
  EXPECT_EQ(FormatDuration(99999999), "100 ms");
  EXPECT_EQ(FormatDuration(2.5e9), "2.50 s");
  EXPECT_EQ(FormatDuration(3.6e12), "3600 s");
  EXPECT_EQ(FormatDuration(std::numeric_limits<double>::quiet_NaN()), "nan");
  EXPECT_EQ(FormatDuration(std::numeric_limits<double>::infinity()), "inf");
  // Never wider than 7 characters below an hour: the table column stays narrow.
  for (double ns = 1; ns < 3.6e12; ns *= 1.37) EXPECT_LE(FormatDuration(ns).size(), 7u) << ns;
}

}  // namespace
}  // namespace bb
