// What the conformance checks share: the contract model, the runs every estimator is driven
// through, the per-step audit of a belief, and the time box of the trial loops.
#pragma once

#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "bb/conformance/estimator_conformance.h"
#include "bb/core/system_model.h"
#include "bb/core/trajectory.h"
#include "bb/estimators/registry.h"
#include "bb/estimators/step_loop.h"

namespace bb::conformance::internal {

// A stable 3-state model with 1 input and 2 outputs (distinct dimensions, so a swapped size is
// caught) and box or ellipsoidal bounds.
SystemModel ContractModel(bool box_noise);

// A model, and the data an estimator is fed from its initial set.
struct RunCase {
  std::string label;
  SystemModel model;
  Trajectory trajectory;  // no truth for the contract models
};

// A contract model (box or ellipsoidal bounds) with options.steps observations drawn uniformly in
// [-1, 1]^2 whatever the state (so some contradict the bounds: the estimator's inconsistent path is
// exercised), every 7th one missing, and u = 0.1.
RunCase ContractRun(bool box_noise, const ConformanceOptions& options);

// The two contract runs; then every scenario case the estimator accepts (nonlinear ones only when
// info.accepts_nonlinear), simulated with `uniform` noise and options.missing_probability.
std::vector<RunCase> RunCases(const EstimatorInfo& info, const ConformanceOptions& options);

using Phase = StepPhase;

// An exception that escaped the estimator: it breaks the contract (expected outcomes are
// statuses). `phase` and `t` name the call that threw.
struct StepException {
  std::string message;
  Phase phase = Phase::kUpdate;
  int t = 0;
};

// StepThrough (the runner's loop) for the checks: an exception escaping the estimator ends the run
// and is returned; one thrown by `visit` itself propagates (it is the check's own failure).
template <typename Visit>
std::optional<StepException> StepThroughCatching(Estimator& estimator, const Trajectory& trajectory,
                                                 Visit&& visit) {
  Phase next_phase = Phase::kUpdate;  // the call StepThrough makes next
  int next_t = 0;
  bool in_visit = false;
  try {
    StepThrough(estimator, trajectory, [&](Phase phase, int t, StepStatus status) {
      in_visit = true;
      const bool go_on = visit(phase, t, status);
      in_visit = false;
      next_phase = phase == Phase::kUpdate ? Phase::kPredict : Phase::kUpdate;
      next_t = phase == Phase::kUpdate ? t : t + 1;
      return go_on;
    });
  } catch (const std::exception& e) {
    if (in_visit) throw;
    return StepException{e.what(), next_phase, next_t};
  } catch (...) {
    if (in_visit) throw;
    return StepException{"an exception not derived from std::exception", next_phase, next_t};
  }
  return std::nullopt;
}

// Checks the belief after Reset and after every step: a valid status equal to status(), the
// model's dimension, finite centre and shape, a symmetric PSD shape, the declared guarantee with a
// level that is 1 for kGuaranteed, in [0, 1] for kConfidence and constant over the run. Counts the
// violations of each kind and keeps the first message; Expect() turns them into test failures.
class StepAudit {
 public:
  StepAudit(const EstimatorInfo& info, int state_dim);
  // After Reset (fixes the level the run must keep).
  void CheckReset(const Estimator& estimator, std::string_view where);
  void Check(const Estimator& estimator, StepStatus returned, Phase phase, int t,
             std::string_view where);
  void NoteException(const StepException& exception, std::string_view where);
  // One EXPECT per kind of violation.
  void Expect() const;
  std::int64_t steps() const { return steps_; }

 private:
  // at() names the step; called only when a violation is recorded.
  template <typename At>
  void CheckBelief(const Estimator& estimator, const At& at);

  struct Violations {
    std::int64_t count = 0;
    std::string first;
    void Add(const std::string& message);
  };
  const EstimatorInfo& info_;
  int n_;
  double level_ = 1;
  std::int64_t steps_ = 0;
  Violations status_;
  Violations size_;
  Violations finite_;
  Violations psd_;
  Violations label_;
  Violations exception_;
};

// One run's beliefs and statuses, after Reset and after every step.
struct RunHistory {
  std::vector<Vec> centers;
  std::vector<Mat> shapes;
  std::vector<StepStatus> statuses;
  bool completed = true;  // false when a call threw (reported to the audit)
};

// SetSeed(seed), Reset(initial set), then for every t: update at t, predict (except after the
// last step). Every belief goes through `audit` when given.
RunHistory Run(Estimator& estimator, const RunCase& run, std::uint64_t seed, StepAudit* audit);

// True when a and b have the same size and the same bits.
bool BitIdentical(const Mat& a, const Mat& b);
bool BitIdentical(const Vec& a, const Vec& b);

// "sm-ellipsoid" -> "sm_ellipsoid": every character outside [A-Za-z0-9] becomes '_' (gtest names).
std::string Sanitize(std::string_view text);

// A stream id for a text, so every stream of the suite is named.
std::uint64_t Id(std::string_view text);

// Stops a trial loop once `seconds` are spent (never before min_trials; never with seconds = 0).
class TimeBox {
 public:
  TimeBox(double seconds, int min_trials);
  bool MayStart(int trials_done) const;
  double elapsed() const;

 private:
  std::chrono::steady_clock::time_point start_;
  double seconds_;
  int min_trials_;
};

// Records `value` (any streamable) as a test property; shown in the XML report.
void Record(const std::string& key, double value);
void Record(const std::string& key, const std::string& value);

}  // namespace bb::conformance::internal
