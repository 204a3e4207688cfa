// Constant sbm gains: the gain file (bit-exact round trip, strict reader with errors naming the
// file and field) and the learning with NLopt (never worse than its start, beats naive gains,
// deterministic, the learned gain keeps the guarantee on fresh data).
#include "bb/estimators/set_membership/sbm_gain.h"

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <regex>
#include <string>
#include <vector>

#include "bb/core/error.h"
#include "bb/core/number_text.h"
#include "bb/core/random.h"
#include "bb/envs/noise.h"
#include "bb/envs/scenario.h"
#include "bb/envs/simulate.h"
#include "bb/estimators/registry.h"
#include "bb/estimators/set_membership/sbm.h"
#include "support/temp_dir.h"

namespace bb {
namespace {

namespace fs = std::filesystem;

// Entry by entry on the bits: -0.0 and 0.0 differ, nothing is compared with a tolerance.
bool SameBits(const Mat& a, const Mat& b) {
  if (a.rows() != b.rows() || a.cols() != b.cols()) return false;
  for (Eigen::Index i = 0; i < a.size(); ++i) {
    if (std::bit_cast<std::uint64_t>(a.data()[i]) != std::bit_cast<std::uint64_t>(b.data()[i])) {
      return false;
    }
  }
  return true;
}

GainFile SampleFile(bool with_training) {
  GainFile file;
  file.gain.resize(3, 2);
  // Values whose shortest decimal form is long, tiny, huge, negative zero and subnormal.
  file.gain << 0.1 + 0.2, -1.0 / 3.0, 1e-300, std::numeric_limits<double>::denorm_min(), -0.0,
      6.02214076e23;
  file.eta = 0.1 + 0.7;
  if (with_training) {
    GainTraining t;
    t.generator = "beliefbench test";
    t.scenario = "random-stable";
    t.scenario_params = {{"state_dim", "3"}, {"noise_shape", "box"}};
    t.noise = "truncated-gaussian";
    t.noise_params = {{"sigma", "0.5"}};
    t.missing_probability = 0.1;
    t.trials = 20;
    t.steps = 100;
    t.seed = kMaxSeed;  // the largest seed a gain file holds
    t.algorithm = "LN_BOBYQA";
    t.max_evaluations = 400;
    t.evaluations = 123;
    t.initial_objective = 1.0 / 7.0;
    t.objective = 2.0 / 17.0;
    t.optimal_objective = 0.1;
    file.training = t;
  }
  return file;
}

TEST(GainFile, RoundTripIsBitExact) {
  for (const bool training : {false, true}) {
    const GainFile file = SampleFile(training);
    const GainFile back = ParseGainFile(FormatGainFile(file), "mem.yaml");
    ASSERT_EQ(back.gain.rows(), 3);
    ASSERT_EQ(back.gain.cols(), 2);
    EXPECT_TRUE(SameBits(back.gain, file.gain));
    EXPECT_EQ(back.eta, file.eta);
    ASSERT_EQ(back.training.has_value(), training);
    if (training) {
      const GainTraining& a = *file.training;
      const GainTraining& b = *back.training;
      EXPECT_EQ(b.generator, a.generator);
      EXPECT_EQ(b.scenario, a.scenario);
      EXPECT_EQ(b.scenario_params, a.scenario_params);
      EXPECT_EQ(b.noise, a.noise);
      EXPECT_EQ(b.noise_params, a.noise_params);
      EXPECT_EQ(b.missing_probability, a.missing_probability);
      EXPECT_EQ(b.trials, a.trials);
      EXPECT_EQ(b.steps, a.steps);
      EXPECT_EQ(b.seed, a.seed);
      EXPECT_EQ(b.algorithm, a.algorithm);
      EXPECT_EQ(b.max_evaluations, a.max_evaluations);
      EXPECT_EQ(b.evaluations, a.evaluations);
      EXPECT_EQ(b.initial_objective, a.initial_objective);
      EXPECT_EQ(b.objective, a.objective);
      EXPECT_EQ(b.optimal_objective, a.optimal_objective);
    }
  }
  GainFile optimal = SampleFile(false);
  optimal.eta = kSbmOptimalEta;
  const std::string text = FormatGainFile(optimal);
  EXPECT_NE(text.find("eta: optimal"), std::string::npos);
  EXPECT_EQ(ParseGainFile(text, "mem.yaml").eta, kSbmOptimalEta);
}

TEST(GainFile, FormatRejectsBadContent) {
  GainFile file = SampleFile(false);
  file.gain(0, 0) = std::nan("");
  EXPECT_THROW(FormatGainFile(file), std::invalid_argument);
  file = SampleFile(false);
  file.eta = 1;
  EXPECT_THROW(FormatGainFile(file), std::invalid_argument);
  EXPECT_THROW(FormatGainFile(GainFile{}), std::invalid_argument);
}

// The error message for `text` (or "(no error)").
// The position ("g.yaml:5:6") is removed; ErrorsGiveThePosition checks it.
std::string ParseError(const std::string& text) {
  try {
    ParseGainFile(text, "g.yaml");
  } catch (const InputError& e) {
    return std::regex_replace(e.what(), std::regex("^g\\.yaml:[0-9]+:[0-9]+"), "g.yaml");
  }
  return "(no error)";
}

const char* const kGood = R"(format: beliefbench-sbm-gain
version: 1
state_dim: 2
obs_dim: 1
eta: 0.5
gain:
  - [0.5]
  - [0.25]
)";

std::string Replace(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return text.replace(at, from.size(), to);
}

TEST(GainFile, ErrorsNameTheFileAndField) {
  EXPECT_EQ(ParseError(kGood), "(no error)");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"", "g.yaml: empty gain file"},
      {"[1, 2]", "g.yaml: expected a mapping"},
      {"format: [\n", "g.yaml: not valid YAML"},
      {std::string(kGood) + "extra: 1\n", "g.yaml: extra: unknown key"},
      {std::string(kGood) + "eta: 0.2\n", "g.yaml: eta: duplicate key"},
      {Replace(kGood, "format: beliefbench-sbm-gain\n", ""), "g.yaml: format: missing"},
      {Replace(kGood, "beliefbench-sbm-gain", "other"), "g.yaml: format: 'other' is not"},
      {Replace(kGood, "version: 1", "version: 2"), "g.yaml: version: 2 is not supported"},
      {Replace(kGood, "state_dim: 2", "state_dim: 3"), "g.yaml: gain: expected 3 rows"},
      {Replace(kGood, "state_dim: 2", "state_dim: two"), "g.yaml: state_dim: 'two'"},
      {Replace(kGood, "obs_dim: 1", "obs_dim: 2"), "g.yaml: gain[0]: expected 2 entries"},
      {Replace(kGood, "[0.25]", "[.nan]"), "g.yaml: gain[1][0]: '.nan' is not a finite number"},
      {Replace(kGood, "[0.25]", "[1e999]"), "g.yaml: gain[1][0]: '1e999' is too large"},
      {Replace(kGood, "[0.25]", "[abc]"), "g.yaml: gain[1][0]: 'abc'"},
      {Replace(kGood, "[0.25]", "0.25"), "g.yaml: gain[1]: expected a row"},
      {Replace(kGood, "eta: 0.5", "eta: 1"),
       "g.yaml: eta: '1' is not 'optimal' (also written 0) or a number in [1e-06, 0.999999]"},
      {Replace(kGood, "eta: 0.5", "eta: 1e-320"), "g.yaml: eta: '1e-320' is not 'optimal'"},
      {Replace(kGood, "eta: 0.5", "eta: -0.1"), "g.yaml: eta: '-0.1' is not 'optimal'"},
      {Replace(kGood, "eta: 0.5", "eta: best"), "g.yaml: eta: 'best' is not a number"},
      {Replace(kGood, "eta: 0.5", "eta: [0.5]"), "g.yaml: eta: expected 'optimal' or a number"},
      {std::string(kGood) + "training: {scenario: x}\n", "g.yaml: training.generator: missing"},
      {std::string(kGood) + "training: 3\n", "g.yaml: training: expected a mapping"},
  };
  for (const auto& [text, expected] : cases) {
    const std::string got = ParseError(text);
    EXPECT_EQ(got.rfind(expected, 0), 0u) << "got: " << got << "\nexpected prefix: " << expected;
  }
  // A training section with a bad field names it.
  const std::string training = FormatGainFile(SampleFile(true));
  EXPECT_EQ(
      ParseError(Replace(training, "trials: 20", "trials: -1")).rfind("g.yaml: training.trials", 0),
      0u);
}

