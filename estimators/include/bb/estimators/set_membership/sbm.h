// sbm: the SBRL paper's gain-and-eta parameterised set-membership update (Wei et al. 2023, eq. 5
// and 11), in the corrected form of derivations.md §3 (see docs/estimators/sbm.md).
//
// With the linear measurement y = H x + v, x in E(c, P), v in E(0, R) and ANY gain K (n x p):
//   c+ = c + K (y - H c),  x - c+ = (I - K H)(x - c) - K v,
// so by the two-term Minkowski bound (derivations.md §1, SBRL Lemma A.2) for every eta in (0, 1)
//   x in E(c+, P+),  P+ = (1 - eta)^-1 (I - K H) P (I - K H)^T + eta^-1 K R K^T.        (*)
// Soundness needs nothing of K or eta: that is why a learned gain keeps the guarantee.
#pragma once

#include "bb/core/linalg.h"
#include "bb/estimators/registry.h"

namespace bb {

// Adds "sbm" with its parameters (gain, eta, gain_matrix, gain_file) to the registry.
void RegisterSbm(Registry& registry);

// The eta value that selects the per-step minimum-trace eta (the `eta` parameter's default).
inline constexpr double kSbmOptimalEta = 0.0;
// Largest accepted eta (`--param eta`, `fit-gain --eta`, gain files). The bound is sound for every
// eta in (0, 1); 1 - 1e-6 keeps the factor (1 - eta)^-1 at 1e6, beyond which the prior term can
// only overflow the set, never help it.
inline constexpr double kSbmMaxEta = 0.999999;
// Smallest fixed eta, the mirror of kSbmMaxEta: it keeps eta^-1 at 1e6 (a subnormal eta made
// eta^-1 infinite and every set degenerate).
inline constexpr double kSbmMinEta = 1e-6;
// What `--param eta`, `fit-gain --eta` and gain files accept: kSbmOptimalEta (0) or a fixed eta
// in [kSbmMinEta, kSbmMaxEta].
constexpr bool IsAcceptedSbmEta(double eta) {
  return eta == kSbmOptimalEta || (eta >= kSbmMinEta && eta <= kSbmMaxEta);
}

// The allocation-free kernel of one sbm measurement update (*), shared by the estimator and the
// gain learning. Sized at construction for n states and p observation rows.
//
// Choices per call:
//  - gain: a fixed K (any n x p matrix), or the minimum-trace gain for the eta,
//      K(eta) = P H^T (H P H^T + (1 - eta) / eta R)^-1,
//    the stationary point of the convex tr P+(K) (its derivative in K is
//    2 [K ((1 - eta)^-1 H P H^T + eta^-1 R) - (1 - eta)^-1 P H^T]). It is computed in the
//    generalised eigenbasis H P H^T u_i = mu_i R u_i (u_i^T R u_j = delta_ij; a Cholesky factor
//    L of R, then a Jacobi eigendecomposition of L^-1 H P H^T L^-T, both p x p):
//      K = sum_i (P H^T u_i) u_i^T / (mu_i + (1 - eta) / eta),
//    which stays accurate for eta near 0 or 1, where H P H^T + a R is too ill-conditioned to
//    factor. A singular R is regularised (kGainRegularize); directions that P does not see are
//    dropped (their exact contribution is 0). Only the gain depends on these choices: any K is
//    sound.
//  - eta: fixed in (0, 1), or kSbmOptimalEta for the minimum-trace eta. For a given K, (*) is the
//    two-term family of §1 and its minimum-trace member is the closed form
//      eta = sqrt(tr A2) / (sqrt(tr A1) + sqrt(tr A2)),  tr P+ = (sqrt(tr A1) + sqrt(tr A2))^2
//    with A1 = (I - K H) P (I - K H)^T, A2 = K R K^T (the limits eta -> 0 or 1 when a term
//    vanishes, which is then exact).
//  - both optimal: tr P+(K, eta) is jointly convex in (K, eta) (each term is a squared Frobenius
//    norm of an affine map of K over a linear function of eta), so phi(eta) = min_K tr P+ is
//    convex in eta. With q = eta / (1 - eta), phi(q) = (1 + q)(tr P - sum_i g_i q / (1 + q mu_i)),
//    g_i = |P H^T u_i|^2 (the sigma2 = 1 case of derivations.md §2's O(p) formula), O(p) per
//    evaluation. It is minimised by Brent's method over log q = logit(eta) in [-kLogitRange,
//    kLogitRange]; then K = K(eta*), and eta is re-optimised in closed form for that K (which can
//    only lower the trace). This solves the joint problem rather than alternating (alternation
//    converges too, as coordinate descent on a convex function, but only linearly).
//
// Numerics: P+ is computed in the product form (*) (no subtraction, so PSD by construction) for
// the K actually used, plus a Gershgorin cover of its round-off (kShapeRoundoff), so the bound is
// sound for the computed K up to the containment tolerance.
// Cost: O(n^3 + n^2 p) for the shape; the optimal gain adds O(n p^2) and the Jacobi
// eigendecomposition, ~6 sweeps of O(p^3); the optimal eta adds O(p) per Brent evaluation.
//
// SbmUpdateT<N> is the one implementation, with N the state dimension at compile time or
// Eigen::Dynamic (SbmUpdate): a fixed N makes the n x n and n x p work (P H^T, M = I - K H,
// M P M^T, K R K^T, the Gershgorin cover) fixed-size in n; p stays a run-time size on both.
template <int N>
class SbmUpdateT {
 public:
  using VecN = Eigen::Matrix<double, N, 1>;
  using MatN = Eigen::Matrix<double, N, N>;
  using MatNP = Eigen::Matrix<double, N, Eigen::Dynamic>;  // n x p: K, P H^T
  using MatPN = Eigen::Matrix<double, Eigen::Dynamic, N>;  // p x n: H

