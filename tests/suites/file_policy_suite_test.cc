// A trained policy in a closed-loop suite: `policies: [{type: file, params: {path: ...}}]` runs
// through validation and the runner and scores what the trainer's own evaluation scores on the
// same episodes; behind an estimator with another feature map it is refused with one line.
#include <gtest/gtest.h>

#include <string>

#include "bb/core/error.h"
#include "bb/policies/policy_file.h"
#include "bb/suites/ppo_trainer.h"
#include "bb/suites/runner.h"
#include "bb/suites/suite_file.h"
#include "bb/suites/validate.h"
#include "support/temp_dir.h"

namespace bb {
namespace {

class FilePolicySuiteTest : public ::testing::Test {
 protected:
  // One rollout of a tiny network behind sm-ellipsoid (set features) on mountain-hike.
  FilePolicySuiteTest() : dir_("bb-file-policy-suite"), trainer_(TrainingSetup()) {
    trainer_.Iterate();
    path_ = dir_.Write("hike.json", PolicyFileText(trainer_.Snapshot()));
  }

  static PpoTrainingSetup TrainingSetup() {
    PpoTrainingSetup s;
    s.task.name = s.task.type = "mountain-hike";
    s.task.noise = "uniform";
    s.task.where = "--task";
    s.estimator.name = s.estimator.type = "sm-ellipsoid";
    s.estimator.where = "--estimator";
    s.ppo = {{"num_steps", "64"},
             {"num_minibatches", "2"},
             {"update_epochs", "1"},
             {"hidden_units", "8"}};
    s.seed = 11;
    s.steps = 64;
    return s;
  }

  std::string SuiteText(const std::string& estimator) const {
    return "name: learned\nseed: 5\ntrials: 4\ntasks:\n  - {type: mountain-hike, noise: uniform}\n"
           "estimators:\n  - type: " +
           estimator + "\npolicies:\n  - {type: file, params: {path: '" + path_ + "'}}\n";
  }

  testing::TempDir dir_;
  PpoTrainer trainer_;
  std::string path_;
};

TEST_F(FilePolicySuiteTest, RunsInASuiteAsTheTrainerEvaluatesIt) {
  const Suite suite = ParseSuite(SuiteText("sm-ellipsoid"), "learned.yaml");
  ValidateSuite(suite);
  const SuiteRun one = RunSuite(suite, {.threads = 1});
  const SuiteRun two = RunSuite(suite, {.threads = 2});
  ASSERT_EQ(one.closed_loop_cells.size(), 1u);
  const ClosedLoopCellResult& cell = one.closed_loop_cells[0];
  EXPECT_EQ(cell.error, "");
  EXPECT_EQ(cell.summary.episodes, 4);
  EXPECT_EQ(cell.summary.containment.misses, 0);  // sm-ellipsoid is guaranteed
  EXPECT_EQ(two.closed_loop_cells[0].summary.return_mean, cell.summary.return_mean);
  // The same policy, task, estimator, seed and episodes as the trainer's deterministic
  // evaluation: the same returns (the suite merges the mean episode by episode, the trainer sums
  // and divides, so they agree to rounding).
  const auto [ret, cost] = trainer_.Evaluate(5, 4);
  EXPECT_NEAR(cell.summary.return_mean, ret, 1e-9 * std::abs(ret));
  EXPECT_NEAR(cell.summary.cost_mean, cost, 1e-12);
}

TEST_F(FilePolicySuiteTest, AnotherFeatureMapIsRefusedWithOneLine) {
  const Suite suite = ParseSuite(SuiteText("kf"), "learned.yaml");
  try {
    ValidateSuite(suite);
    ADD_FAILURE() << "a set-feature policy behind kf was accepted";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    // The policy's own message: it names the policy file (the suite entry holds its path).
    EXPECT_EQ(message.rfind(
                  "policy " + path_ +
                      ": trained on set features of length 4 (task mountain-hike behind estimator "
                      "sm-ellipsoid), this run gives gaussian features of length 4",
                  0),
              0u)
        << message;
  }
}

TEST_F(FilePolicySuiteTest, AMissingPolicyFileIsNamed) {
  std::string text = SuiteText("sm-ellipsoid");
  text.replace(text.find(path_), path_.size(), dir_.Path("missing.json"));
  const Suite suite = ParseSuite(text, "learned.yaml");
  try {
    ValidateSuite(suite);
    ADD_FAILURE() << "a missing policy file was accepted";
  } catch (const InputError& e) {
    const std::string message = e.what();
    // learned.yaml:LINE:COL: policies[0]: <path>: no such file
    EXPECT_EQ(message.rfind("learned.yaml:", 0), 0u) << message;
    EXPECT_NE(message.find(": policies[0]: " + dir_.Path("missing.json") + ": no such file"),
              std::string::npos)
        << message;
  }
}

}  // namespace
}  // namespace bb
