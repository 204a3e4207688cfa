#include "bb/sparse/sparse_sm_box.h"

#include <limits>
#include <memory>

#include "bb/core/interval_box.h"

namespace bb {

SparseSmBox::SparseSmBox(const SparseLinearModel& model)
    : SparseEstimator(model.state_dim(), model.input_dim(), model.obs_dim(), Guarantee::kGuaranteed,
                      1.0),
      box_(model.A, model.B, model.C, model.process_half_widths, model.observation_half_widths),
      initial_centre_(model.state_dim()),
      initial_half_(model.state_dim()) {
  Reset(model.initial_box);
}

void SparseSmBox::DoReset(const Box& initial_box) {
  // Centre and radius rounded so that c +- h contains [lower, upper]: the halving is exact, and
  // one ulp up covers the rounding of each difference.
  for (Eigen::Index i = 0; i < initial_centre_.size(); ++i) {
    const double lo = initial_box.lower()(i);
    const double hi = initial_box.upper()(i);
    const double mid = 0.5 * lo + 0.5 * hi;
    constexpr double kInf = std::numeric_limits<double>::infinity();
    initial_centre_(i) = mid;
    initial_half_(i) = std::max(std::nextafter(hi - mid, kInf), std::nextafter(mid - lo, kInf));
  }
  box_.Reset(initial_centre_, initial_half_);
}

StepStatus SparseSmBox::DoPredict(const VecRef& u) {
  box_.Predict(u);
  return StepStatus::kOk;
}

StepStatus SparseSmBox::DoUpdate(const VecRef& y) {
  // An empty intersection keeps the predicted box.
  return box_.Update(y) ? StepStatus::kOk : StepStatus::kInconsistent;
}

double SparseSmBox::DoNormalisedDistance(const VecRef& x) const {
  return BoxNormalisedDistance(box_.centre(), box_.half(), x);
}

double SparseSmBox::Size() const {
  const double sum = box_.half().sum();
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
