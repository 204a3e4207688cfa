// `beliefbench train` and `beliefbench eval` end to end on tiny runs: the policy file and its
// curve, the same bytes for the same command (but the wall clock), the evaluations --eval-every
// asks for, eval's JSON summary for any --threads, scripted policies, and bad input (exit 2, one
// line naming the culprit, nothing written).
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "support/cli_harness.h"

namespace {

using Json = nlohmann::json;

using bb::testing::CliResult;
using bb::testing::CsvFields;
using bb::testing::Lines;
using bb::testing::Slurp;
using bb::testing::WriteFile;

constexpr const char* kCurveHeader =
    "steps,wall_seconds,episodes,mean_return,mean_cost,policy_loss,value_loss,entropy,approx_kl,"
    "clip_fraction,explained_variance,learning_rate,eval_return,eval_cost";

// 4 rollouts of 64 steps, 2 epochs of 4 minibatches, 2 x 8 units: a few milliseconds.
std::vector<std::string> TinyTrain(const std::string& out, const std::string& estimator,
                                   const std::vector<std::string>& extra = {}) {
  std::vector<std::string> args = {"train",
                                   "--task",
                                   "mountain-hike",
                                   "--estimator",
                                   estimator,
                                   "--seed",
                                   "1",
                                   "--steps",
                                   "256",
                                   "--ppo-param",
                                   "num_steps=64",
                                   "--ppo-param",
                                   "num_minibatches=4",
                                   "--ppo-param",
                                   "update_epochs=2",
                                   "--ppo-param",
                                   "hidden_units=8",
                                   "--out",
                                   out,
                                   "--quiet"};
  args.insert(args.end(), extra.begin(), extra.end());
  return args;
}

// The text without its lines that hold the wall clock ("wall_seconds": ...).
std::string WithoutWallClock(const std::string& policy_text) {
  std::string out;
  for (const std::string& line : Lines(policy_text)) {
    if (line.find("\"wall_seconds\":") == std::string::npos) out += line + "\n";
  }
  return out;
}

// The curve without its wall_seconds column (the second).
std::string CurveWithoutWallClock(const std::string& csv) {
  std::string out;
  for (const std::string& line : Lines(csv)) {
    std::vector<std::string> fields = CsvFields(line);
    fields.erase(fields.begin() + 1);
    for (const std::string& f : fields) out += f + ",";
    out += "\n";
  }
  return out;
}

class TrainEvalTest : public bb::testing::CliFixture {
 protected:
  TrainEvalTest() : CliFixture("bb-train-eval") {}

  // Trains the tiny policy behind `estimator` into dir_/`out` (asserting success).
  void Train(const std::string& out, const std::string& estimator = "sm-ellipsoid",
             const std::vector<std::string>& extra = {}) const {
    const CliResult r = Run(TinyTrain(out, estimator, extra));
    ASSERT_EQ(r.status, 0) << r.err;
  }

  Json EvalJson(const std::vector<std::string>& args) const {
    std::vector<std::string> full = {"eval"};
    full.insert(full.end(), args.begin(), args.end());
    full.insert(full.end(), {"--json", "--quiet"});
    const CliResult r = Run(full);
    EXPECT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(Lines(r.out).size(), 1u) << r.out;
    return r.status == 0 ? Json::parse(r.out) : Json();
  }
};

TEST_F(TrainEvalTest, TrainWritesThePolicyAndItsCurve) {
  const CliResult r = Run(TinyTrain("policy.json", "sm-ellipsoid"));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.err, "");  // --quiet, and no interruption
  EXPECT_NE(r.out.find("wrote policy.json and policy.curve.csv\n"), std::string::npos) << r.out;
  EXPECT_EQ(Entries(), (std::vector<std::string>{"policy.curve.csv", "policy.json"}));

  const Json policy = Json::parse(Slurp(dir_ / "policy.json"));
  EXPECT_EQ(policy["format"], "beliefbench-policy");
  EXPECT_EQ(policy["partial"], false);
  EXPECT_EQ(policy["training"]["steps"], 256);
  EXPECT_EQ(policy["training"]["updates"], 4);
  EXPECT_EQ(policy["training"]["ppo"]["num_steps"], "64");
  EXPECT_EQ(policy["estimator"]["type"], "sm-ellipsoid");
  EXPECT_EQ(policy["features"]["map"], "set");

