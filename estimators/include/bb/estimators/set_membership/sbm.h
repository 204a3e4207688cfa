// sbm: the SBRL paper's gain-and-eta parameterised set-membership update (Wei et al. 2023, eq. 5
// and 11), in the corrected form of SEED-NOTES item 3 (see docs/estimators/sbm.md).
//
// With the linear measurement y = H x + v, x in E(c, P), v in E(0, R) and ANY gain K (n x p):
//   c+ = c + K (y - H c),  x - c+ = (I - K H)(x - c) - K v,
// so by the two-term Minkowski bound (SEED-NOTES item 1, SBRL Lemma A.2) for every eta in (0, 1)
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

// The allocation-free kernel of one sbm measurement update (*), shared by the estimator and the
// gain learning. Sized at construction for n states and p observation rows.
//
// Choices per call:
//  - gain: a fixed K (any n x p matrix), or the minimum-trace gain for the eta,
//      K(eta) = P H^T (H P H^T + (1 - eta) / eta R)^-1,
//    the stationary point of the convex tr P+(K) (its derivative in K is
//    2 [K ((1 - eta)^-1 H P H^T + eta^-1 R) - (1 - eta)^-1 P H^T]). A singular
//    H P H^T + a R is regularised relatively (kGainRegularize): any K is sound.
//  - eta: fixed in (0, 1), or kSbmOptimalEta for the minimum-trace eta. For a given K, (*) is the
//    two-term family of item 1 and its minimum-trace member is the closed form
//      eta = sqrt(tr A2) / (sqrt(tr A1) + sqrt(tr A2)),  tr P+ = (sqrt(tr A1) + sqrt(tr A2))^2
//    with A1 = (I - K H) P (I - K H)^T, A2 = K R K^T (the limits eta -> 0 or 1 when a term
//    vanishes, which is then exact).
//  - both optimal: tr P+(K, eta) is jointly convex in (K, eta) (each term is a squared Frobenius
//    norm of an affine map of K over a linear function of eta), so phi(eta) = min_K tr P+ is
//    convex in eta. With q = eta / (1 - eta) and the generalised eigenbasis H P H^T u_i =
//    mu_i R u_i (u_i^T R u_j = delta_ij), phi(q) = (1 + q)(tr P - sum_i g_i q / (1 + q mu_i)),
//    g_i = |P H^T u_i|^2 (the sigma2 = 1 case of SEED-NOTES item 2's O(p) formula), O(p) per
//    evaluation after an O(n^2 p + p^3) set-up (a Cholesky factor of R and a Jacobi
//    eigendecomposition, both p x p). It is minimised by Brent's method over log q = logit(eta)
//    in [-kLogitRange, kLogitRange]; then K = K(eta*), and eta is re-optimised in closed form for
//    that K (which can only lower the trace). This solves the joint problem rather than
//    alternating (alternation converges too, as coordinate descent on a convex function, but
//    linearly).
//
// Numerics: P+ is computed in the product form (*) (no subtraction, so PSD by construction) for
// the K actually used, plus a Gershgorin cover of its round-off (kShapeRoundoff), so the bound is
// sound for the computed K up to the containment tolerance. Cost: O(n^3 + n^2 p + p^3) per call.
class SbmUpdate {
 public:
  // Relative regulariser of H P H^T + a R before the gain's Cholesky factorisation: 1e-12 of its
  // largest diagonal entry. Only the gain depends on it (any gain is sound); it keeps a singular
  // matrix (exact or missing directions) factorisable at a relative gain error of ~1e-12.
  static constexpr double kGainRegularize = 1e-12;
  // Search range of logit(eta) = log(eta / (1 - eta)) for the optimal eta with the optimal gain:
  // eta in [1.4e-11, 1 - 1.4e-11], beyond the ratios (1 - eta) / eta of R to H P H^T that double
  // precision resolves in H P H^T + (1 - eta) / eta R.
  static constexpr double kLogitRange = 25.0;
  // Relative size of the Gershgorin cover of the round-off of P+: each entry of A1 and A2 (two
  // products) is within 2 (n + p) eps (|I - K H| h)_i (|I - K H| h)_j, h = sqrt(diag P) (and the
  // same with |K| sqrt(diag R)); 1e-13 ~ 450 eps covers n + p up to ~200 in the worst case and
  // adds a relative ~1e-13 n to tr P+.
  static constexpr double kShapeRoundoff = 1e-13;

  SbmUpdate(int n, int p);

  int state_dim() const { return n_; }
  int obs_dim() const { return p_; }

  // Replaces (center, shape) by (c+, P+) of (*) for the measurement y = H x + v, v in E(0, R)
  // (H p x n, y p entries, R p x p symmetric PSD, possibly singular). `fixed_gain` null: the
  // minimum-trace gain; else that K (n x p). eta in (0, 1), or kSbmOptimalEta. Returns false and
  // leaves (center, shape) untouched when the result is not finite (an overflow: e.g. a huge gain
  // or an eta near 0 or 1). Throws std::invalid_argument on a size mismatch or an eta outside
  // [0, 1). Allocation-free.
  bool Apply(Eigen::Ref<Vec> center, Eigen::Ref<Mat> shape, const MatRef& h, const VecRef& y,
             const MatRef& r, const Mat* fixed_gain, double eta);

  // The gain and eta of the last successful Apply (eta 0 or 1 when the other term vanished).
  const Mat& gain() const { return k_; }
  double eta() const { return eta_; }

 private:
  // Optimal gain for eta in (0, 1) into k_ (needs pht_, s_); returns tr P+ as predicted by the
  // optimality condition, tr((I - K H) P) / (1 - eta).
  double OptimalGainAt(double eta, const MatRef& r);
  // logit of the eta that minimises tr P+ at the optimal gain (needs pht_, s_, trace_p_).
  double OptimalLogit(const MatRef& r);

  int n_;
  int p_;
  double trace_p_ = 0;
  double eta_ = 0;
  Mat k_;    // n x p
  Mat pht_;  // P H^T, n x p
  Mat s_;    // H P H^T, p x p
  Mat w_;    // H P H^T + a R, p x p
  Mat kt_;   // K^T, p x n
  Eigen::LLT<Mat> llt_;
  // The eta search (OptimalLogit), all p x p or p.
  Mat r_reg_;
  Eigen::LLT<Mat> r_llt_;
  Mat ss_;
  Mat sst_;  // L^-1 S L^-T, then its eigenvalues on the diagonal
  Mat mm_;
  Mat mmt_;  // L^-1 H P P H^T L^-T
  Mat u_;    // eigenvectors of sst_
  Vec mu_;
  Vec gq_;
  Mat m_;          // I - K H
  Mat mp_;         // (I - K H) P
  Mat a1_;         // (I - K H) P (I - K H)^T
  Mat kr_;         // K R
  Mat a2_;         // K R K^T
  Vec d_;          // innovation
  Vec hh_;         // |H| sqrt(diag P), p
  Vec sqrt_diag_;  // sqrt(diag P), n
  Vec sqrt_r_;     // sqrt(diag R), p
  Vec f_;          // Gershgorin vectors, n
  Vec g_;
  Vec new_center_;
};

}  // namespace bb
