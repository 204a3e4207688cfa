// The one interface every belief-state estimator implements.
//
// A step at time t is Update(y_t) (or UpdateMissing()) followed by Predict(u_t); the belief after
// the update is the set for x_t given y_0..y_t. Public methods check their arguments once and
// forward to the private virtual implementation (the non-virtual interface of Ceres' solvers):
// implementations never re-check dimensions.
//
// Contract for implementations:
//  - After Reset(), the per-step calls Predict/Update/UpdateMissing perform no heap allocation
//    when allocation_free() is true (workspaces are sized in the constructor or in Reset).
//  - Expected outcomes (inconsistent data, a degenerate shape, a solver failure) are reported as
//    a StepStatus, never thrown; the belief stays usable and, for guaranteed estimators, sound.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include "bb/core/belief.h"
#include "bb/core/ellipsoid.h"
#include "bb/core/linalg.h"
#include "bb/core/step_status.h"

namespace bb {

class Estimator {
 public:
  Estimator(int state_dim, int input_dim, int obs_dim)
      : n_(state_dim), m_(input_dim), p_(obs_dim) {}
  virtual ~Estimator() = default;
  Estimator(const Estimator&) = delete;
  Estimator& operator=(const Estimator&) = delete;

  // Starts a new trial from a set known to contain x_0. Throws std::invalid_argument on a
  // dimension mismatch.
  void Reset(const Ellipsoid& initial_set);
  // Seeds the estimator's own random stream (sampling estimators such as pf; a no-op for the
  // others). The runner calls it before each trial's Reset with a seed derived from the trial's
  // stream, so runs are reproducible for any thread count. Without a call, an estimator uses the
  // seed from its parameters.
  void SetSeed(std::uint64_t seed) { DoSetSeed(seed); }
  // Propagates the belief through the dynamics with the known input u (m entries).
  StepStatus Predict(const VecRef& u);
  // Conditions the belief on an observation y (p entries, finite).
  StepStatus Update(const VecRef& y);
  // The observation at this step is missing: the belief is left as predicted.
  StepStatus UpdateMissing();

  const Belief& belief() const { return belief_; }
  // Status of the most recent Predict/Update/UpdateMissing call.
  StepStatus status() const { return status_; }
  int state_dim() const { return n_; }
  int input_dim() const { return m_; }
  int obs_dim() const { return p_; }
  // True when the per-step calls are free of heap allocation (checked by a test).
  virtual bool allocation_free() const { return true; }

 protected:
  // Implementations keep belief_ current; the base class only reads it.
  Belief belief_;

 private:
  virtual void DoReset(const Ellipsoid& initial_set) = 0;
  virtual StepStatus DoPredict(const VecRef& u) = 0;
  virtual StepStatus DoUpdate(const VecRef& y) = 0;
  virtual StepStatus DoUpdateMissing() { return StepStatus::kOk; }
  virtual void DoSetSeed(std::uint64_t /*seed*/) {}

  int n_;
  int m_;
  int p_;
  StepStatus status_ = StepStatus::kOk;
};

}  // namespace bb