// The shape of every YAML reader's messages: "<file>:<line>:<column>: <key>: <what>".
TEST(GainFile, ErrorsGiveThePosition) {
  try {
    ParseGainFile(Replace(kGood, "[0.25]", "[0.25x]"), "g.yaml");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "g.yaml:8:6: gain[1][0]: '0.25x' is not a number");
  }
}

// `fit-gain --help` says the optimal eta is "also written 0": a file with eta: 0 was rejected.
TEST(GainFile, EtaZeroIsOptimal) {
  EXPECT_EQ(ParseGainFile(Replace(kGood, "eta: 0.5", "eta: 0"), "g.yaml").eta, kSbmOptimalEta);
  EXPECT_EQ(ParseGainFile(Replace(kGood, "eta: 0.5", "eta: 0.999999"), "g.yaml").eta, 0.999999);
  EXPECT_EQ(ParseGainFile(Replace(kGood, "eta: 0.5", "eta: 1e-06"), "g.yaml").eta, 1e-6);
}

// Found by fuzzing (fuzz/gain_file_fuzz): a few bytes asking for 40 x 2^20 entries allocated the
// 320 MB matrix before the first row was found empty. The rows are checked first now.
TEST(GainFile, RowsAreCheckedBeforeTheGainIsAllocated) {
  std::string rows;
  for (int i = 0; i < 40; ++i) rows += i == 0 ? "[]" : ", []";
  const std::string text =
      "format: beliefbench-sbm-gain\nversion: 1\nstate_dim: 40\n"
      "obs_dim: 1048576\neta: 0.5\ngain: [" +
      rows + "]\n";
  EXPECT_EQ(ParseError(text), "g.yaml: gain[0]: expected 1048576 entries (obs_dim), got 0");
}

