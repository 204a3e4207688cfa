// Running mean and variance of a vector stream (Gymnasium's RunningMeanStd: batches merged with
// Chan et al.'s parallel update, a prior count of 1e-4), and the normalisation PPO applies with
// them to its inputs, (x - mean) / sqrt(var + 1e-8) clipped to [-clip, clip]. A learned policy
// stores the statistics and applies them frozen.
#pragma once

#include "bb/core/linalg.h"

namespace bb {

class RunningNormalizer {
 public:
  RunningNormalizer() = default;
  // dim >= 1 entries, mean 0, variance 1, count 1e-4.
  RunningNormalizer(int dim, double clip);
  // From stored statistics (a policy file); std::invalid_argument on mismatched sizes, a
  // negative variance, a count <= 0 or a clip <= 0.
  RunningNormalizer(Vec mean, Vec var, double count, double clip);

  int dim() const { return static_cast<int>(mean_.size()); }
  const Vec& mean() const { return mean_; }
  const Vec& var() const { return var_; }
  double count() const { return count_; }
  double clip() const { return clip_; }

  // Merges the columns of `batch` (dim x b, b >= 1). Allocation-free.
  void Update(const MatRef& batch);
  // out = clip((x - mean) / sqrt(var + 1e-8)); x and out may alias. Allocation-free.
  void Normalize(const VecRef& x, Eigen::Ref<Vec> out) const;

 private:
  Vec mean_, var_;
  double count_ = 1e-4;
  double clip_ = 10;
};

}  // namespace bb
