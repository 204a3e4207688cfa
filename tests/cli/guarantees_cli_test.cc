// The guarantees as the command line reports them: a guaranteed estimator flags data its set and
// the bound rule out (sbm on the README's cart with y0 = 50), `estimate` checks logged ground
// truth against the declared bounds, falsify takes --starts, and scenarios that diverge with
// in-range parameters are a finding (a count, or one error line with exit status 2), never an
// internal error.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "support/cli_harness.h"

namespace {

namespace fs = std::filesystem;

using Result = bb::testing::CliResult;
using bb::testing::Slurp;

bool Has(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

class GuaranteesCli : public bb::testing::CliFixture {
 protected:
  GuaranteesCli() : CliFixture("bb-guarantees") {}
  void SetUp() override {
    CopyExample("model.yaml");
    data_ = Slurp(bb::testing::ExampleFile("data.csv"));
  }

  // The example's data with line `line` (1-based, the header is line 1) replaced.
  void WriteData(const std::string& name, int line, const std::string& replacement) const {
    std::istringstream in(data_);
    std::ofstream out(dir_ / name);
    std::string text;
    for (int i = 1; std::getline(in, text); ++i) out << (i == line ? replacement : text) << '\n';
  }

  std::string data_;
};

TEST_F(GuaranteesCli, SbmFlagsAnImpossibleObservationAndTheTruthCheckNamesTheRow) {
  // Row t = 0 of the cart (examples/constant_velocity) with y0 = 50: |v| <= 0.05 and the initial
  // position within 0.5 of 0 make it impossible.
  WriteData("bad.csv", 2, "0,0.000000,50,0.357030,-0.070099");
  for (const std::string estimator : {"sbm", "sm-ellipsoid", "sm-sdp"}) {
    const Result r = Run({"estimate", "--model", "model.yaml", "--data", "bad.csv", "--estimator",
                          estimator, "--out", "out.csv"});
    EXPECT_EQ(r.status, 0) << estimator << ": " << r.err;
    EXPECT_TRUE(Has(r.out, "40 steps, 1 inconsistent")) << estimator << ": " << r.out;
    // Since the predicted set is kept, the truth (inside the bounds from row 2 on) stays inside.
    EXPECT_TRUE(Has(r.out, ", 0 misses")) << estimator << ": " << r.out;
    EXPECT_TRUE(Has(r.err, "1 inconsistent step")) << estimator << ": " << r.err;
    EXPECT_TRUE(Has(r.err, "observation noise at bad.csv:2 (t = 0")) << estimator << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 2) << r.err;
  }
}

TEST_F(GuaranteesCli, EstimateWarnsAboutGroundTruthOutsideTheBounds) {
  // x0 at t = 5 moved by 0.01 (the position noise bound is 0.0005): w_4 and w_5 leave the bound.
  std::istringstream in(data_);
  std::string line;
  for (int i = 0; i <= 6; ++i) std::getline(in, line);  // line 7 holds t = 5
  std::vector<std::string> cells;
  std::stringstream row(line);
  for (std::string cell; std::getline(row, cell, ',');) cells.push_back(cell);
  ASSERT_EQ(cells.size(), 5u);
  cells[3] = std::to_string(std::stod(cells[3]) + 0.01);
  WriteData("moved.csv", 7,
            cells[0] + "," + cells[1] + "," + cells[2] + "," + cells[3] + "," + cells[4]);
  const Result r = Run({"estimate", "--model", "model.yaml", "--data", "moved.csv", "--estimator",
                        "kf", "--out", "out.csv"});
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(Has(r.err, "process noise at moved.csv:6 (t = 4")) << r.err;
  EXPECT_TRUE(Has(r.err, "process noise at moved.csv:7 (t = 5")) << r.err;
  EXPECT_TRUE(fs::exists(dir_ / "out.csv"));
  // The example itself is inside its bounds: no warning at all.
  WriteData("clean.csv", 0, "");
  const Result clean = Run({"estimate", "--model", "model.yaml", "--data", "clean.csv",
                            "--estimator", "kf", "--out", "out.csv"});
  EXPECT_EQ(clean.status, 0);
  EXPECT_EQ(clean.err, "");
}

TEST_F(GuaranteesCli, FitGainOnADivergingScenarioIsOneErrorLine) {
  const Result r = Run({"fit-gain", "--scenario", "scalar", "--scenario-param", "a=100", "--steps",
                        "200", "--out", "g.yaml"});
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_TRUE(Has(r.err, "beliefbench: error: --scenario scalar: trial 0 overflowed at step"))
      << r.err;
  EXPECT_FALSE(Has(r.err, "internal error")) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "g.yaml"));
}

TEST_F(GuaranteesCli, FalsifyOnADivergingScenarioIsAFindingNotAnInternalError) {
  const Result r =
      Run({"falsify", "--scenario", "van-der-pol", "--scenario-param", "mu=100", "--scenario-param",
           "dt=1", "--estimator", "sm-ellipsoid", "--budget", "50"});
  EXPECT_NE(r.status, 1) << r.err;
  EXPECT_FALSE(Has(r.err, "internal error")) << r.err;
  if (r.status == 2) {
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_TRUE(Has(r.err, "overflowed")) << r.err;
  } else {
    EXPECT_TRUE(Has(r.out, "overflowed (not finite): no information there")) << r.out;
  }
  // Every trajectory overflows at this horizon (x_0 in [4, 6], x_t ~ 100^t x_0): nothing to
  // judge, one line, exit 2.
  const Result all = Run({"falsify", "--scenario", "scalar", "--scenario-param", "a=100",
                          "--scenario-param", "initial_center=5", "--horizon", "400", "--estimator",
                          "sm-ellipsoid", "--budget", "30"});
  EXPECT_EQ(all.status, 2) << all.err << all.out;
  EXPECT_EQ(std::count(all.err.begin(), all.err.end(), '\n'), 1) << all.err;
  EXPECT_TRUE(Has(all.err, "all 30 trajectories of horizon 400 overflowed")) << all.err;
}

TEST_F(GuaranteesCli, FalsifyTakesTheNumberOfStarts) {
  const Result r = Run({"falsify", "--scenario", "scalar", "--estimator", "sm-ellipsoid",
                        "--budget", "300", "--starts", "40"});
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(Has(r.out, "after 300 evaluations")) << r.out;
  for (const std::string bad : {"-1", "301", "x"}) {
    const Result e = Run({"falsify", "--scenario", "scalar", "--estimator", "sm-ellipsoid",
                          "--budget", "300", "--starts", bad});
    EXPECT_EQ(e.status, 2) << bad << ": " << e.err;
    EXPECT_TRUE(Has(e.err, "--starts")) << e.err;
  }
}

}  // namespace
