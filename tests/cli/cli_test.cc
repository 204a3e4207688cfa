// End-to-end tests of the beliefbench executable: exit statuses, one-line errors that name the
// file, key, row or option, no output file after bad input, and the formats of good output.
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

#include "cli/small_suite.h"
#include "support/cli_harness.h"

namespace {

namespace fs = std::filesystem;

using Result = bb::testing::CliResult;
using bb::testing::Lines;
using bb::testing::Slurp;
using bb::testing::WriteFile;

class CliTest : public bb::testing::CliFixture {
 protected:
  CliTest() : CliFixture("bb-cli") {}
  void SetUp() override {
    CopyExample("model.yaml");
    CopyExample("data.csv");
  }

  static fs::path Example(const std::string& file) { return bb::testing::ExampleFile(file); }

  std::vector<std::string> Estimate(const std::string& model, const std::string& data,
                                    std::vector<std::string> extra = {}) const {
    std::vector<std::string> args = {"estimate",    "--model",      model,   "--data", data,
                                     "--estimator", "sm-ellipsoid", "--out", "out.csv"};
    args.insert(args.end(), extra.begin(), extra.end());
    return args;
  }

  // model.yaml with `from` replaced by `to`, written as `name`.
  void EditModel(const std::string& name, const std::string& from, const std::string& to) {
    std::string text = Slurp(dir_ / "model.yaml");
    const std::size_t at = text.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
    WriteFile(dir_ / name, text);
  }

