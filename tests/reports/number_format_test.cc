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
}

}  // namespace
}  // namespace bb
