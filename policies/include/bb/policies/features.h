// Feature maps: what a policy reads of a belief or of the raw observation. One definition each,
// shared by evaluation here and by training later, so a policy sees the same vector in both.
//
//   set          [c, sqrt(diag P)]      the belief set E(c, P) (any estimator)
//   gaussian     [mean, sqrt(diag Sigma)] the Gaussian filters' moments (kf, ekf, ukf)
//   particle     [mean, std]            the particle filter's weighted moments (pf)
//   observation  y                      the raw observation, distractors included, no estimator
//
// Writing a feature vector is allocation-free; the caller owns the storage (dim() entries).
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "bb/core/belief.h"
#include "bb/core/linalg.h"

namespace bb {

enum class FeatureKind { kSet, kGaussian, kParticle, kObservation };

// "set", "gaussian", "particle", "observation".
std::string_view ToString(FeatureKind kind);
// The names above, in that order.
std::vector<std::string> FeatureKindNames();
// Throws InputError("features", ...) naming the unknown map and listing the valid ones.
FeatureKind FeatureKindFromString(std::string_view name);
// The map a policy reads behind an estimator whose belief has this form: set, gaussian, particle.
FeatureKind FeaturesFor(BeliefForm form);

class FeatureMap {
 public:
  // state_dim n >= 1, obs_dim p >= 0 (std::invalid_argument otherwise).
  FeatureMap(FeatureKind kind, int state_dim, int obs_dim);

  // The length of the feature vector: 2 n for the belief maps, p for `observation`.
  static int Dim(FeatureKind kind, int state_dim, int obs_dim);

  FeatureKind kind() const { return kind_; }
  int dim() const { return Dim(kind_, n_, p_); }
  // True for set, gaussian and particle (they read a belief; `observation` reads none).
  bool reads_belief() const { return kind_ != FeatureKind::kObservation; }

  // Whether a run can feed this map: the belief maps need an estimator, gaussian and particle an
  // estimator whose belief carries moments (Belief::has_moments). Throws InputError("features
  // <name>", ...) otherwise. For the runner's set-up, before any step.
  void CheckSource(bool has_estimator, bool has_moments) const;

  // out = the features (dim() entries). Belief maps read `belief` (state_dim, with moments for
  // gaussian and particle); `observation` reads `observation` (obs_dim entries), or writes zeros
  // when it is null (a missing observation: the raw-observation policy sees zeros). Throws
  // std::invalid_argument on a missing source or a size mismatch (CheckSource rules those out
  // for well-formed runs). Allocation-free. Negative round-off on a diagonal reads as 0.
  void Write(const Belief* belief, const Vec* observation, Eigen::Ref<Vec> out) const;

 private:
  FeatureKind kind_;
  int n_;
  int p_;
};

}  // namespace bb