  // Regulariser of R for the optimal gain: R + 1e-12 max_i R_ii I (H P H^T's largest diagonal
  // entry instead when R = 0: exact measurements are then weighted 1e12 above the prior). It
  // makes R factorisable for exact or missing noise directions at a relative gain change of
  // ~1e-12 elsewhere; only the gain depends on it.
  static constexpr double kGainRegularize = 1e-12;
  // Search range of logit(eta) = log(eta / (1 - eta)) for the optimal eta with the optimal gain:
  // eta in [1.4e-11, 1 - 1.4e-11]; the ends stand for the limits "no update" and "measurement
  // only", which the closed-form eta that follows reaches exactly when a term vanishes.
  static constexpr double kLogitRange = 25.0;
  // Relative round-off bound behind the Gershgorin cover added to P+: each entry of a product of
  // ~n + p terms (A1 = M P M^T, A2 = K R K^T, and M = I - K H itself) is within ~(n + p) eps of
  // its exact value relative to the product of absolute values; 1e-13 ~ 450 eps covers n + p up
  // to ~200 in the worst case and adds a relative ~1e-13 n to tr P+ (see Apply for the terms).
  static constexpr double kShapeRoundoff = 1e-13;

  // Throws std::invalid_argument unless n >= 1 and p >= 1 (and n = N for a fixed N).
  SbmUpdateT(int n, int p);

  int state_dim() const { return n_; }
  int obs_dim() const { return p_; }

  // Replaces (center, shape) by (c+, P+) of (*) for the measurement y = H x + v, v in E(0, R)
  // (H p x n, y p entries, R p x p symmetric PSD, possibly singular). `fixed_gain` null: the
  // minimum-trace gain; else that K (n x p). eta in (0, 1), or kSbmOptimalEta. Returns false and
  // leaves (center, shape) untouched when the result is not finite (an overflow: e.g. a huge gain
  // or an eta near 0 or 1). Throws std::invalid_argument on a size mismatch or an eta outside
  // [0, 1). Allocation-free.
  bool Apply(Eigen::Ref<VecN> center, Eigen::Ref<MatN> shape, const Eigen::Ref<const MatPN>& h,
             const VecRef& y, const MatRef& r, const MatNP* fixed_gain, double eta);

  // The gain and eta of the last successful Apply (eta 0 or 1 when the other term vanished).
  const MatNP& gain() const { return k_; }
  double eta() const { return eta_; }

 private:
  static constexpr bool kFixed = N != Eigen::Dynamic;

  // Apply after the checks, reading the prior shape from `prior` (the fixed-size instance passes
  // a local copy: compile-time strides for the unrolled products).
  template <typename Prior>
  bool ApplyChecked(Eigen::Ref<VecN> center, const Prior& prior, Eigen::Ref<MatN> shape,
                    const Eigen::Ref<const MatPN>& h, const VecRef& y, const MatRef& r,
                    const MatNP* fixed_gain, double eta);
  // The eigen set-up of the optimal gain (needs pht_, s_, trace_p_); false when S = 0 (then
  // P H^T = 0 and K = 0 is optimal) or R cannot be factored.
  bool PrepareGain(const MatRef& r);
  // k_ = K(eta) after PrepareGain, O(n p^2).
  void GainAt(double eta);
  // logit of the eta minimising tr P+ at the optimal gain, after PrepareGain.
  double OptimalLogit() const;

  int n_;
  int p_;
  double trace_p_ = 0;
  double eta_ = 0;
  MatNP k_;    // n x p
  MatNP pht_;  // P H^T, n x p
  Mat s_;      // H P H^T, p x p
  // The optimal gain (PrepareGain), all p x p, p or p x n.
  Mat r_reg_;
  Eigen::LLT<Mat> r_llt_;
  Mat ss_;
  Mat sst_;  // L^-1 S L^-T, then its eigenvalues on the diagonal
  Mat u_;    // its eigenvectors
  Vec mu_;
  MatPN x_;         // L^-1 H P
  MatPN yt_;        // U^T L^-1 H P = Y^T
  Mat zt_;          // L^-T U = Z^T
  Mat zc_;          // diag(1 / (mu_i + a)) Z
  Vec gq_;          // g_i = |Y e_i|^2
  MatN prior_;      // the prior P (the fixed-size instance's copy, see ApplyChecked)
  MatN m_;          // I - K H
  MatN mp_;         // (I - K H) P
  MatN a1_;         // (I - K H) P (I - K H)^T
  MatNP kr_;        // K R
  MatN a2_;         // K R K^T
  Vec d_;           // innovation
  Vec hh_;          // |H| sqrt(diag P), p
  VecN sqrt_diag_;  // sqrt(diag P), n
  Vec sqrt_r_;      // sqrt(diag R), p
  VecN f_;          // Gershgorin vectors, n
  VecN g_;
  VecN delta_;  // round-off of M, times sqrt(diag P)
  VecN new_center_;
};

extern template class SbmUpdateT<Eigen::Dynamic>;
extern template class SbmUpdateT<2>;
extern template class SbmUpdateT<3>;
extern template class SbmUpdateT<4>;
extern template class SbmUpdateT<6>;

using SbmUpdate = SbmUpdateT<Eigen::Dynamic>;

}  // namespace bb
