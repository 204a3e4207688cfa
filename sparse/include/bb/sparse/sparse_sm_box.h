// sm-box on the sparse track: the guaranteed interval estimator (docs/estimators/sm-box.md).
// Predict c+ = A c + B u, h+ = |A| h + q and the strip intersections of the update are core's
// outward-rounded interval steps (bb/core/interval_box.h): O(nnz(A) + nnz(B) + nnz(C)) a step, no
// allocation after construction.
#pragma once

#include "bb/core/interval_box.h"
#include "bb/core/sparse_linear_model.h"
#include "bb/sparse/sparse_estimator.h"
#include "bb/sparse/sparse_registry.h"

namespace bb {

class SparseSmBox final : public SparseEstimator {
 public:
  explicit SparseSmBox(const SparseLinearModel& model);

  double Size() const override;
  const Vec& Center() const override { return box_.centre(); }
  const Vec& HalfWidths() const { return box_.half(); }

 private:
  void DoReset(const Box& initial_box) override;
  StepStatus DoPredict(const VecRef& u) override;
  // An empty intersection returns kInconsistent and keeps the predicted box.
  StepStatus DoUpdate(const VecRef& y) override;
  StepStatus DoUpdateMissing() override { return StepStatus::kOk; }
  double DoNormalisedDistance(const VecRef& x) const override;

  IntervalBoxFilter box_;
  Vec initial_centre_;  // Reset's workspaces
  Vec initial_half_;
};

// Adds "sm-box".
void RegisterSparseSmBox(SparseRegistry& registry);

}  // namespace bb
