// The trial loop: call order, status merging, records against the truth, the observer.
#include "bb/suites/trial.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

namespace bb {
namespace {

// A 1-D estimator that logs its calls. Its belief is the interval [c - 1, c + 1] with c the last
// observation (or the reset centre); Predict with u = -1 reports kDegenerate, an observation
// above 100 kInconsistent.
class LoggingEstimator final : public Estimator {
 public:
  LoggingEstimator() : Estimator(1, 1, 1) {}
  std::string log;

 private:
  void DoReset(const Ellipsoid& initial_set) override {
    log += "R";
    belief_.set = Ellipsoid(initial_set.center(), Mat::Identity(1, 1));
  }
  StepStatus DoPredict(const VecRef& u) override {
    log += 'P';
    log += std::to_string(static_cast<int>(u(0)));  // not "P" + ...: GCC 12 -Wrestrict
    return u(0) == -1 ? StepStatus::kDegenerate : StepStatus::kOk;
  }
  StepStatus DoUpdate(const VecRef& y) override {
    log += 'U';
    log += std::to_string(static_cast<int>(y(0)));
    if (y(0) > 100) return StepStatus::kInconsistent;
    belief_.set.mutable_center()(0) = y(0);
    return StepStatus::kOk;
  }
  StepStatus DoUpdateMissing() override {
    log += "M";
    return StepStatus::kOk;
  }
};

Trajectory MakeTrajectory(bool truth) {
  Trajectory tr;
  tr.inputs = Mat(1, 4);
  tr.inputs << 5, -1, 7, 8;
  tr.observations = Mat(1, 4);
  tr.observations << 1, std::nan(""), 3, 200;
  tr.observed = {1, 0, 1, 1};
  tr.times = {0, 1, 2, 3};
  if (truth) {
    tr.states = Mat(1, 4);
    tr.states << 1.5, 1.0, 5.0, 3.0;
  }
  return tr;
}

TEST(RunTrial, UpdateRecordPredictInOrder) {
  LoggingEstimator est;
  const Trajectory tr = MakeTrajectory(true);
  int observed_calls = 0;
  const auto records = RunTrial(est, tr, Ellipsoid(Vec::Zero(1), Mat::Identity(1, 1)),
                                [&](const StepRecord& r, const Estimator& e) {
                                  // The observer sees the belief after the update at t, before the
                                  // predict.
                                  EXPECT_EQ(r.t, observed_calls);
                                  EXPECT_EQ(r.trace, e.belief().set.Trace());
                                  ++observed_calls;
                                });
  // No predict after the last step.
  EXPECT_EQ(est.log, "RU1P5MP-1U3P7U200");
  EXPECT_EQ(observed_calls, 4);
  ASSERT_EQ(records.size(), 4u);
  for (int t = 0; t < 4; ++t) {
    EXPECT_EQ(records[t].t, t);
    EXPECT_GE(records[t].nanoseconds, 0);
  }
  EXPECT_EQ(records[0].status, StepStatus::kOk);
  EXPECT_EQ(records[1].status, StepStatus::kOk);
  EXPECT_EQ(records[2].status, StepStatus::kDegenerate);  // the predict into t = 2 (u_1 = -1)
  EXPECT_EQ(records[3].status, StepStatus::kInconsistent);

  // Against the truth: centre 1 vs 1.5, centre 1 (missing y) vs 1.0, 3 vs 5 (a miss), 3 vs 3.
  EXPECT_NEAR(records[0].distance, 0.25, 1e-12);
  EXPECT_TRUE(records[0].contained);
  EXPECT_NEAR(records[0].squared_error, 0.25, 1e-12);
  EXPECT_NEAR(records[1].distance, 0.0, 1e-12);
  EXPECT_NEAR(records[2].distance, 4.0, 1e-12);
  EXPECT_FALSE(records[2].contained);
  EXPECT_TRUE(records[3].contained);
}

TEST(RunTrial, WithoutTruth) {
  LoggingEstimator est;
  const auto records =
      RunTrial(est, MakeTrajectory(false), Ellipsoid(Vec::Zero(1), Mat::Identity(1, 1)));
  ASSERT_EQ(records.size(), 4u);
  for (const StepRecord& r : records) {
    EXPECT_TRUE(std::isnan(r.distance));
    EXPECT_TRUE(r.contained);
  }
}

TEST(RunTrial, RejectsMismatchedTrajectories) {
  LoggingEstimator est;
  Trajectory tr = MakeTrajectory(true);
  tr.inputs = Mat::Zero(2, 4);
  const Ellipsoid x0(Vec::Zero(1), Mat::Identity(1, 1));
  EXPECT_THROW(RunTrial(est, tr, x0), std::invalid_argument);
  tr = MakeTrajectory(true);
  tr.states = Mat::Zero(1, 3);
  EXPECT_THROW(RunTrial(est, tr, x0), std::invalid_argument);
}

}  // namespace
}  // namespace bb