// Found by fuzzing (fuzz/gain_file_fuzz): bytes that are not UTF-8 were read into the training
// record as they were, and FormatGainFile, quoting a value that also holds a control byte, wrote
// them as U+FFFD: the file read back differed. YAML input must be UTF-8, and says where it is not.
TEST(GainFile, TextThatIsNotUtf8IsRefused) {
  const std::string training = FormatGainFile(SampleFile(true));
  const std::string bad = Replace(Replace(training, "scenario: random-stable",
                                          "scenario: p\x9c\x9c"
                                          "endulum"),
                                  "algorithm: LN_BOBYQA", "algorithm: LN_B\x12OBYQA");
  try {
    ParseGainFile(bad, "g.yaml");
    FAIL() << "no error";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    EXPECT_NE(message.find(": not valid YAML: byte 0x9c is not UTF-8 (save the file as UTF-8)"),
              std::string::npos)
        << message;
    // Line and column of the first bad byte, counted like the YAML positions.
    const std::size_t line = static_cast<std::size_t>(
        std::count(training.begin(),
                   training.begin() + static_cast<long>(training.find("scenario: random")), '\n'));
    EXPECT_EQ(message.rfind(fmt::format("g.yaml:{}:{}: ", line + 1, 14), 0), 0u) << message;
  }
  // Well-formed UTF-8 is text like any other, and survives the round trip.
  const GainFile accented = ParseGainFile(
      Replace(training, "beliefbench test", "beliefbench \xC3\xA9t\xC3\xA9"), "g.yaml");
  EXPECT_EQ(accented.training->generator, "beliefbench \xC3\xA9t\xC3\xA9");
  EXPECT_EQ(ParseGainFile(FormatGainFile(accented), "g.yaml").training->generator,
            accented.training->generator);
}

class ScratchDir : public ::testing::Test {
 protected:
  ::bb::testing::TempDir scratch_{"bb-sbm-gain"};
  const fs::path& dir_ = scratch_.path();
};

using GainFileOnDisk = ScratchDir;

