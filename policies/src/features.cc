#include "bb/policies/features.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "bb/core/error.h"
#include "bb/core/quote.h"

namespace bb {
namespace {

// out = [centre, sqrt(max(diag(shape), 0))]: a round-off negative diagonal entry of a PSD
// matrix is a zero variance, not a NaN feature.
void WriteCentreAndSpread(const Vec& centre, const Mat& shape, Eigen::Ref<Vec> out) {
  const Eigen::Index n = centre.size();
  out.head(n) = centre;
  for (Eigen::Index i = 0; i < n; ++i) out(n + i) = std::sqrt(std::max(shape(i, i), 0.0));
}

}  // namespace

std::string_view ToString(FeatureKind kind) {
  switch (kind) {
    case FeatureKind::kSet:
      return "set";
    case FeatureKind::kGaussian:
      return "gaussian";
    case FeatureKind::kParticle:
      return "particle";
    case FeatureKind::kObservation:
      return "observation";
  }
  return "unknown";
}

std::vector<std::string> FeatureKindNames() {
  return {"set", "gaussian", "particle", "observation"};
}

FeatureKind FeatureKindFromString(std::string_view name) {
  for (FeatureKind kind : {FeatureKind::kSet, FeatureKind::kGaussian, FeatureKind::kParticle,
                           FeatureKind::kObservation}) {
    if (ToString(kind) == name) return kind;
  }
  throw InputError("features", fmt::format("unknown feature map {} (valid: {})", QuoteExcerpt(name),
                                           fmt::join(FeatureKindNames(), ", ")));
}

FeatureKind FeaturesFor(BeliefForm form) {
  switch (form) {
    case BeliefForm::kSet:
      return FeatureKind::kSet;
    case BeliefForm::kGaussian:
      return FeatureKind::kGaussian;
    case BeliefForm::kParticle:
      return FeatureKind::kParticle;
  }
  throw std::invalid_argument("FeaturesFor: unknown belief form");
}

FeatureMap::FeatureMap(FeatureKind kind, int state_dim, int obs_dim)
    : kind_(kind), n_(state_dim), p_(obs_dim) {
  if (state_dim < 1 || obs_dim < 0) {
    throw std::invalid_argument(
        fmt::format("FeatureMap: bad dimensions n = {}, p = {}", state_dim, obs_dim));
  }
}

int FeatureMap::Dim(FeatureKind kind, int state_dim, int obs_dim) {
  return kind == FeatureKind::kObservation ? obs_dim : 2 * state_dim;
}

void FeatureMap::CheckSource(bool has_estimator, bool has_moments) const {
  const std::string where = fmt::format("features {}", ToString(kind_));
  if (!reads_belief()) return;
  if (!has_estimator) {
    throw InputError(where, "reads a belief, but no estimator runs (use the observation features)");
  }
  if ((kind_ == FeatureKind::kGaussian || kind_ == FeatureKind::kParticle) && !has_moments) {
    throw InputError(where,
                     "reads a mean and a covariance; this estimator's belief is a set only (use "
                     "the set features)");
  }
}

void FeatureMap::Write(const Belief* belief, const Vec* observation, Eigen::Ref<Vec> out) const {
  if (out.size() != dim()) {
    throw std::invalid_argument(
        fmt::format("FeatureMap::Write: {} entries for a {}-dimensional map", out.size(), dim()));
  }
  if (kind_ == FeatureKind::kObservation) {
    if (observation == nullptr) {
      out.setZero();
      return;
    }
    if (observation->size() != p_) {
      throw std::invalid_argument("FeatureMap::Write: the observation has the wrong size");
    }
    out = *observation;
    return;
  }
  if (belief == nullptr || belief->set.dim() != n_) {
    throw std::invalid_argument("FeatureMap::Write: no belief of the state dimension");
  }
  if (kind_ == FeatureKind::kSet) {
    WriteCentreAndSpread(belief->set.center(), belief->set.shape(), out);
    return;
  }
  if (!belief->has_moments || belief->mean.size() != n_) {
    throw std::invalid_argument("FeatureMap::Write: the belief carries no moments");
  }
  // gaussian and particle read the same two moments; they differ in what produced them (a
  // Gaussian filter's Sigma, the particles' weighted covariance), which the run's estimator fixes.
  WriteCentreAndSpread(belief->mean, belief->covariance, out);
}

}  // namespace bb
