#include "bb/sparse/sparse_estimator.h"

#include <fmt/format.h>

#include <stdexcept>

namespace bb {
namespace {

void CheckSize(const char* what, Eigen::Index got, int expected) {
  if (got != expected) {
    throw std::invalid_argument(
        fmt::format("SparseEstimator::{}: {} entries, expected {}", what, got, expected));
  }
}

}  // namespace

void SparseEstimator::Reset(const Box& initial_box) {
  CheckSize("Reset", initial_box.dim(), n_);
  DoReset(initial_box);
  status_ = StepStatus::kOk;
}

StepStatus SparseEstimator::Predict(const VecRef& u) {
  CheckSize("Predict", u.size(), m_);
  status_ = DoPredict(u);
  return status_;
}

StepStatus SparseEstimator::Update(const VecRef& y) {
  CheckSize("Update", y.size(), p_);
  if (!y.allFinite()) throw std::invalid_argument("SparseEstimator::Update: y is not finite");
  status_ = DoUpdate(y);
  return status_;
}

StepStatus SparseEstimator::UpdateMissing() {
  status_ = DoUpdateMissing();
  return status_;
}

double SparseEstimator::NormalisedDistance(const VecRef& x) const {
  CheckSize("NormalisedDistance", x.size(), n_);
  return DoNormalisedDistance(x);
}

}  // namespace bb