TEST_F(GainFileOnDisk, ReadNamesThePath) {
  const fs::path path = dir_ / "gain.yaml";
  EXPECT_THROW(ReadGainFile(path.string()), InputError);
  try {
    ReadGainFile(path.string());
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), path.string() + ": no such file");
  }
  std::ofstream(path) << Replace(kGood, "[0.25]", "[x]");
  try {
    ReadGainFile(path.string());
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(path.string() + ":8:6: gain[1][0]", 0), 0u) << e.what();
  }
  std::ofstream(path) << kGood;
  EXPECT_EQ(ReadGainFile(path.string()).gain(1, 0), 0.25);
  EXPECT_THROW(ReadGainFile(dir_.string()), InputError);
}

// Training data: constant-velocity, uniform noise (small, to keep the fit fast).
std::vector<Trajectory> Training(const Scenario& scenario, int trials, int steps,
                                 const std::string& noise_name, std::uint64_t seed) {
  const auto noise = MakeNoiseGenerator(noise_name, {});
  std::vector<Trajectory> out;
  for (int trial = 0; trial < trials; ++trial) {
    Rng rng = MakeRng(seed, {static_cast<std::uint64_t>(trial)});
    out.push_back(Simulate(scenario, *noise, {.steps = steps, .missing_probability = 0.05}, rng));
  }
  return out;
}

using GainFit = ScratchDir;

// The learned gain: never worse than its start, better than naive gains on its training data,
// deterministic, bit-exact through a save and reload (same sets), and sound on fresh data.
TEST_F(GainFit, LearnsAGainThatBeatsNaiveGainsAndSurvivesReload) {
  const auto scenario = MakeScenario("constant-velocity", {});
  const SystemModel& model = scenario->model();
  const std::vector<Trajectory> training = Training(*scenario, 6, 60, "uniform", 5);
  GainFitOptions options;
  options.max_evaluations = 150;
  const GainFitResult fit = FitGain(model, training, options);
  ASSERT_EQ(fit.gain.rows(), 4);
  ASSERT_EQ(fit.gain.cols(), 2);
  EXPECT_EQ(fit.algorithm, "LN_BOBYQA");
  EXPECT_LE(fit.evaluations, options.max_evaluations);
  EXPECT_LE(fit.objective, fit.initial_objective);
  EXPECT_EQ(fit.objective, MeanSbmTrace(model, training, &fit.gain, fit.eta));
  // The per-step optimal gain adapts to the transient; one constant gain cannot beat it.
  EXPECT_GE(fit.objective, fit.optimal_objective * (1 - 1e-9));

  // Naive gains: none, the pseudo-inverse of C (trust the measurement), half of it.
  const Mat pinv = model.linear.C.completeOrthogonalDecomposition().pseudoInverse();
  for (const Mat& naive : {Mat(Mat::Zero(4, 2)), pinv, Mat(0.5 * pinv)}) {
    EXPECT_LT(fit.objective, MeanSbmTrace(model, training, &naive, fit.eta)) << naive.transpose();
  }

  // Deterministic.
  const GainFitResult again = FitGain(model, training, options);
  EXPECT_EQ(again.gain, fit.gain);
  EXPECT_EQ(again.objective, fit.objective);

  // Save (as the CLI does) and reload: bit-exact, and the estimator built from the file gives the
  // same sets as the fitted gain.
  GainFile file;
  file.gain = fit.gain;
  file.eta = fit.eta;
  GainTraining record;
  record.scenario = "constant-velocity";
  record.noise = "uniform";
  record.trials = 6;
  record.steps = 60;
  record.algorithm = fit.algorithm;
  record.max_evaluations = options.max_evaluations;
  record.evaluations = fit.evaluations;
  record.initial_objective = fit.initial_objective;
  record.objective = fit.objective;
  record.optimal_objective = fit.optimal_objective;
  file.training = record;
  const fs::path path = dir_ / "gain.yaml";
  std::ofstream(path) << FormatGainFile(file);
  const GainFile back = ReadGainFile(path.string());
  EXPECT_TRUE(SameBits(back.gain, fit.gain));
  EXPECT_EQ(MeanSbmTrace(model, training, &back.gain, back.eta), fit.objective);
  auto learned =
      BuiltinRegistry().Create("sbm", model, {{"gain", "learned"}, {"gain_file", path.string()}});
  auto direct =
      BuiltinRegistry().Create("sbm", model, {{"gain", "fixed"}, {"gain_file", path.string()}});
  learned->Reset(model.initial_set());
  direct->Reset(model.initial_set());
  for (int t = 0; t < 20; ++t) {
    learned->Update(training[0].observations.col(t));
    direct->Update(training[0].observations.col(t));
    ASSERT_EQ(learned->belief().set.shape(), direct->belief().set.shape());
    learned->Predict(training[0].inputs.col(t));
    direct->Predict(training[0].inputs.col(t));
  }

  // Fresh data under worst-case noise: the learned gain keeps the guarantee.
  for (const char* noise : {"boundary", "vertex"}) {
    for (const Trajectory& traj : Training(*scenario, 4, 80, noise, 99)) {
      learned->Reset(model.initial_set());
      for (int t = 0; t < traj.steps(); ++t) {
        if (traj.observed[t]) {
          learned->Update(traj.observations.col(t));
        } else {
          learned->UpdateMissing();
        }
        ASSERT_TRUE(learned->belief().set.Contains(traj.states.col(t))) << noise << " t=" << t;
        learned->Predict(traj.inputs.col(t));
      }
    }
  }
}

