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
  EXPECT_NE(ErrorOf({{"confidence", "0.9x"}}).find("not a finite number"), std::string::npos);
  EXPECT_NE(ErrorOf({{"particles", "2.5"}}).find("not an integer"), std::string::npos);
  EXPECT_NE(ErrorOf({{"particles", "0"}}).find("outside"), std::string::npos);
  EXPECT_NE(ErrorOf({{"verbose", "maybe"}}).find("not a boolean"), std::string::npos);
  EXPECT_NE(ErrorOf({{"criterion", "volume"}}).find("trace, determinant"), std::string::npos);
}

TEST(ParamValues, UndeclaredGetIsAProgrammingError) {
  const ParamValues values = ParamValues::Parse(Specs(), {}, "test");
  EXPECT_THROW(values.GetDouble("nope"), std::out_of_range);
}

}  // namespace
}  // namespace bb