  const std::vector<std::string> curve = Lines(Slurp(dir_ / "policy.curve.csv"));
  ASSERT_EQ(curve.size(), 5u);  // the header and one row per update
  EXPECT_EQ(curve[0], kCurveHeader);
  const std::size_t columns = CsvFields(kCurveHeader).size();
  for (std::size_t row = 1; row < curve.size(); ++row) {
    const std::vector<std::string> fields = CsvFields(curve[row]);
    ASSERT_EQ(fields.size(), columns) << curve[row];
    EXPECT_EQ(fields[0], std::to_string(64 * row));  // steps, increasing
    EXPECT_EQ(fields[12], "") << "no evaluation without --eval-every";
    EXPECT_EQ(fields[13], "");
  }
}

TEST_F(TrainEvalTest, TheSameCommandWritesTheSameBytesButTheClock) {
  Train("a.json");
  Train("b.json");
  const std::string a = Slurp(dir_ / "a.json"), b = Slurp(dir_ / "b.json");
  ASSERT_NE(a.find("\"wall_seconds\":"), std::string::npos);
  EXPECT_EQ(WithoutWallClock(a), WithoutWallClock(b));
  EXPECT_EQ(Lines(WithoutWallClock(a)).size() + 1, Lines(a).size());  // only that line went
  EXPECT_EQ(CurveWithoutWallClock(Slurp(dir_ / "a.curve.csv")),
            CurveWithoutWallClock(Slurp(dir_ / "b.curve.csv")));
  // Another seed, other weights.
  std::vector<std::string> other = TinyTrain("c.json", "sm-ellipsoid");
  other[6] = "2";  // --seed
  ASSERT_EQ(other[5], "--seed");
  ASSERT_EQ(Run(other).status, 0);
  EXPECT_NE(WithoutWallClock(Slurp(dir_ / "c.json")), WithoutWallClock(a));
}

// --eval-every 128 on 64-step rollouts: an evaluation after the updates at 128 and 256 steps.
TEST_F(TrainEvalTest, EvalEveryFillsTheEvaluationColumns) {
  Train("policy.json", "sm-ellipsoid", {"--eval-every", "128", "--eval-episodes", "2"});
  const std::vector<std::string> curve = Lines(Slurp(dir_ / "policy.curve.csv"));
  ASSERT_EQ(curve.size(), 5u);
  for (std::size_t row = 1; row < curve.size(); ++row) {
    const std::vector<std::string> fields = CsvFields(curve[row]);
    const bool due = row % 2 == 0;
    EXPECT_EQ(fields[12].empty(), !due) << curve[row];
    EXPECT_EQ(fields[13].empty(), !due) << curve[row];
  }
  EXPECT_NO_THROW((void)std::stod(CsvFields(curve[4])[12]));
}

TEST_F(TrainEvalTest, EvalSummarisesAPolicyFileForAnyThreadCount) {
  Train("policy.json");
  const std::vector<std::string> args = {"--policy", "policy.json", "--episodes",
                                         "5",        "--seed",      "3"};
  std::vector<std::string> one = args, two = args;
  one.insert(one.end(), {"--threads", "1"});
  two.insert(two.end(), {"--threads", "2"});
  const Json j = EvalJson(one);
  ASSERT_TRUE(j.is_object());
  EXPECT_EQ(j["episodes"], 5);
  for (const char* key : {"return_mean", "return_std", "cost_mean", "contained_fraction"}) {
    EXPECT_TRUE(j[key].is_number()) << key;
  }
  ASSERT_TRUE(j["return_ci95"].is_array());
  ASSERT_EQ(j["return_ci95"].size(), 2u);
  EXPECT_LE(j["return_ci95"][0].get<double>(), j["return_mean"].get<double>());
  EXPECT_GE(j["return_ci95"][1].get<double>(), j["return_mean"].get<double>());
  EXPECT_TRUE(j["violation_episodes"].is_number_integer());
  EXPECT_EQ(j["contained_fraction"], 1.0);  // sm-ellipsoid, the file's estimator, is guaranteed
  EXPECT_EQ(j["estimator"], "sm-ellipsoid");
  EXPECT_EQ(j["task"], "mountain-hike");
  EXPECT_EQ(j["policy"], "policy");
  EXPECT_EQ(EvalJson(two), j);  // every figure, whatever the thread count

  // The Gaussian's samples act otherwise than its mean.
  std::vector<std::string> stochastic = args;
  stochastic.push_back("--stochastic");
  EXPECT_NE(EvalJson(stochastic)["return_mean"], j["return_mean"]);
}

