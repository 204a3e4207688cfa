// The per-particle work of the bootstrap particle filter (pf.h): process-noise sampling inside
// its bound and the observation likelihood, bounded or Gaussian. See docs/estimators/pf.md.
#pragma once

#include <string_view>

#include "bb/core/linalg.h"
#include "bb/core/random.h"
#include "bb/core/system_model.h"

namespace bb {

enum class PfLikelihood {
  kBounded,   // uniform on the observation bound, with a floor outside it
  kGaussian,  // N(0, Rc), Rc the covariance of the uniform distribution on the bound
};

std::string_view ToString(PfLikelihood likelihood);

// The default `floor` of the bounded likelihood: a particle whose predicted observation misses
// the bound by a gauge g > 1 gets the relative likelihood floor * exp(-(g^2 - 1) / 2) instead of
// 0. With 1e-6, one consistent particle outweighs 10^4 inconsistent ones by a factor 100 or more
// (so the floor barely biases a consistent step), and when no particle is consistent the nearest
// ones (smallest gauge) dominate, so the filter moves towards the data instead of dying.
inline constexpr double kPfDefaultFloor = 1e-6;

// The per-particle work of the filter: the noise sampler for w and the observation likelihood,
// bound to a model. Allocation-free after construction (it owns its small workspaces, so one
// kernel serves one thread).
class ParticleKernel {
 public:
  // Throws std::invalid_argument for floor outside [0, 1).
  ParticleKernel(const SystemModel& model, PfLikelihood likelihood, double floor = kPfDefaultFloor);

  const SystemModel& model() const { return model_; }
  PfLikelihood likelihood() const { return likelihood_; }

  // out = f(x, u) + w with w uniform in the process-noise bound: independent U(-q_i, q_i) for a
  // box, uniform in E(0, Q) (a uniform point of the unit ball mapped by a factor of Q, in its
  // range when Q is singular) for an ellipsoid.
  void Propagate(const VecRef& x, const VecRef& u, Rng& rng, Eigen::Ref<Vec> out);

  // log p(y | x) up to an additive constant, with v = y - h(x):
  //  bounded:  0 when the gauge g(v) of the observation bound is <= 1 + kContainmentTol (v inside
  //            the bound; exactly 0, so callers can test consistency by `== 0`), else
  //            log(floor) - (g^2 - 1) / 2 (-infinity for floor = 0).
  //  gaussian: -v^T Rc^-1 v / 2 with Rc the moment-matched covariance.
  // A degenerate bound direction (a zero half-width or a singular R) is given a semi-axis of
  // sqrt(kRankTol) times the largest one instead of zero, so the gauge stays finite; a bound that
  // is exactly {0} gives 0 for v = 0 and -infinity otherwise.
  double LogLikelihood(const VecRef& x, const VecRef& y);

 private:
  SystemModel model_;
  PfLikelihood likelihood_;
  double log_floor_;
  // Process noise: box half-widths, or a factor F (n x k) of the ellipsoid with F F^T = Q.
  bool process_box_;
  Vec process_half_widths_;
  Mat process_factor_;
  Vec ball_;  // k
  // Observation: per-coordinate inverse scales (box) or a whitening matrix (ellipsoid) such that
  // the gauge (bounded) or the Mahalanobis norm (gaussian) of v is |scale v|.
  bool obs_box_;
  bool obs_exact_;  // the bound is {0}
  Vec obs_inverse_scale_;
  Mat obs_whitening_;
  double gaussian_factor_;  // 1 (bounded) or the moment-matching factor (gaussian) on |scale v|^2
  Vec predicted_;           // h(x), p
  Vec innovation_;          // p
  Vec whitened_;            // p
};

// One particle's propagate-and-weigh, the unit against which the filter's per-step cost is
// measured (the benchmark target: pf with N particles within 10x of N of these): x_out = f(x, u)
// + w, then LogLikelihood(x_out, y). The filter's Predict calls kernel.Propagate and its Update
// calls kernel.LogLikelihood once per particle, exactly as here; everything else it does per step
// (weight normalisation, resampling, the belief) is the overhead the ratio measures.
double PropagateAndWeigh(ParticleKernel& kernel, const VecRef& x, const VecRef& u, const VecRef& y,
                         Rng& rng, Eigen::Ref<Vec> x_out);

}  // namespace bb