TEST_F(GainFit, LearnedFileRulesForTheEtaParameter) {
  const auto scenario = MakeScenario("scalar", {});
  const SystemModel& model = scenario->model();
  const std::vector<Trajectory> training = Training(*scenario, 3, 40, "uniform", 6);
  GainFitOptions options;
  options.eta = 0.4;
  options.max_evaluations = 40;
  const GainFitResult fit = FitGain(model, training, options);
  EXPECT_EQ(fit.algorithm, "LN_SBPLX");  // a 1 x 1 gain
  EXPECT_LE(fit.objective, fit.initial_objective);
  GainFile file;
  file.gain = fit.gain;
  file.eta = fit.eta;
  const fs::path hand = dir_ / "hand.yaml";
  std::ofstream(hand) << FormatGainFile(file);
  GainTraining record;
  record.trials = 3;
  record.steps = 40;
  record.max_evaluations = options.max_evaluations;
  file.training = record;
  const fs::path learned = dir_ / "learned.yaml";
  std::ofstream(learned) << FormatGainFile(file);

  const auto error = [&](const RawParams& params) -> std::string {
    try {
      BuiltinRegistry().Create("sbm", model, params);
    } catch (const InputError& e) {
      return e.what();
    }
    return "(no error)";
  };
  EXPECT_EQ(error({{"gain", "learned"}, {"gain_file", learned.string()}}), "(no error)");
  EXPECT_EQ(error({{"gain", "learned"}, {"gain_file", learned.string()}, {"eta", "0.4"}}),
            "(no error)");
  EXPECT_NE(error({{"gain", "learned"}, {"gain_file", learned.string()}, {"eta", "0.5"}})
                .find("estimator sbm: eta: 0.5 differs"),
            std::string::npos);
  // A hand-written file (no training section) is for gain: fixed.
  EXPECT_EQ(error({{"gain", "learned"}, {"gain_file", hand.string()}}),
            hand.string() +
                ": training: missing: not a learned gain (use gain: fixed for a "
                "hand-written one)");
  EXPECT_EQ(error({{"gain", "fixed"}, {"gain_file", hand.string()}, {"eta", "0.7"}}), "(no error)");
  // A gain of the wrong shape names the file and the field.
  const auto other = MakeScenario("constant-velocity", {});
  try {
    BuiltinRegistry().Create("sbm", other->model(),
                             {{"gain", "learned"}, {"gain_file", learned.string()}});
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              learned.string() + ": gain: is 1 x 1; this model needs 4 x 2 (state_dim x obs_dim)");
  }
}

TEST(GainFitInput, MisuseThrows) {
  const auto scenario = MakeScenario("scalar", {});
  EXPECT_THROW(FitGain(scenario->model(), {}), std::invalid_argument);
  const auto other = MakeScenario("constant-velocity", {});
  const std::vector<Trajectory> wrong = Training(*other, 1, 5, "uniform", 1);
  EXPECT_THROW(FitGain(scenario->model(), wrong), std::invalid_argument);
  const std::vector<Trajectory> good = Training(*scenario, 1, 5, "uniform", 1);
  GainFitOptions options;
  options.eta = 1.5;
  EXPECT_THROW(FitGain(scenario->model(), good, options), std::invalid_argument);
}

}  // namespace
}  // namespace bb
