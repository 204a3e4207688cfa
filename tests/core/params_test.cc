#include "bb/core/params.h"

#include <gtest/gtest.h>

#include "bb/core/error.h"

namespace bb {
namespace {

std::vector<ParamSpec> Specs() {
  return {ParamSpec::Double("confidence", 0.99, 0.5, 0.999999, "coverage level"),
          ParamSpec::Int("particles", 1000, 1, 1000000, "number of particles"),
          ParamSpec::Bool("verbose", false, "print more"),
          ParamSpec::Choice("criterion", "trace", {"trace", "determinant"}, "what to minimise")};
}

TEST(ParamValues, FillsDefaults) {
  const ParamValues values = ParamValues::Parse(Specs(), {}, "test");
  EXPECT_DOUBLE_EQ(values.GetDouble("confidence"), 0.99);
  EXPECT_EQ(values.GetInt("particles"), 1000);
  EXPECT_FALSE(values.GetBool("verbose"));
  EXPECT_EQ(values.GetString("criterion"), "trace");
}

TEST(ParamValues, ParsesGivenValues) {
  const ParamValues values = ParamValues::Parse(Specs(),
                                                {{"confidence", "0.9"},
                                                 {"particles", "10"},
                                                 {"verbose", "yes"},
                                                 {"criterion", "determinant"}},
                                                "test");
  EXPECT_DOUBLE_EQ(values.GetDouble("confidence"), 0.9);
  EXPECT_EQ(values.GetInt("particles"), 10);
  EXPECT_TRUE(values.GetBool("verbose"));
  EXPECT_EQ(values.GetString("criterion"), "determinant");
}

std::string ErrorOf(const RawParams& raw) {
  try {
    ParamValues::Parse(Specs(), raw, "estimator kf");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(ParamValues, UnknownNameListsValidOnes) {
  const std::string msg = ErrorOf({{"confidance", "0.9"}});
  EXPECT_NE(msg.find("estimator kf"), std::string::npos) << msg;
  EXPECT_NE(msg.find("confidance"), std::string::npos) << msg;
  EXPECT_NE(msg.find("confidence, particles, verbose, criterion"), std::string::npos) << msg;
}

TEST(ParamValues, RejectsBadValues) {
  EXPECT_NE(ErrorOf({{"confidence", "1.5"}}).find("outside"), std::string::npos);
  EXPECT_NE(ErrorOf({{"confidence", "nan"}}).find("not a finite number"), std::string::npos);
  EXPECT_NE(ErrorOf({{"confidence", "0.9x"}}).find("'0.9x' is not a number"), std::string::npos);
  EXPECT_NE(ErrorOf({{"particles", "2.5"}}).find("not a whole number"), std::string::npos);
  EXPECT_NE(ErrorOf({{"particles", "0"}}).find("outside"), std::string::npos);
  EXPECT_NE(ErrorOf({{"verbose", "maybe"}}).find("not a boolean"), std::string::npos);
  EXPECT_NE(ErrorOf({{"criterion", "volume"}}).find("trace, determinant"), std::string::npos);
}

// A subnormal value is in range and reads back exactly (GetDouble used std::stod, which throws
// std::out_of_range on it: "internal error: stod").
TEST(ParamValues, SubnormalValuesReadBack) {
  const std::vector<ParamSpec> specs = {ParamSpec::Double("eta", 0, 0, 1, "eta")};
  const ParamValues values = ParamValues::Parse(specs, {{"eta", "1e-320"}}, "estimator sbm");
  EXPECT_EQ(values.GetDouble("eta"), 1e-320);
  EXPECT_GT(values.GetDouble("eta"), 0.0);
}

// Each message says what is wrong: not "not a finite number" for a value too small to represent,
// not "not an integer" for a seed beyond the declared range.
TEST(ParamValues, MessagesSayWhatIsWrong) {
  EXPECT_EQ(ErrorOf({{"confidence", "1e-400"}}),
            "estimator kf: confidence: '1e-400' is too close to zero for a double (nonzero but "
            "below 4.9e-324, the smallest subnormal)");
  const std::vector<ParamSpec> specs = {
      ParamSpec::Int("seed", 0, 0, (1LL << 53) - 1, "random stream seed")};
  try {
    ParamValues::Parse(specs, {{"seed", "18446744073709551615"}}, "estimator pf");
    ADD_FAILURE() << "accepted 2^64 - 1";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(),
                 "estimator pf: seed: '18446744073709551615' is outside [0, 9007199254740991]");
  }
  // An unknown name is quoted as a short escaped excerpt.
  EXPECT_NE(ErrorOf({{"a\nb", "1"}}).find("unknown parameter 'a\\nb'"), std::string::npos);
}

TEST(ParamSpec, DescribeKeepsColumnsApart) {
  const ParamSpec seed = ParamSpec::Int("seed", 0, 0, (1LL << 53) - 1, "random stream seed");
  EXPECT_EQ(seed.DescribeColumns()[3], "[0, 9007199254740991]");
  const ParamSpec long_name =
      ParamSpec::Double("a_parameter_name_longer_than_24", 0.99, 0.5, 0.999999, "help");
  const std::string line = long_name.Describe();
  EXPECT_NE(line.find("a_parameter_name_longer_than_24  double"), std::string::npos) << line;
  const ParamSpec long_range =
      ParamSpec::Double("x", 1, -123456789.125, 123456789.125, "help text");
  EXPECT_NE(long_range.Describe().find("123456789.125]  help text"), std::string::npos)
      << long_range.Describe();
}

TEST(ParamValues, UndeclaredGetIsAProgrammingError) {
  const ParamValues values = ParamValues::Parse(Specs(), {}, "test");
  EXPECT_THROW(values.GetDouble("nope"), std::out_of_range);
}

}  // namespace
}  // namespace bb
