// `beliefbench fit-gain` end to end: it writes a gain file that `estimate` and `run` use with
// gain: learned (and gain: fixed + gain_file), the same inputs give the same file, and bad input
// is one error line naming the option, file or field, with nothing written.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "support/cli_harness.h"

namespace {

namespace fs = std::filesystem;

using Result = bb::testing::CliResult;
using bb::testing::Slurp;

// A 2-state, 1-output training scenario: its gain fits the cart of examples/constant_velocity.
const std::vector<std::string> kFit = {"fit-gain",
                                       "--scenario",
                                       "random-stable",
                                       "--scenario-param",
                                       "state_dim=2",
                                       "--scenario-param",
                                       "obs_dim=1",
                                       "--scenario-param",
                                       "input_dim=1",
                                       "--trials",
                                       "4",
                                       "--steps",
                                       "40",
                                       "--evaluations",
                                       "60",
                                       "--seed",
                                       "3"};

class FitGainCli : public bb::testing::CliFixture {
 protected:
  FitGainCli() : CliFixture("bb-fit-gain") {}
  void SetUp() override {
    CopyExample("model.yaml");
    CopyExample("data.csv");
  }

  static std::vector<std::string> With(std::vector<std::string> args,
                                       const std::vector<std::string>& extra) {
    args.insert(args.end(), extra.begin(), extra.end());
    return args;
  }

  static double MeanTrace(const std::string& out) {
    const std::string key = "mean trace ";
    const auto at = out.find(key);
    EXPECT_NE(at, std::string::npos) << out;
    return at == std::string::npos ? 0.0 : std::stod(out.substr(at + key.size()));
  }
};

TEST_F(FitGainCli, Help) {
  const Result r = Run({"fit-gain", "--help"});
  EXPECT_EQ(r.status, 0);
  EXPECT_NE(r.out.find("usage: beliefbench fit-gain --scenario S"), std::string::npos);
  EXPECT_NE(Run({"--help"}).out.find("fit-gain"), std::string::npos);
}

TEST_F(FitGainCli, WritesAGainThatEstimateAndRunUse) {
  const Result fit = Run(With(kFit, {"--out", "gain.yaml"}));
  ASSERT_EQ(fit.status, 0) << fit.err;
  EXPECT_NE(fit.out.find("wrote gain.yaml"), std::string::npos) << fit.out;
  const std::string file = Slurp(dir_ / "gain.yaml");
  EXPECT_NE(file.find("format: beliefbench-sbm-gain"), std::string::npos) << file;
  EXPECT_NE(file.find("scenario: random-stable"), std::string::npos) << file;
  EXPECT_NE(file.find("trials: 4"), std::string::npos) << file;
  EXPECT_NE(file.find("eta: optimal"), std::string::npos) << file;

  // Same inputs, same file.
  ASSERT_EQ(Run(With(kFit, {"--out", "again.yaml"})).status, 0);
  EXPECT_EQ(Slurp(dir_ / "again.yaml"), file);

  // estimate: the learned gain is used (its sets differ from the optimal gain's) and is sound.
  const std::vector<std::string> estimate = {"estimate", "--model",  "model.yaml",
                                             "--data",   "data.csv", "--estimator",
                                             "sbm",      "--out",    "est.csv"};
  const Result learned =
      Run(With(estimate, {"--param", "gain=learned", "--param", "gain_file=gain.yaml"}));
  ASSERT_EQ(learned.status, 0) << learned.err;
  EXPECT_NE(learned.out.find("0 misses"), std::string::npos) << learned.out;
  const Result fixed =
      Run(With(estimate, {"--param", "gain=fixed", "--param", "gain_file=gain.yaml"}));
  ASSERT_EQ(fixed.status, 0) << fixed.err;
  EXPECT_EQ(MeanTrace(fixed.out),
            MeanTrace(learned.out));  // the file's eta is optimal, as is eta's default
  const Result optimal = Run(estimate);
  ASSERT_EQ(optimal.status, 0) << optimal.err;
  EXPECT_NE(MeanTrace(optimal.out), MeanTrace(learned.out));

  // run: a suite cell with gain: learned.
  std::ofstream(dir_ / "suite.yaml") << R"(name: learned
seed: 5
trials: 5
steps: 50
scenarios:
  - name: rs2
    type: random-stable
    params: {state_dim: 2, obs_dim: 1, input_dim: 1}
    noise: boundary
estimators:
  - name: sbm-learned
    type: sbm
    params: {gain: learned, gain_file: gain.yaml}
  - name: sbm-optimal
    type: sbm
)";
  const Result run = Run({"run", "suite.yaml", "--out", "res", "--threads", "1"});
  ASSERT_EQ(run.status, 0) << run.err;
  const auto json = nlohmann::json::parse(Slurp(dir_ / "res" / "results.json"));
  int cells = 0;
  for (const auto& cell : json.at("cells")) {
    EXPECT_EQ(cell.at("misses"), 0) << cell.dump();
    if (cell.at("estimator") == "sbm-learned") {
      EXPECT_EQ(cell.at("estimator_params").at("gain_file"), "gain.yaml");
      ++cells;
    }
  }
  EXPECT_EQ(cells, 1);
}

TEST_F(FitGainCli, BadInputNamesTheOptionAndWritesNothing) {
  ExpectBadInput(kFit, "--out: missing");
  ExpectBadInput(With(kFit, {"--out", "g.yaml", "--eta", "1.5"}), "--eta");
  ExpectBadInput(With(kFit, {"--out", "g.yaml", "--trials", "0"}), "--trials");
  ExpectBadInput(With(kFit, {"--out", "missing/g.yaml"}), "--out missing/g.yaml");
  ExpectBadInput({"fit-gain", "--scenario", "nowhere", "--out", "g.yaml"}, "nowhere");
  ExpectBadInput(With(kFit, {"--out", "g.yaml", "--scenario-param", "bogus=1"}), "bogus");
  ExpectBadInput(With(kFit, {"--out", "g.yaml", "--noise", "loud"}), "loud");
  ExpectBadInput({"fit-gain", "--out", "g.yaml"}, "--scenario: missing");
}

TEST_F(FitGainCli, EstimateNamesTheBadGainFileAndField) {
  std::ofstream(dir_ / "bad.yaml") << "format: beliefbench-sbm-gain\nversion: 1\nstate_dim: 2\n"
                                      "obs_dim: 1\neta: optimal\ngain: [[oops], [0.1]]\n";
  ExpectBadInput({"estimate", "--model", "model.yaml", "--data", "data.csv", "--estimator", "sbm",
                  "--param", "gain=fixed", "--param", "gain_file=bad.yaml", "--out", "o.csv"},
                 "bad.yaml:6:9: gain[0][0]: 'oops' is not a number");
}

}  // namespace
