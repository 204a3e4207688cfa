// The estimator interface of the sparse (high-dimensional) track. The dense Estimator
// (estimators/estimator.h) publishes an Ellipsoid with an n x n shape, 800 MB at n = 10 000; a
// SparseEstimator publishes no set, only the two queries a benchmark needs: whether a point is in
// its set (NormalisedDistance) and how large the set is (Size).
//
// A step at time t is Update(y_t) (or UpdateMissing()) followed by Predict(u_t), as in the dense
// track. Public methods check their arguments once and forward to the private virtuals. Expected
// outcomes (inconsistent data) are a StepStatus, never an exception.
#pragma once

#include <string>

#include "bb/core/belief.h"
#include "bb/core/box.h"
#include "bb/core/linalg.h"
#include "bb/core/step_status.h"

namespace bb {

class SparseEstimator {
 public:
  SparseEstimator(int state_dim, int input_dim, int obs_dim, Guarantee guarantee, double level)
      : n_(state_dim), m_(input_dim), p_(obs_dim), guarantee_(guarantee), level_(level) {}
  virtual ~SparseEstimator() = default;
  SparseEstimator(const SparseEstimator&) = delete;
  SparseEstimator& operator=(const SparseEstimator&) = delete;

  // Starts a new trial from a box known to contain x_0 (std::invalid_argument on a dimension
  // mismatch).
  void Reset(const Box& initial_box);
  // Propagates the belief with the known input u (m entries).
  StepStatus Predict(const VecRef& u);
  // Conditions the belief on y (p finite entries).
  StepStatus Update(const VecRef& y);
  // No observation at this step.
  StepStatus UpdateMissing();

  // <= 1 when x is in the belief's set: max_i |x_i - c_i| / h_i for a box, sqrt of the quadratic
  // form over the set's shape for an ellipsoid. About the belief after the most recent call.
  double NormalisedDistance(const VecRef& x) const;
  // A size figure of the set: the trace of its shape for an ellipsoid, the trace (sum_i h_i)^2
  // of the minimum-trace ellipsoid around it for a box (the dense track's set size, so the two
  // tracks' figures compare).
  virtual double Size() const = 0;
  // The set's centre (n entries).
  virtual const Vec& Center() const = 0;

  Guarantee guarantee() const { return guarantee_; }
  double level() const { return level_; }
  StepStatus status() const { return status_; }
  int state_dim() const { return n_; }
  int input_dim() const { return m_; }
  int obs_dim() const { return p_; }
  // True when Predict/Update/UpdateMissing never allocate after Reset (checked by a test).
  virtual bool allocation_free() const { return true; }

 private:
  virtual void DoReset(const Box& initial_box) = 0;
  virtual StepStatus DoPredict(const VecRef& u) = 0;
  virtual StepStatus DoUpdate(const VecRef& y) = 0;
  virtual StepStatus DoUpdateMissing() = 0;
  virtual double DoNormalisedDistance(const VecRef& x) const = 0;

  int n_;
  int m_;
  int p_;
  Guarantee guarantee_;
  double level_;
  StepStatus status_ = StepStatus::kOk;
};

}  // namespace bb