TEST_F(TrainEvalTest, EvalRunsScriptedPoliciesAndTheObservationBaseline) {
  const Json greedy = EvalJson({"--policy", "greedy", "--task", "mountain-hike", "--estimator",
                                "sm-ellipsoid", "--episodes", "5", "--seed", "3"});
  EXPECT_EQ(greedy["policy"], "greedy");
  EXPECT_EQ(greedy["episodes"], 5);
  EXPECT_TRUE(greedy["return_mean"].is_number());

  Train("raw.json", "none");
  const Json raw = EvalJson({"--policy", "raw.json", "--episodes", "3", "--seed", "3"});
  EXPECT_EQ(raw["estimator"], "none");
  EXPECT_TRUE(raw["contained_fraction"].is_null());  // no belief to contain the state
}

TEST_F(TrainEvalTest, BadTrainingInputIsNamed) {
  ExpectBadInput(TinyTrain("p.json", "sm-ellipsoid", {"--ppo-param", "learning_rat=1e-3"}),
                 "--ppo-param: unknown parameter 'learning_rat'");
  ExpectBadInput(TinyTrain("p.json", "sm-ellipsoid", {"--ppo-param", "gamma=2"}),
                 "--ppo-param: gamma: '2' is outside [0, 1]");
  std::vector<std::string> minibatches = TinyTrain("p.json", "sm-ellipsoid");
  *std::find(minibatches.begin(), minibatches.end(), "num_minibatches=4") = "num_minibatches=5";
  ExpectBadInput(minibatches,
                 "--ppo-param: num_minibatches: num_envs * num_steps = 64 is not a multiple of 5");
  std::vector<std::string> steps = TinyTrain("p.json", "sm-ellipsoid");
  ASSERT_EQ(steps[7], "--steps");
  // The project's one number parser decides (bb/core/number_text.h).
  for (const char* bad : {"0", "-5", "99999999999999999999"}) {
    steps[8] = bad;
    ExpectBadInput(steps, "--steps: '" + std::string(bad) + "' is outside [1, ");
  }
  for (const char* bad : {"abc", "1e6", "2e6"}) {
    steps[8] = bad;
    ExpectBadInput(steps, "--steps: '" + std::string(bad) + "' is not a whole number");
  }
  steps[8] = "";
  ExpectBadInput(steps, "--steps: empty value");
  steps[8] = "63";
  ExpectBadInput(steps, "--steps: 63 is below one rollout (num_envs * num_steps = 64)");
  ExpectBadInput(TinyTrain("p.json", "sm-ellipsoid", {"--eval-every", "0"}),
                 "--eval-every: '0' is outside [1, ");
  ExpectBadInput(TinyTrain("nowhere/p.json", "sm-ellipsoid"),
                 "--out nowhere/p.json: its folder does not exist");
  ExpectBadInput(TinyTrain("p.json", "sm-elipsoid"), "--estimator: unknown estimator");
  ExpectBadInput(TinyTrain("p.json", "none", {"--param", "tolerance=1"}),
                 "--estimator: estimator none (the observation baseline) takes no parameters");
  ExpectBadInput(TinyTrain("p.json", "sm-ellipsoid", {"--param", "tolerence=1"}),
                 "--estimator sm-ellipsoid: unknown parameter 'tolerence'");
}

TEST_F(TrainEvalTest, BadPolicyFilesAreNamed) {
  Train("policy.json");
  const std::string text = Slurp(dir_ / "policy.json");
  WriteFile(dir_ / "half.json", text.substr(0, text.size() / 2));
  Json v2 = Json::parse(text);
  v2["version"] = 2;
  WriteFile(dir_ / "v2.json", v2.dump(1));
  const auto eval = [](const std::string& policy, const std::vector<std::string>& extra = {}) {
    std::vector<std::string> args = {"eval", policy, "--episodes", "5", "--seed", "3", "--json"};
    args.insert(args.begin() + 1, "--policy");
    args.insert(args.end(), extra.begin(), extra.end());
    return args;
  };
  ExpectBadInput(eval("missing.json"), "missing.json: no such file");
  ExpectBadInput(eval("half.json"), "half.json: not a valid policy file (JSON: ");
  ExpectBadInput(eval("v2.json"), "v2.json: version: 2; this beliefbench reads version 1");
  ExpectBadInput(eval("policy.json", {"--estimator", "kf"}),
                 "policy policy.json: trained on set features of length 4 (task mountain-hike "
                 "behind estimator "
                 "sm-ellipsoid), this run gives gaussian features of length 4");
  // safe-nav's state has 4 entries: the set features are 8 long.
  ExpectBadInput(eval("policy.json", {"--task", "safe-nav"}),
                 "policy policy.json: trained on set features of length 4 (task mountain-hike "
                 "behind estimator "
                 "sm-ellipsoid), this run gives set features of length 8");
  ExpectBadInput(eval("policy.json", {"--policy-param", "x=1"}), "--policy-param");
}

}  // namespace
