// What an estimator believes about x_t: a set, and what kind of guarantee it carries.
#pragma once

#include <string_view>

#include "bb/core/ellipsoid.h"
#include "bb/core/linalg.h"

namespace bb {

enum class Guarantee {
  kGuaranteed,  // the set contains the true state whenever the noise respects its bounds
  kConfidence,  // a confidence set at level `level` under the estimator's own noise model
};

std::string_view ToString(Guarantee guarantee);

// What an estimator's belief is, beyond its set: the feature map a policy reads follows from it.
enum class BeliefForm {
  kSet,       // a set only (the set-membership estimators)
  kGaussian,  // a Gaussian: mean and covariance (kf, ekf, ukf)
  kParticle,  // weighted particles, summarised by their moments (pf)
};

std::string_view ToString(BeliefForm form);

struct Belief {
  Ellipsoid set;
  Guarantee guarantee = Guarantee::kGuaranteed;
  double level = 1.0;  // coverage level; 1 for guaranteed sets

  // The moments of the estimator's distribution over x_t, for estimators that have one (belief
  // features read them): kf, ekf and ukf publish their mean and covariance Sigma (before the
  // chi-square scaling of `set`), pf the weighted mean and covariance of its particles. False,
  // and mean and covariance empty, for set-membership estimators. Sized once at construction, so
  // publishing them allocates nothing.
  bool has_moments = false;
  Vec mean;        // n entries when has_moments
  Mat covariance;  // n x n when has_moments
};

}  // namespace bb
