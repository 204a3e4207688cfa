// beliefbench sparse: a small run (table and JSON), and the bad-input contract for its options.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "support/cli_harness.h"

namespace {

using bb::testing::Slurp;

class SparseCommandTest : public bb::testing::CliFixture {
 protected:
  SparseCommandTest() : CliFixture("bb-sparse") {}
};

TEST_F(SparseCommandTest, RunsBothEstimatorsAndWritesJson) {
  const auto r =
      Run({"sparse", "--side", "6", "--trials", "2", "--steps", "12", "--seed", "3", "--noise",
           "vertex", "--estimator-param", "kf-sparse:window=3", "--out", "results.json"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("sparse-grid side 6 (n = 36, p = 9), noise vertex, 2 trials x 12 steps"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("estimator"), std::string::npos);
  EXPECT_NE(r.out.find("sm-box"), std::string::npos);
  EXPECT_NE(r.out.find("kf-sparse"), std::string::npos);
  const auto j = nlohmann::json::parse(Slurp(dir_ / "results.json"));
  EXPECT_EQ(j["command"], "sparse");
  EXPECT_EQ(j["scenario"]["params"]["side"], "6");
  ASSERT_EQ(j["results"].size(), 2U);
  const auto& box = j["results"][0];
  EXPECT_EQ(box["estimator"], "sm-box");
  EXPECT_EQ(box["guarantee"], "guaranteed");
  EXPECT_EQ(box["n"], 36);
  EXPECT_EQ(box["nnz_a"], 5 * 36 - 4 * 6);
  EXPECT_EQ(box["steps"], 24);
  EXPECT_EQ(box["misses"], 0);
  EXPECT_EQ(j["results"][1]["params"]["window"], "3");
  EXPECT_EQ(j["results"][1]["guarantee"], "confidence");
  // The same seed gives the same figures (the timings aside).
  const auto again =
      Run({"sparse", "--side", "6", "--trials", "2", "--steps", "12", "--seed", "3", "--noise",
           "vertex", "--estimator-param", "kf-sparse:window=3", "--out", "again.json"});
  ASSERT_EQ(again.status, 0) << again.err;
  const auto k = nlohmann::json::parse(Slurp(dir_ / "again.json"));
  for (int e = 0; e < 2; ++e) {
    EXPECT_EQ(j["results"][e]["max_distance"], k["results"][e]["max_distance"]);
    EXPECT_EQ(j["results"][e]["mean_size"], k["results"][e]["mean_size"]);
  }
}

TEST_F(SparseCommandTest, BadOptionsAreOneLineErrors) {
  ExpectBadInput({"sparse", "--side", "101"}, "--side");
  ExpectBadInput({"sparse", "--side", "1"}, "--side");
  ExpectBadInput({"sparse", "--measured", "0"}, "--measured");
  ExpectBadInput({"sparse", "--measured", "1.5"}, "--measured");
  ExpectBadInput({"sparse", "--estimators", "kf"}, "unknown sparse estimator 'kf'");
  ExpectBadInput({"sparse", "--estimators", "sm-box,,kf-sparse"}, "--estimators");
  ExpectBadInput({"sparse", "--estimators", "sm-box,sm-box"}, "given twice");
  ExpectBadInput({"sparse", "--noise", "bimodal"}, "--noise");
  ExpectBadInput({"sparse", "--trials", "0"}, "--trials");
  ExpectBadInput({"sparse", "--estimator-param", "window=4"}, "--estimator-param");
  ExpectBadInput({"sparse", "--estimator-param", "pf:window=4"}, "--estimator-param");
  ExpectBadInput({"sparse", "--side", "4", "--estimator-param", "kf-sparse:window=0"}, "window");
  ExpectBadInput(
      {"sparse", "--side", "4", "--estimators", "sm-box", "--estimator-param", "sm-box:window=3"},
      "window");
  ExpectBadInput({"sparse", "--scenario-param", "side=5"}, "--side");
  ExpectBadInput({"sparse", "--scenario-param", "alpha=0.3"}, "alpha");
  ExpectBadInput({"sparse", "--side", "4", "--scenario-param", "process_scale=0"},
                 "kf-sparse: process noise half-widths");
  ExpectBadInput({"sparse", "--out", "missing-folder/r.json"}, "--out");
  ExpectBadInput({"sparse", "extra"}, "unexpected argument 'extra'");
  ExpectBadInput({"sparse", "--frobnicate", "1"}, "--frobnicate");
}

TEST_F(SparseCommandTest, HelpAndUsageMentionIt) {
  const auto help = Run({"sparse", "--help"});
  EXPECT_EQ(help.status, 0);
  EXPECT_NE(help.out.find("usage: beliefbench sparse"), std::string::npos);
  const auto usage = Run({"--help"});
  EXPECT_NE(usage.out.find("  sparse "), std::string::npos);
}

}  // namespace
