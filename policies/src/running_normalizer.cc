#include "bb/policies/running_normalizer.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace bb {
namespace {

constexpr double kVarianceFloor = 1e-8;  // Gymnasium's epsilon

}  // namespace

RunningNormalizer::RunningNormalizer(int dim, double clip)
    : RunningNormalizer(Vec::Zero(dim), Vec::Ones(dim), 1e-4, clip) {}

RunningNormalizer::RunningNormalizer(Vec mean, Vec var, double count, double clip)
    : mean_(std::move(mean)), var_(std::move(var)), count_(count), clip_(clip) {
  if (mean_.size() < 1 || var_.size() != mean_.size()) {
    throw std::invalid_argument(
        fmt::format("RunningNormalizer: {} means and {} variances", mean_.size(), var_.size()));
  }
  if (!AllFinite(mean_) || !AllFinite(var_) || (var_.array() < 0).any()) {
    throw std::invalid_argument("RunningNormalizer: a mean or variance is not finite or negative");
  }
  if (!(count_ > 0) || !std::isfinite(count_) || !(clip_ > 0)) {
    throw std::invalid_argument(
        fmt::format("RunningNormalizer: count {} and clip {} must be > 0", count_, clip_));
  }
}

void RunningNormalizer::Update(const MatRef& batch) {
  if (batch.rows() != dim() || batch.cols() < 1) {
    throw std::invalid_argument(
        fmt::format("RunningNormalizer::Update: batch {} x {} for {} "
                    "entries",
                    batch.rows(), batch.cols(), dim()));
  }
  const double n = static_cast<double>(batch.cols());
  const double total = count_ + n;
  for (int i = 0; i < dim(); ++i) {
    const auto row = batch.row(i);
    const double batch_mean = row.mean();
    const double batch_var = (row.array() - batch_mean).square().sum() / n;
    const double delta = batch_mean - mean_(i);
    mean_(i) += delta * n / total;
    var_(i) = (var_(i) * count_ + batch_var * n + delta * delta * count_ * n / total) / total;
  }
  count_ = total;
}

void RunningNormalizer::Normalize(const VecRef& x, Eigen::Ref<Vec> out) const {
  for (int i = 0; i < dim(); ++i) {
    const double z = (x(i) - mean_(i)) / std::sqrt(var_(i) + kVarianceFloor);
    out(i) = std::clamp(z, -clip_, clip_);
  }
}

}  // namespace bb
