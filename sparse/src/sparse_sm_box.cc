#include "bb/sparse/sparse_sm_box.h"

#include <limits>
#include <memory>

#include "bb/core/interval_box.h"

namespace bb {

SparseSmBox::SparseSmBox(const SparseLinearModel& model)
    : SparseEstimator(model.state_dim(), model.input_dim(), model.obs_dim(), Guarantee::kGuaranteed,
                      1.0),
      a_(model.A),
      b_(model.B),
      c_rows_(model.C),
      q_(model.process_half_widths),
      r_(model.observation_half_widths),
      centre_(model.state_dim()),
      half_(model.state_dim()),
      next_centre_(model.state_dim()),
      next_half_(model.state_dim()) {
  a_.makeCompressed();
  b_.makeCompressed();
  c_rows_.makeCompressed();
  Reset(model.initial_box);
}

void SparseSmBox::DoReset(const Box& initial_box) {
  // Centre and radius rounded so that c +- h contains [lower, upper]: the halving is exact, and
  // one ulp up covers the rounding of each difference.
  for (Eigen::Index i = 0; i < centre_.size(); ++i) {
    const double lo = initial_box.lower()(i);
    const double hi = initial_box.upper()(i);
    const double mid = 0.5 * lo + 0.5 * hi;
    constexpr double kInf = std::numeric_limits<double>::infinity();
    centre_(i) = mid;
    half_(i) = std::max(std::nextafter(hi - mid, kInf), std::nextafter(mid - lo, kInf));
  }
}

StepStatus SparseSmBox::DoPredict(const VecRef& u) {
  IntervalPredict(a_, b_, centre_, half_, u, q_, next_centre_, next_half_);
  centre_.swap(next_centre_);
  half_.swap(next_half_);
  return StepStatus::kOk;
}

StepStatus SparseSmBox::DoUpdate(const VecRef& y) {
  next_centre_ = centre_;
  next_half_ = half_;
  if (!IntervalIntersectStrips(c_rows_, y, r_, next_centre_, next_half_)) {
    return StepStatus::kInconsistent;  // the predicted box stays
  }
  centre_.swap(next_centre_);
  half_.swap(next_half_);
  return StepStatus::kOk;
}

double SparseSmBox::DoNormalisedDistance(const VecRef& x) const {
  return BoxNormalisedDistance(centre_, half_, x);
}

double SparseSmBox::Size() const {
  const double sum = half_.sum();
  return sum * sum;
}

void RegisterSparseSmBox(SparseRegistry& registry) {
  SparseEstimatorInfo info;
  info.name = "sm-box";
  info.description =
      "guaranteed interval (box) estimator: |A| h + q prediction, exact strip intersection on "
      "measured axes, interval propagation on general rows; O(nnz) a step";
  info.guarantee = Guarantee::kGuaranteed;
  info.factory = [](const SparseLinearModel& model, const ParamValues& /*params*/) {
    return std::unique_ptr<SparseEstimator>(std::make_unique<SparseSmBox>(model));
  };
  registry.Add(std::move(info));
}

}  // namespace bb