  // data.csv with line `line` (1-based, header = 1) replaced.
  void EditData(const std::string& name, int line, const std::string& text) {
    auto lines = Lines(Slurp(dir_ / "data.csv"));
    lines.at(static_cast<std::size_t>(line - 1)) = text;
    std::string joined;
    for (const auto& l : lines) joined += l + "\n";
    WriteFile(dir_ / name, joined);
  }
};

const std::string kSmallSuite = bb::testing::SmallSuite(3);

TEST_F(CliTest, VersionAndHelp) {
  Result r = Run({"--version"});
  EXPECT_EQ(r.status, 0);
  // "beliefbench 0.1.0 (commit 05474eab791e)": the commit is git describe's (or "unknown"
  // outside a checkout), so only its frame is fixed.
  const std::string prefix = std::string("beliefbench ") + BB_VERSION + " (commit ";
  EXPECT_EQ(r.out.rfind(prefix, 0), 0u) << r.out;
  EXPECT_GT(r.out.size(), prefix.size() + 2) << r.out;
  const std::vector<std::string> lines = Lines(r.out);
  ASSERT_EQ(lines.size(), 2u) << r.out;
  EXPECT_EQ(lines[0].back(), ')') << r.out;
  // "instruction set: native (x86-64-v4: avx512f avx2 fma)", from the configure step.
  EXPECT_EQ(lines[1], std::string("instruction set: ") + BB_INSTRUCTION_SET) << r.out;
  r = Run({"--help"});
  EXPECT_EQ(r.status, 0);
  EXPECT_NE(r.out.find("usage: beliefbench <command>"), std::string::npos);
  EXPECT_NE(r.out.find("exit status"), std::string::npos);
  for (const char* command : {"run", "estimate", "list", "train", "eval"}) {
    r = Run({command, "--help"});
    EXPECT_EQ(r.status, 0) << command;
    EXPECT_NE(r.out.find(std::string("usage: beliefbench ") + command), std::string::npos)
        << command;
    EXPECT_TRUE(r.err.empty());
  }
}

TEST_F(CliTest, ListShowsEveryFamilyWithParameters) {
  const Result r = Run({"list"});
  EXPECT_EQ(r.status, 0);
  for (const char* name : {"sm-ellipsoid",
                           "kf",
                           "confidence",
                           "constant-velocity",
                           "random-stable",
                           "scalar",
                           "uniform",
                           "boundary",
                           "vertex",
                           "truncated-gaussian",
                           "bimodal",
                           "sinusoid",
                           "bias",
                           "state_dim",
                           "closed-loop tasks",
                           "mountain-hike",
                           "safe-nav",
                           "flicker",
                           "distractor",
                           "policies:",
                           "random",
                           "greedy",
                           "oracle",
                           "shield",
                           "max_brake_steps",
                           "sparse-track estimators",
                           "kf-sparse",
                           "window"}) {
    EXPECT_NE(r.out.find(name), std::string::npos) << name;
  }
}

TEST_F(CliTest, UsageErrors) {
  ExpectBadInput({}, "missing command");
  ExpectBadInput({"frobnicate"}, "unknown command 'frobnicate'");
  ExpectBadInput({"--verbose"}, "unknown option '--verbose'");
  ExpectBadInput({"list", "extra"}, "unexpected argument 'extra'");
  ExpectBadInput({"run"}, "missing the suite file");
  WriteFile(dir_ / "small.yaml", kSmallSuite);
  ExpectBadInput({"run", "small.yaml", "--outt", "x"}, "unknown option '--outt'");
  ExpectBadInput({"run", "small.yaml", "--out"}, "--out: needs a value");
  ExpectBadInput({"run", "small.yaml", "--threads", "0"}, "--threads: '0' is outside [1, ");
  ExpectBadInput({"run", "small.yaml", "--threads", "abc"}, "--threads: 'abc'");
  ExpectBadInput({"run", "small.yaml", "--threads=-2"}, "--threads: '-2'");
  ExpectBadInput({"run", "small.yaml", "--threads", "2", "--threads", "3"},
                 "--threads: given more");
  ExpectBadInput({"estimate", "--data", "data.csv"}, "--model: missing");
}

TEST_F(CliTest, RunBadSuites) {
  ExpectBadInput({"run", "nope.yaml"}, "nope.yaml: no such file");
  WriteFile(dir_ / "syntax.yaml", "name: x\nseed: [1, 2\n");
  ExpectBadInput({"run", "syntax.yaml"}, "syntax.yaml:");
  std::string text = kSmallSuite;
  WriteFile(dir_ / "typo.yaml",
            text.replace(text.find("    noise: uniform"), 18, "    nosie: uniform"));
  ExpectBadInput({"run", "typo.yaml"},
                 "typo.yaml:9:5: scenarios[1].nosie: unknown key (valid: name, "
                 "type, params, noise, missing_probability)");
  text = kSmallSuite;
  WriteFile(dir_ / "est.yaml", text.replace(text.find("type: kf"), 8, "type: kff"));
  ExpectBadInput({"run", "est.yaml"}, "est.yaml:13:5: estimators[1].type: unknown estimator 'kff'");
  text = kSmallSuite;
  WriteFile(dir_ / "param.yaml",
            text.replace(text.find("type: kf"), 8, "type: kf\n    params: {confidence: 7}"));
  ExpectBadInput(
      {"run", "param.yaml"},
      "param.yaml:13:5: estimators[1].params: confidence: '7' is outside [0.5, 0.999999]");
  WriteFile(dir_ / "a-file", "x");
  ExpectBadInput({"run", "param.yaml", "--out", "a-file"}, "param.yaml:13:5: estimators[1]");
  WriteFile(dir_ / "small.yaml", kSmallSuite);
  ExpectBadInput({"run", "small.yaml", "--out", "a-file"},
                 "--out a-file: exists and is not a folder");
}

TEST_F(CliTest, RunWritesTableJsonAndCsv) {
  WriteFile(dir_ / "small.yaml", kSmallSuite);
  const Result r = Run({"run", "small.yaml", "--out", "res", "--threads", "2"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;
  EXPECT_NE(r.out.find("contained [95% CI]"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("sm-ellipsoid"), std::string::npos);

  const auto csv = Lines(Slurp(dir_ / "res" / "summary.csv"));
  ASSERT_EQ(csv.size(), 5u);  // header + 2 scenarios x 2 estimators
  EXPECT_EQ(csv[0].rfind("scenario,scenario_type,scenario_params,noise,", 0), 0u);
  const nlohmann::json doc = nlohmann::json::parse(Slurp(dir_ / "res" / "results.json"));
  EXPECT_EQ(doc["suite"]["name"], "small");
  EXPECT_EQ(doc["suite"]["seed"], 3);
  EXPECT_EQ(doc["run"]["threads"], 2);
  ASSERT_EQ(doc["cells"].size(), 4u);
  EXPECT_EQ(doc["cells"][0]["estimator"], "sm-ellipsoid");
  EXPECT_EQ(doc["cells"][0]["total_steps"], 60);
  EXPECT_EQ(doc["cells"][0]["misses"], 0);
  // kf does not hold its level on scalar / boundary (cell 1): its first miss is replayable.
  EXPECT_EQ(Entries(),
            (std::vector<std::string>{"data.csv", "model.yaml", "res", "res/replays",
                                      "res/replays/cell-1-trial-0.csv", "res/results.json",
                                      "res/results.sqlite", "res/summary.csv", "small.yaml"}));
}

TEST_F(CliTest, RunDefaultsToResultsSuiteName) {
  WriteFile(dir_ / "small.yaml", kSmallSuite);
  const Result r = Run({"run", "small.yaml", "--threads", "1"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(fs::exists(dir_ / "results" / "small" / "results.json"));
  EXPECT_TRUE(fs::exists(dir_ / "results" / "small" / "summary.csv"));
}

TEST_F(CliTest, EstimateWorkedExample) {
  const Result r = Run(Estimate("model.yaml", "data.csv"));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;
  const auto out_lines = Lines(r.out);
  ASSERT_EQ(out_lines.size(), 1u) << r.out;
  EXPECT_NE(r.out.find("40 steps, 0 inconsistent, 0 misses, mean trace"), std::string::npos)
      << r.out;

  const auto csv = Lines(Slurp(dir_ / "out.csv"));
  ASSERT_EQ(csv.size(), 41u);
  EXPECT_EQ(csv[0], "t,status,c0,c1,P0_0,P0_1,P1_0,P1_1,trace,contained,distance");
  for (std::size_t i = 1; i < csv.size(); ++i) {
    EXPECT_EQ(csv[i].rfind(std::to_string(i - 1) + ",ok,", 0), 0u) << csv[i];
    EXPECT_NE(csv[i].find(",true,"), std::string::npos) << "a guaranteed set missed: " << csv[i];
  }
}

TEST_F(CliTest, EstimateWithoutTruthAndWithParams) {
  // Keep only t,u0,y0.
  std::string data;
  for (const auto& line : Lines(Slurp(dir_ / "data.csv"))) {
    std::size_t cut = 0;
    for (int commas = 0; commas < 3 && cut != std::string::npos; ++commas) {
      cut = line.find(',', cut + 1);
    }
    data += line.substr(0, cut) + "\n";
  }
  WriteFile(dir_ / "no-truth.csv", data);
  const Result r = Run({"estimate", "--model", "model.yaml", "--data", "no-truth.csv",
                        "--estimator", "kf", "--param", "confidence=0.95", "--out", "kf.csv"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.out.find("misses"), std::string::npos) << r.out;
  const auto csv = Lines(Slurp(dir_ / "kf.csv"));
  ASSERT_EQ(csv.size(), 41u);
  EXPECT_EQ(csv[0], "t,status,c0,c1,P0_0,P0_1,P1_0,P1_1,trace");
}

TEST_F(CliTest, InconsistentObservationIsAWarningNotAnError) {
  // Line 14 is t = 12; its position is observed 5 m (100 bounds) away from the truth.
  const auto lines = Lines(Slurp(dir_ / "data.csv"));
  const std::string& row = lines[13];
  ASSERT_EQ(row.rfind("12,", 0), 0u);
  std::vector<std::string> cells;
  std::stringstream ss(row);
  for (std::string cell; std::getline(ss, cell, ',');) cells.push_back(cell);
  cells[2] = std::to_string(std::stod(cells[2]) + 5.0);
  EditData("outlier.csv", 14,
           cells[0] + "," + cells[1] + "," + cells[2] + "," + cells[3] + "," + cells[4]);

  const Result r = Run(Estimate("model.yaml", "outlier.csv"));
  ASSERT_EQ(r.status, 0) << r.err;
  const auto err = Lines(r.err);
  // The estimator's warning, then the ground-truth check's: v_12 is outside its bound.
  ASSERT_EQ(err.size(), 2u) << r.err;
  EXPECT_EQ(err[0].rfind("beliefbench: warning: outlier.csv: 1 inconsistent step", 0), 0u)
      << err[0];
  // The step is named by its file line, as errors about the same row are ("outlier.csv:14").
  EXPECT_NE(err[0].find("outlier.csv:14 (t = 12)"), std::string::npos) << err[0];
  EXPECT_NE(err[1].find("observation noise at outlier.csv:14 (t = 12"), std::string::npos)
      << err[1];
  EXPECT_NE(r.out.find("1 inconsistent"), std::string::npos) << r.out;
  const auto csv = Lines(Slurp(dir_ / "out.csv"));
  ASSERT_EQ(csv.size(), 41u);
  EXPECT_EQ(csv[13].rfind("12,inconsistent,", 0), 0u) << csv[13];
  // The documented recovery keeps the predicted set, which still holds the truth.
  EXPECT_NE(csv[13].find(",true,"), std::string::npos) << csv[13];
}

TEST_F(CliTest, EstimateBadModels) {
  ExpectBadInput(Estimate("missing.yaml", "data.csv"), "missing.yaml");
  WriteFile(dir_ / "syntax.yaml", "A: [[1, 0.1], [0, 1]\nC: [[1, 0]]\n");
  ExpectBadInput(Estimate("syntax.yaml", "data.csv"), "syntax.yaml");
  EditModel("key.yaml", "process_noise:", "proces_noise:");
  ExpectBadInput(Estimate("key.yaml", "data.csv"), "proces_noise");
  EditModel("nokey.yaml", "C: [[1, 0]]\n", "");
  ExpectBadInput(Estimate("nokey.yaml", "data.csv"), "nokey.yaml:7:1: C: missing (required)");
  EditModel("size.yaml", "C: [[1, 0]]", "C: [[1, 0, 0]]");
  ExpectBadInput(Estimate("size.yaml", "data.csv"), "size.yaml:11:4: C: expected 2 columns");
  EditModel("neg.yaml", "{box: [0.05]}", "{box: [-0.05]}");
  ExpectBadInput(Estimate("neg.yaml", "data.csv"),
                 "neg.yaml:13:27: observation_noise.box[0]: negative half-width");
  EditModel("psd.yaml", "{box: [0.0005, 0.01]}", "{ellipsoid: [[1, 2], [2, 1]]}");
  ExpectBadInput(Estimate("psd.yaml", "data.csv"),
                 "psd.yaml:12:28: process_noise.ellipsoid: not positive semidefinite");
  EditModel("sym.yaml", "{box: [0.0005, 0.01]}", "{ellipsoid: [[1, 0.5], [0, 1]]}");
  ExpectBadInput(Estimate("sym.yaml", "data.csv"),
                 "sym.yaml:12:28: process_noise.ellipsoid: not symmetric");
  EditModel("nan.yaml", "[0, 1]]", "[0, .nan]]");
  ExpectBadInput(Estimate("nan.yaml", "data.csv"),
                 "nan.yaml:8:9: A[1][1]: '.nan' is not a finite number");
  EditModel("inf.yaml", "[0.1]]", "[.inf]]");
  ExpectBadInput(Estimate("inf.yaml", "data.csv"),
                 "inf.yaml:10:6: B[1][0]: '.inf' is not a finite number");
}

TEST_F(CliTest, EstimateBadData) {
  ExpectBadInput(Estimate("model.yaml", "missing.csv"), "missing.csv");
  EditData("header.csv", 1, "t,u0,y0,x0,x2");
  ExpectBadInput(Estimate("model.yaml", "header.csv"), "header.csv:1");
  EditData("cells.csv", 5, "3,0.4,0.3,0.3");
  ExpectBadInput(Estimate("model.yaml", "cells.csv"), "cells.csv:5");
  EditData("number.csv", 6, "4,0.47,abc,0.33,0.006");
  ExpectBadInput(Estimate("model.yaml", "number.csv"), "number.csv:6");
  EditData("nan.csv", 7, "5,0.5,nan,0.34,0.049");
  ExpectBadInput(Estimate("model.yaml", "nan.csv"), "nan.csv:7");
  EditData("inf.csv", 8, "6,inf,0.31,0.35,0.10");
  ExpectBadInput(Estimate("model.yaml", "inf.csv"), "inf.csv:8");
}

TEST_F(CliTest, EstimateBadEstimatorAndOptions) {
  std::vector<std::string> args = Estimate("model.yaml", "data.csv");
  args[6] = "sm-elipsoid";
  ExpectBadInput(args, "unknown estimator 'sm-elipsoid'");
  ExpectBadInput(Estimate("model.yaml", "data.csv", {"--param", "critrion=trace"}), "critrion");
  ExpectBadInput(Estimate("model.yaml", "data.csv", {"--param", "novalue"}),
                 "--param: 'novalue' is not of the form name=value");
  args = {"estimate", "--model", "model.yaml",   "--data", "data.csv", "--estimator",
          "kf",       "--param", "confidence=2", "--out",  "out.csv"};
  ExpectBadInput(args, "confidence");
  args = Estimate("model.yaml", "data.csv");
  args[8] = "no-such-dir/out.csv";
  ExpectBadInput(args, "no-such-dir/out.csv");
  args[8] = "data.csv";
  ExpectBadInput(args, "--out data.csv: is also an input file");
  args.pop_back();
  args.pop_back();
  ExpectBadInput(args, "--out: missing");
}

// The largest `distance` of an estimate output file and its row's t.
std::pair<double, std::string> MaxDistance(const std::string& csv) {
  const auto lines = Lines(csv);
  std::vector<std::string> header;
  std::stringstream hs(lines.at(0));
  for (std::string cell; std::getline(hs, cell, ',');) header.push_back(cell);
  const auto column = static_cast<std::size_t>(std::find(header.begin(), header.end(), "distance") -
                                               header.begin());
  double best = -1;
  std::string best_t;
  for (std::size_t i = 1; i < lines.size(); ++i) {
    std::vector<std::string> cells;
    std::stringstream ss(lines[i]);
    for (std::string cell; std::getline(ss, cell, ',');) cells.push_back(cell);
    const double d = std::stod(cells.at(column));
    if (d > best) {
      best = d;
      best_t = cells.at(0);
    }
  }
  return {best, best_t};
}

// "... largest normalised distance V at step S ..." from falsify's stdout.
std::pair<double, std::string> PrintedDistance(const std::string& out) {
  const std::string key = "largest normalised distance ";
  const std::size_t at = out.find(key);
  if (at == std::string::npos) return {-1, ""};
  std::istringstream in(out.substr(at + key.size()));
  double value = -1;
  std::string at_word, step_word, step;
  in >> value >> at_word >> step_word >> step;
  return {value, step};
}

TEST_F(CliTest, FalsifyWritesACounterexampleThatEstimateReplays) {
  for (const char* estimator : {"kf", "sm-ellipsoid"}) {
    const Result r = Run({"falsify", "--scenario", "constant-velocity", "--estimator", estimator,
                          "--horizon", "12", "--budget", "600", "--seed", "4", "--out", "ce.csv"});
    ASSERT_EQ(r.status, 0) << estimator << ": " << r.err;
    EXPECT_TRUE(r.err.empty()) << r.err;
    EXPECT_NE(r.out.find("wrote ce.csv; replay: beliefbench estimate --scenario "
                         "constant-velocity --data ce.csv --estimator " +
                         std::string(estimator)),
              std::string::npos)
        << r.out;
    const auto [printed, step] = PrintedDistance(r.out);
    const auto data = Lines(Slurp(dir_ / "ce.csv"));
    ASSERT_EQ(data.size(), 13u);  // header + 12 steps
    EXPECT_EQ(data[0], "t,u0,u1,y0,y1,x0,x1,x2,x3");
    const Result replay = Run({"estimate", "--scenario", "constant-velocity", "--data", "ce.csv",
                               "--estimator", estimator, "--out", "out.csv"});
    ASSERT_EQ(replay.status, 0) << replay.err;
    const auto [replayed, replayed_t] = MaxDistance(Slurp(dir_ / "out.csv"));
    // The same maximum at the same step (printed with 12 significant digits).
    EXPECT_NEAR(replayed, printed, 1e-11 * std::max(1.0, printed)) << estimator;
    EXPECT_EQ(replayed_t, step) << estimator;
    if (std::string(estimator) == "kf") {
      EXPECT_GT(printed, 1.0);  // the search pushes the truth out of kf's 99 % ellipsoid
      EXPECT_NE(r.out.find("guarantee: confidence 0.99"), std::string::npos) << r.out;
    } else {
      EXPECT_LE(printed, 1.0 + 1e-9);
      EXPECT_NE(r.out.find("no counterexample found"), std::string::npos) << r.out;
    }
  }
}

TEST_F(CliTest, FalsifyDefaultsAndScenarioParameters) {
  // Defaults (horizon 20, budget 20000) on the smallest scenario, a scenario parameter, no --out.
  const Result r = Run({"falsify", "--scenario", "scalar", "--scenario-param", "q=0.2",
                        "--estimator", "sm-ellipsoid"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("horizon 20, budget 20000, seed 0"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("wrote"), std::string::npos);
  EXPECT_EQ(Entries(), (std::vector<std::string>{"data.csv", "model.yaml"}));
  const Result help = Run({"falsify", "--help"});
  EXPECT_EQ(help.status, 0);
  EXPECT_NE(help.out.find("usage: beliefbench falsify"), std::string::npos);
  EXPECT_NE(Run({"--help"}).out.find("falsify"), std::string::npos);
}

TEST_F(CliTest, FalsifyBadInput) {
  const std::vector<std::string> base = {"falsify", "--scenario", "scalar", "--estimator",
                                         "kf",      "--budget",   "50"};
  const auto with = [&](std::vector<std::string> extra) {
    std::vector<std::string> args = base;
    args.insert(args.end(), extra.begin(), extra.end());
    return args;
  };
  ExpectBadInput({"falsify", "--scenario", "scalr", "--estimator", "kf", "--out", "ce.csv"},
                 "unknown scenario 'scalr'");
  ExpectBadInput({"falsify", "--scenario", "scalar", "--estimator", "kff", "--out", "ce.csv"},
                 "unknown estimator 'kff'");
  ExpectBadInput({"falsify", "--estimator", "kf"}, "--scenario: missing");
  ExpectBadInput({"falsify", "--scenario", "scalar"}, "--estimator: missing");
  ExpectBadInput(with({"--scenario-param", "q=-1", "--out", "ce.csv"}), "--scenario scalar: q");
  ExpectBadInput(with({"--scenario-param", "qq=1"}), "qq");
  ExpectBadInput(with({"--param", "confidance=0.9", "--out", "ce.csv"}), "confidance");
  ExpectBadInput(with({"--param", "novalue"}), "--param: 'novalue'");
  // The old spelling of estimator parameters is not silently accepted.
  ExpectBadInput(with({"--estimator-param", "confidence=0.9"}), "--estimator-param");
  ExpectBadInput(with({"--horizon", "0"}), "--horizon: '0'");
  ExpectBadInput(with({"--budget", "x"}), "--budget: given more than once");
  ExpectBadInput({"falsify", "--scenario", "scalar", "--estimator", "kf", "--budget", "-3"},
                 "--budget: '-3'");
  ExpectBadInput(with({"--seed", "-1"}), "--seed: '-1'");
  ExpectBadInput(with({"--out", "no-such-dir/ce.csv"}), "--out no-such-dir/ce.csv");
  ExpectBadInput(with({"extra"}), "unexpected argument 'extra'");
  // A linear-only estimator on a nonlinear scenario.
  ExpectBadInput({"falsify", "--scenario", "pendulum", "--estimator", "kf", "--out", "ce.csv"},
                 "estimator kf: needs a linear model");
}

TEST_F(CliTest, EstimateScenarioOptions) {
  ExpectBadInput({"estimate", "--model", "model.yaml", "--scenario", "scalar", "--data", "data.csv",
                  "--estimator", "kf", "--out", "out.csv"},
                 "--scenario: is an alternative to --model");
  ExpectBadInput({"estimate", "--model", "model.yaml", "--scenario-param", "q=1", "--data",
                  "data.csv", "--estimator", "kf", "--out", "out.csv"},
                 "--scenario-param: needs --scenario");
  ExpectBadInput({"estimate", "--scenario", "scalr", "--data", "data.csv", "--estimator", "kf",
                  "--out", "out.csv"},
                 "unknown scenario 'scalr'");
  // data.csv is the cart example (1 input, 1 output): not constant-velocity's header.
  ExpectBadInput({"estimate", "--scenario", "constant-velocity", "--data", "data.csv",
                  "--estimator", "kf", "--out", "out.csv"},
                 "data.csv:1: expected the header t,u0,u1,y0,y1");
}

// Subnormal values are numbers like any other: they were "internal error: stod" (exit 1) for an
// estimator parameter, a pf floor and a scenario parameter.
TEST_F(CliTest, SubnormalParametersAreNumbers) {
  std::vector<std::string> args = Estimate("model.yaml", "data.csv", {"--param", "floor=1e-320"});
  args[6] = "pf";
  Result r = Run(args);
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;
  r = Run({"falsify", "--scenario", "scalar", "--scenario-param", "q=1e-320", "--estimator",
           "sm-ellipsoid", "--budget", "20", "--horizon", "2"});
  EXPECT_EQ(r.status, 0) << r.err;
  // sbm's eta is 0 or in [1e-6, 1 - 1e-6]; a subnormal eta is refused naming it (it made every
  // step degenerate), and fit-gain --eta says the same.
  args = Estimate("model.yaml", "data.csv", {"--param", "eta=1e-320"});
  args[6] = "sbm";
  ExpectBadInput(args, "estimator sbm: eta: 1e-320 is neither 0");
  ExpectBadInput({"fit-gain", "--scenario", "scalar", "--eta", "1e-320", "--out", "g.yaml"},
                 "--eta: '1e-320' is not `optimal` (also written 0) or a number in [1e-06, ");
}

// Each message names what is wrong, and the option.
TEST_F(CliTest, MessagesDoNotMislead) {
  std::vector<std::string> args =
      Estimate("model.yaml", "data.csv", {"--param", "confidence=1e-400"});
  args[6] = "kf";
  ExpectBadInput(args, "estimator kf: confidence: '1e-400' is too close to zero for a double");
  args = Estimate("model.yaml", "data.csv", {"--param", "seed=18446744073709551615"});
  args[6] = "pf";
  ExpectBadInput(args,
                 "estimator pf: seed: '18446744073709551615' is outside [0, 9007199254740991]");
  args = Estimate("model.yaml", "data.csv");
  args[8] = "";
  ExpectBadInput(args, "--out: empty value");
  // One seed range everywhere: falsify and fit-gain took only 2^31 - 1.
  const Result r = Run({"falsify", "--scenario", "scalar", "--estimator", "kf", "--budget", "10",
                        "--horizon", "1", "--seed", "9007199254740991"});
  EXPECT_EQ(r.status, 0) << r.err;
  ExpectBadInput(
      {"falsify", "--scenario", "scalar", "--estimator", "kf", "--seed", "9007199254740992"},
      "--seed: '9007199254740992' is outside [0, 9007199254740991]");
  ExpectBadInput(
      {"fit-gain", "--scenario", "scalar", "--seed", "18446744073709551615", "--out", "g.yaml"},
      "--seed: '18446744073709551615' is outside [0, 9007199254740991]");
}

// A 10 MB token, control bytes and a NUL-free escape: one short line on stderr.
TEST_F(CliTest, ErrorsAreOneShortLine) {
  // 10 MB on purpose: the message must quote a short excerpt of it.
  const std::string token(10'000'000, '7');  // NOLINT(bugprone-string-constructor)
  std::string data = Slurp(dir_ / "data.csv");
  data.replace(data.find("0.344060"), 8, token + "x");
  WriteFile(dir_ / "long.csv", data);
  Result r = Run(Estimate("model.yaml", "long.csv"));
  EXPECT_EQ(r.status, 2);
  EXPECT_LT(r.err.size(), 200u) << r.err.substr(0, 300);
  EXPECT_EQ(Lines(r.err).size(), 1u);
  r = Run({"list", "a\x1b[2Jb"});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("unexpected argument 'a\\x1b[2Jb'"), std::string::npos) << r.err;
}

TEST_F(CliTest, DataWithAByteOrderMarkReads) {
  WriteFile(dir_ / "bom.csv", "\xEF\xBB\xBF" + Slurp(dir_ / "data.csv"));
  const Result r = Run(Estimate("model.yaml", "bom.csv"));
  EXPECT_EQ(r.status, 0) << r.err;
  EditData("time.csv", 6, "3,0.47,0.33,0.33,0.006");  // t = 3 again, after line 5's t = 3
  ExpectBadInput(Estimate("model.yaml", "time.csv"), "time.csv:6: t: '3' does not follow 3");
}

// Columns of `list` line up; a long value no longer runs into the next column.
TEST_F(CliTest, ListColumnsLineUp) {
  const Result r = Run({"list"});
  ASSERT_EQ(r.status, 0);
  const std::vector<std::string> lines = Lines(r.out);
  // Every parameter line of the estimators section starts its type column at the same offset.
  std::size_t type_column = std::string::npos;
  for (const std::string& line : lines) {
    if (line.empty()) break;
    if (line.rfind("      ", 0) != 0 || line.find("(no parameters)") != std::string::npos) {
      continue;
    }
    const std::size_t name_end = line.find(' ', 6);
    const std::size_t type_at = line.find_first_not_of(' ', name_end);
    ASSERT_GE(type_at, name_end + 2) << line;
    if (type_column == std::string::npos) type_column = type_at;
    EXPECT_EQ(type_at, type_column) << line;
  }
  EXPECT_NE(type_column, std::string::npos);
  // The seed range is written as an integer.
  EXPECT_NE(r.out.find("[0, 9007199254740991]"), std::string::npos);
}

}  // namespace
