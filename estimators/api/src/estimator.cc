#include "bb/estimators/estimator.h"

#include <fmt/format.h>

#include <stdexcept>

namespace bb {
namespace {

void CheckSize(const char* what, Eigen::Index got, int expected) {
  if (got != expected) {
    throw std::invalid_argument(
        fmt::format("{}: expected {} entries, got {}", what, expected, got));
  }
}

}  // namespace

void Estimator::Reset(const Ellipsoid& initial_set) {
  CheckSize("Estimator::Reset: initial set", initial_set.dim(), n_);
  DoReset(initial_set);
  status_ = StepStatus::kOk;
}

StepStatus Estimator::Predict(const VecRef& u) {
  CheckSize("Estimator::Predict: input", u.size(), m_);
  status_ = DoPredict(u);
  return status_;
}

StepStatus Estimator::Update(const VecRef& y) {
  CheckSize("Estimator::Update: observation", y.size(), p_);
  if (!y.allFinite()) throw std::invalid_argument("Estimator::Update: observation is not finite");
  status_ = DoUpdate(y);
  return status_;
}

StepStatus Estimator::UpdateMissing() {
  status_ = DoUpdateMissing();
  return status_;
}

}  // namespace bb
