// StepThrough, the loop every driver shares: the order of the calls, which data each one sees,
// and stopping early.
#include "bb/estimators/step_loop.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace bb {
namespace {

// `tag` followed by the integer `value` (built with += : GCC 12 warns falsely on "literal" +
// string).
std::string Tagged(const char* tag, double value) {
  std::string out = tag;
  out += std::to_string(static_cast<int>(value));
  return out;
}

// Writes each call as "U<y>", "M" or "P<u>" into a log.
class LoggingEstimator final : public Estimator {
 public:
  explicit LoggingEstimator(std::vector<std::string>* log) : Estimator(1, 1, 1), log_(log) {}

 private:
  void DoReset(const Ellipsoid& initial_set) override {
    belief_.set = initial_set;
    log_->push_back("R");
  }
  StepStatus DoPredict(const VecRef& u) override {
    log_->push_back(Tagged("P", u(0)));
    return StepStatus::kOk;
  }
  StepStatus DoUpdate(const VecRef& y) override {
    log_->push_back(Tagged("U", y(0)));
    return y(0) == 2 ? StepStatus::kInconsistent : StepStatus::kOk;
  }
  StepStatus DoUpdateMissing() override {
    log_->push_back("M");
    return StepStatus::kOk;
  }
  std::vector<std::string>* log_;
};

// Three steps: y = 0, (missing), 2; u = 10, 11, 12.
Trajectory ThreeSteps() {
  Trajectory traj;
  traj.observations = Mat(1, 3);
  traj.observations << 0, 1, 2;
  traj.inputs = Mat(1, 3);
  traj.inputs << 10, 11, 12;
  traj.observed = {1, 0, 1};
  return traj;
}

TEST(StepThrough, UpdatesThenPredictsExceptAfterTheLastStep) {
  std::vector<std::string> log;
  LoggingEstimator estimator(&log);
  estimator.Reset(Ellipsoid(Vec::Zero(1), Mat::Identity(1, 1)));
  std::vector<std::string> visits;
  StepThrough(estimator, ThreeSteps(), [&](StepPhase phase, int t, StepStatus status) {
    std::string visit = Tagged(phase == StepPhase::kUpdate ? "u" : "p", t);
    if (status != StepStatus::kOk) visit += "!";
    visits.push_back(visit);
    return true;
  });
  EXPECT_EQ(log, (std::vector<std::string>{"R", "U0", "P10", "M", "P11", "U2"}));
  EXPECT_EQ(visits, (std::vector<std::string>{"u0", "p0", "u1", "p1", "u2!"}));
}

TEST(StepThrough, StopsWhenTheVisitorSaysSo) {
  std::vector<std::string> log;
  LoggingEstimator estimator(&log);
  estimator.Reset(Ellipsoid(Vec::Zero(1), Mat::Identity(1, 1)));
  StepThrough(estimator, ThreeSteps(), [&](StepPhase phase, int t, StepStatus) {
    return !(phase == StepPhase::kPredict && t == 0);
  });
  EXPECT_EQ(log, (std::vector<std::string>{"R", "U0", "P10"}));
}

TEST(StepThrough, EmptyTrajectoryMakesNoCall) {
  std::vector<std::string> log;
  LoggingEstimator estimator(&log);
  Trajectory empty;
  empty.observations = Mat(1, 0);
  empty.inputs = Mat(1, 0);
  int visits = 0;
  StepThrough(estimator, empty, [&](StepPhase, int, StepStatus) { return ++visits > 0; });
  EXPECT_EQ(visits, 0);
  EXPECT_TRUE(log.empty());
}

}  // namespace
}  // namespace bb
