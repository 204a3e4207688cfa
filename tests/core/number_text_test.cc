#include "bb/core/number_text.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "bb/core/error.h"

namespace bb {
namespace {

// The message ParseDouble throws for `text` at "--param eta", or "" when it accepts the text.
std::string DoubleError(const std::string& text) {
  try {
    ParseDouble(text, "--param eta");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

std::string IntegerError(const std::string& text, std::int64_t min, std::int64_t max) {
  try {
    ParseInteger(text, min, max, "trials");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(ParseDouble, AcceptsSignsFractionsAndExponents) {
  EXPECT_EQ(ParseDouble("2", "x"), 2.0);
  EXPECT_EQ(ParseDouble("+2.5", "x"), 2.5);
  EXPECT_EQ(ParseDouble("-0.5", "x"), -0.5);
  EXPECT_EQ(ParseDouble(".5", "x"), 0.5);
  EXPECT_EQ(ParseDouble("1.", "x"), 1.0);
  EXPECT_EQ(ParseDouble("1e-3", "x"), 1e-3);
  EXPECT_EQ(ParseDouble("+2E+4", "x"), 2e4);
  EXPECT_EQ(ParseDouble("0.1", "x"), 0.1);  // correctly rounded, not 0.1 + 1 ulp
}

// Subnormal values are finite doubles like any other: they were an internal error ("stod") when a
// parameter was read back.
TEST(ParseDouble, AcceptsSubnormalValues) {
  const double v = ParseDouble("1e-320", "x");
  EXPECT_GT(v, 0.0);
  EXPECT_LT(v, std::numeric_limits<double>::min());
  EXPECT_EQ(ParseDouble("4.9e-324", "x"), std::numeric_limits<double>::denorm_min());
  EXPECT_EQ(ParseDouble("-1e-310", "x"), -1e-310);
}

TEST(ParseDouble, SaysWhyAValueIsNotRepresentable) {
  EXPECT_EQ(DoubleError("1e-400"),
            "--param eta: '1e-400' is too close to zero for a double (nonzero but below 4.9e-324, "
            "the smallest subnormal)");
  EXPECT_NE(DoubleError("-2e-324").find("too close to zero"), std::string::npos);
  EXPECT_NE(DoubleError("0.0001e-321").find("too close to zero"), std::string::npos);
  EXPECT_EQ(DoubleError("1e400"),
            "--param eta: '1e400' is too large for a double (above 1.798e+308)");
  EXPECT_NE(DoubleError("-1" + std::string(400, '0')).find("too large"), std::string::npos);
  EXPECT_NE(DoubleError("1e99999999999999999999").find("too large"), std::string::npos);
  EXPECT_NE(DoubleError("1e-99999999999999999999").find("too close to zero"), std::string::npos);
  // Zero itself is exact however it is written.
  EXPECT_EQ(ParseDouble("0e-999", "x"), 0.0);
}

TEST(ParseDouble, RefusesNonFiniteSpellings) {
  for (const char* text : {"inf", "-inf", "+Infinity", "nan", "NaN", ".inf", "-.Inf", ".nan"}) {
    EXPECT_NE(DoubleError(text).find("is not a finite number"), std::string::npos) << text;
  }
}

TEST(ParseDouble, RefusesWhatIsNotANumber) {
  for (const char* text : {"x", "1e", "1.2.3", "--1", "+-1", "++1", "0x10", " 1", "1 ", "1,5", "-",
                           "+", "e5", "1_000"}) {
    EXPECT_NE(DoubleError(text).find("is not a number"), std::string::npos) << text;
  }
  EXPECT_EQ(DoubleError(""), "--param eta: empty (a number is required)");
}

TEST(ParseDouble, RangeNamesTheBounds) {
  EXPECT_EQ(ParseDouble("0.5", 0, 1, "x"), 0.5);
  EXPECT_EQ(ParseDouble("1", 0, 1, "x"), 1.0);
  try {
    ParseDouble("1.5", 0, 1, "confidence");
    ADD_FAILURE() << "accepted 1.5 in [0, 1]";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "confidence: '1.5' is outside [0, 1]");
  }
}

TEST(ParseInteger, AcceptsDigitsWithASign) {
  EXPECT_EQ(ParseInteger("42", 0, 100, "x"), 42);
  EXPECT_EQ(ParseInteger("+42", 0, 100, "x"), 42);
  EXPECT_EQ(ParseInteger("-7", -10, 10, "x"), -7);
  EXPECT_EQ(ParseInteger("007", 0, 10, "x"), 7);
}

TEST(ParseInteger, TellsANonIntegerFromAnOutOfRangeOne) {
  EXPECT_EQ(IntegerError("2.5", 1, 10), "trials: '2.5' is not a whole number");
  EXPECT_EQ(IntegerError("1e3", 1, 10), "trials: '1e3' is not a whole number");
  EXPECT_EQ(IntegerError("-", 1, 10), "trials: '-' is not a whole number");
  EXPECT_EQ(IntegerError("0", 1, 10), "trials: '0' is outside [1, 10]");
  // Beyond 64 bits is out of range, not "not an integer".
  EXPECT_EQ(IntegerError("99999999999999999999", 1, 10),
            "trials: '99999999999999999999' is outside [1, 10]");
  EXPECT_EQ(IntegerError("", 1, 10), "trials: empty (a whole number is required)");
}

TEST(ParseSeed, OneRangeFromZeroToTwoToThe53MinusOne) {
  EXPECT_EQ(kMaxSeed, 9007199254740991u);
  EXPECT_EQ(static_cast<std::uint64_t>(static_cast<double>(kMaxSeed)), kMaxSeed);
  EXPECT_EQ(ParseSeed("0", "seed"), 0u);
  EXPECT_EQ(ParseSeed("9007199254740991", "seed"), kMaxSeed);
  try {
    ParseSeed("18446744073709551615", "seed");
    ADD_FAILURE() << "accepted 2^64 - 1";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "seed: '18446744073709551615' is outside [0, 9007199254740991]");
  }
  EXPECT_THROW(ParseSeed("9007199254740992", "seed"), InputError);
  EXPECT_THROW(ParseSeed("-1", "seed"), InputError);
}

// A 10 MB token is quoted as a short excerpt: the message stays one short line.
TEST(ParseDouble, QuotesAShortExcerptOfALongToken) {
  const std::string message = DoubleError(std::string(10'000'000, '7') + "x");
  EXPECT_LT(message.size(), 120u) << message.substr(0, 200);
  EXPECT_NE(message.find("(10000001 bytes)"), std::string::npos) << message;
}

}  // namespace
}  // namespace bb
