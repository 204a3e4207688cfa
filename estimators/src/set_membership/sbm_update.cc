// The sbm measurement update (derivations.md §3): see SbmUpdate in sbm.h for the math.
#include <fmt/format.h>

#include <algorithm>
#include <boost/math/tools/minima.hpp>
#include <cmath>
#include <cstdint>
#include <stdexcept>

#include "bb/estimators/set_membership/sbm.h"

namespace bb {
namespace {

// Brent's method on log q = logit(eta): 30 bits of precision (relative ~1e-9 in log q) in at most
// kBrentIterations evaluations of the O(p) phi. phi is smooth and convex in eta (hence unimodal in
// log q), so Brent converges superlinearly; a trace error from an inexact eta is second order, and
// the closed-form eta that follows removes most of it.
constexpr int kBrentBits = 30;
constexpr std::uintmax_t kBrentIterations = 100;

// Cyclic Jacobi on a small symmetric matrix: stops when the off-diagonal mass is below
// (kJacobiTol)^2 of the diagonal's, i.e. off-diagonal entries ~1e-12 |A|. The eigenvectors then
// carry errors ~1e-12 / gap, which move the gain off its optimum by as much and the trace by the
// square of that (the trace is stationary there); the soundness does not depend on them at all.
// Converges quadratically: 3-7 sweeps for p <= 32.
constexpr double kJacobiTol = 1e-12;
constexpr int kJacobiMaxSweeps = 50;
// Directions of the whitened S with mu_i <= kUnseenDirection mu_max are invisible to P (their
// exact g_i is 0): 1e-13 is a few hundred eps, the round-off level of S' for p <= 64.
constexpr double kUnseenDirection = 1e-13;
// Off-diagonal entries below this fraction of |a_pp| + |a_qq| are negligible (1e-18 < eps^2 / 100:
// far below what moves an eigenvalue or a g_i).
constexpr double kJacobiNegligible = 1e-18;

// In place: on return a = diag(eigenvalues) (up to the tolerance) and a_in = v a v^T.
void JacobiEigen(Mat& a, Mat& v) {
  const Eigen::Index n = a.rows();
  v.setIdentity();
  for (int sweep = 0; sweep < kJacobiMaxSweeps; ++sweep) {
    double off = 0, diag = 0;
    for (Eigen::Index j = 0; j < n; ++j) {
      diag += a(j, j) * a(j, j);
      for (Eigen::Index i = j + 1; i < n; ++i) off += a(i, j) * a(i, j);
    }
    if (!(off > kJacobiTol * kJacobiTol * diag)) return;
    for (Eigen::Index p = 0; p + 1 < n; ++p) {
      for (Eigen::Index q = p + 1; q < n; ++q) {
        const double apq = a(p, q);
        // An entry below round-off of the diagonal is zeroed rather than rotated: rotating it
        // changes nothing representable, and its square would sink into (very slow) denormals.
        if (std::abs(apq) <= kJacobiNegligible * (std::abs(a(p, p)) + std::abs(a(q, q)))) {
          a(p, q) = 0;
          a(q, p) = 0;
          continue;
        }
        // The rotation that zeroes a(p, q) (Numerical Recipes' jacobi): t = tan of its angle.
        const double theta = (a(q, q) - a(p, p)) / (2 * apq);
        const double t =
            (theta >= 0 ? 1.0 : -1.0) / (std::abs(theta) + std::sqrt(theta * theta + 1));
        const double c = 1 / std::sqrt(t * t + 1), s = t * c;
        // A <- J^T A J, using the symmetry: the rows follow the columns, and the (p, q) block
        // has the closed form of the rotation that zeroes a(p, q).
        for (Eigen::Index k = 0; k < n; ++k) {
          if (k == p || k == q) continue;
          const double akp = a(k, p), akq = a(k, q);
          a(k, p) = c * akp - s * akq;
          a(k, q) = s * akp + c * akq;
          a(p, k) = a(k, p);
          a(q, k) = a(k, q);
        }
        a(p, p) -= t * apq;
        a(q, q) += t * apq;
        a(p, q) = 0;
        a(q, p) = 0;
        for (Eigen::Index k = 0; k < n; ++k) {
          const double vkp = v(k, p), vkq = v(k, q);
          v(k, p) = c * vkp - s * vkq;
          v(k, q) = s * vkp + c * vkq;
        }
      }
    }
  }
}

void CheckSize(const char* what, Eigen::Index rows, Eigen::Index cols, Eigen::Index want_rows,
               Eigen::Index want_cols) {
  if (rows != want_rows || cols != want_cols) {
    throw std::invalid_argument(fmt::format("SbmUpdate::Apply: {} is {} x {}, expected {} x {}",
                                            what, rows, cols, want_rows, want_cols));
  }
}

}  // namespace

template <int N>
SbmUpdateT<N>::SbmUpdateT(int n, int p)
    : n_(n),
      p_(p),
      k_(MatNP::Zero(n, p)),
      pht_(n, p),
      s_(p, p),
      r_reg_(p, p),
      r_llt_(p),
      ss_(p, p),
      sst_(p, p),
      u_(p, p),
      mu_(p),
      x_(p, n),
      yt_(p, n),
      zt_(p, p),
      zc_(p, p),
      gq_(p),
      m_(n, n),
      mp_(n, n),
      a1_(n, n),
      kr_(n, p),
      a2_(n, n),
      d_(p),
      hh_(p),
      sqrt_diag_(n),
      sqrt_r_(p),
      f_(n),
      g_(n),
      delta_(n),
      new_center_(n) {
  if (n < 1 || p < 1 || (kFixed && n != N)) {
    throw std::invalid_argument(
        fmt::format("SbmUpdate: bad dimensions n = {}, p = {}{}", n, p,
                    kFixed ? fmt::format(" (instance for n = {})", N) : std::string()));
  }
}

template <int N>
bool SbmUpdateT<N>::PrepareGain(const MatRef& r) {
  // Whitening by the (regularised) R: with R = L L^T and S' = L^-1 S L^-T = U diag(mu) U^T,
  //   K(a) = P H^T (S + a R)^-1 = Y diag(1 / (mu_i + a)) Z,  Y = P H^T L^-T U,  Z = U^T L^-1,
  // which stays accurate however small a = (1 - eta) / eta is (no (S + a R) to factor), and the
  // columns of Y give g_i = |Y e_i|^2 for the eta search. Only the gain depends on the
  // regulariser (any gain is sound).
  const double s_scale = s_.diagonal().maxCoeff();
  if (!(s_scale > 0) || !std::isfinite(s_scale)) return false;  // S = 0: P H^T = 0, K = 0 is best
  const double r_scale = r.diagonal().maxCoeff();
  r_reg_ = r;
  r_reg_.diagonal().array() +=
      kGainRegularize * (r_scale > 0 && std::isfinite(r_scale) ? r_scale : s_scale);
  r_llt_.compute(r_reg_);
  if (r_llt_.info() != Eigen::Success) return false;
  const auto lower = r_llt_.matrixL();
  const auto upper = r_llt_.matrixU();
  ss_ = s_;
  lower.solveInPlace(ss_);  // L^-1 S
  sst_ = ss_.transpose();
  lower.solveInPlace(sst_);  // L^-1 S L^-T
  JacobiEigen(sst_, u_);
  double mu_max = 0;
  for (int i = 0; i < p_; ++i) {
    mu_(i) = std::max(0.0, sst_(i, i));  // S is PSD; a negative value is round-off
    mu_max = std::max(mu_max, mu_(i));
  }
  // Y^T = U^T L^-1 H P (p x n) and Z = U^T L^-1, i.e. Z^T = L^-T U.
  x_ = pht_.transpose();
  lower.solveInPlace(x_);
  yt_.noalias() = u_.transpose() * x_;
  zt_ = u_;
  upper.solveInPlace(zt_);
  for (int i = 0; i < p_; ++i) {
    // 0 <= g_i <= tr P mu_i (Cauchy-Schwarz: |P h|^2 <= tr P h^T P h with h = H^T L^-T u_i). A
    // direction P does not see (mu_i at round-off level) is dropped from the gain: its exact
    // g_i is 0, and its round-off divided by a small mu_i + a would only add noise to K.
    const bool seen = mu_(i) > kUnseenDirection * mu_max;
    gq_(i) = seen ? std::min(yt_.row(i).squaredNorm(), trace_p_ * mu_(i)) : 0.0;
    if (!seen) yt_.row(i).setZero();
  }
  return true;
}

template <int N>
void SbmUpdateT<N>::GainAt(double eta) {
  // K = Y diag(1 / (mu_i + a)) Z with a = (1 - eta) / eta, written as (1 / (mu_i + a)) =
  // q / (1 + q mu_i), q = eta / (1 - eta), which has no overflow for eta near 1.
  const double q = eta / (1 - eta);
  for (int i = 0; i < p_; ++i) {
    const double c = q / (1 + q * mu_(i));
    for (int j = 0; j < p_; ++j) zc_(i, j) = c * zt_(j, i);
  }
  k_.noalias() = yt_.transpose() * zc_;
}

template <int N>
double SbmUpdateT<N>::OptimalLogit() const {
  // With q = eta / (1 - eta), at the optimal gain tr(K H P) = sum_i g_i q / (1 + q mu_i), so
  //   phi(q) = (1 + q) (tr P - sum_i g_i q / (1 + q mu_i)),
  // O(p) per evaluation (derivations.md §2's formula with sigma2 = 1).
  const auto phi = [this](double log_q) {
    const double q = std::exp(log_q);
    double sum = 0;
    for (int i = 0; i < p_; ++i) sum += gq_(i) * q / (1 + q * mu_(i));
    return (1 + q) * std::max(0.0, trace_p_ - sum);  // tr(K H P) <= tr P
  };
  std::uintmax_t iterations = kBrentIterations;
  return boost::math::tools::brent_find_minima(phi, -kLogitRange, kLogitRange, kBrentBits,
                                               iterations)
      .first;
}

template <int N>
bool SbmUpdateT<N>::Apply(Eigen::Ref<VecN> center, Eigen::Ref<MatN> shape,
                          const Eigen::Ref<const MatPN>& h, const VecRef& y, const MatRef& r,
                          const MatNP* fixed_gain, double eta) {
  CheckSize("center", center.rows(), center.cols(), n_, 1);
  CheckSize("shape", shape.rows(), shape.cols(), n_, n_);
  CheckSize("H", h.rows(), h.cols(), p_, n_);
  CheckSize("y", y.rows(), y.cols(), p_, 1);
  CheckSize("R", r.rows(), r.cols(), p_, p_);
  if (fixed_gain != nullptr) CheckSize("gain", fixed_gain->rows(), fixed_gain->cols(), n_, p_);
  if (!(eta >= 0 && eta < 1)) {
    throw std::invalid_argument(fmt::format("SbmUpdate::Apply: eta = {} is outside [0, 1)", eta));
  }
  if constexpr (kFixed) {
    prior_ = shape;
    return ApplyChecked(center, prior_, shape, h, y, r, fixed_gain, eta);
  } else {
    return ApplyChecked(center, shape, shape, h, y, r, fixed_gain, eta);
  }
}

template <int N>
template <typename Prior>
bool SbmUpdateT<N>::ApplyChecked(Eigen::Ref<VecN> center, const Prior& prior,
                                 Eigen::Ref<MatN> shape, const Eigen::Ref<const MatPN>& h,
                                 const VecRef& y, const MatRef& r, const MatNP* fixed_gain,
                                 double eta) {
  // The loops over n run to a compile-time bound on a fixed-size instance.
  const int n = kFixed ? N : n_;
  const bool optimal_eta = eta == kSbmOptimalEta;

  // `prior` is read, `shape` only written at the end (they may be the same storage).
  trace_p_ = prior.trace();
  if (fixed_gain != nullptr) {
    k_ = *fixed_gain;
  } else {
    pht_.noalias() = prior * h.transpose();
    s_.noalias() = h * pht_;
    if (!PrepareGain(r)) {
      k_.setZero();
    } else {
      GainAt(optimal_eta ? 1 / (1 + std::exp(-OptimalLogit())) : eta);
    }
  }

  // A1 = M P M^T with M = I - K H; A2 = K R K^T.
  m_.noalias() = -k_ * h;
  m_.diagonal().array() += 1;
  mp_.noalias() = m_ * prior;
  a1_.noalias() = mp_ * m_.transpose();
  kr_.noalias() = k_ * r;
  a2_.noalias() = kr_ * k_.transpose();

  // Gershgorin cover of the round-off of A1 and A2 (see kShapeRoundoff). With h = sqrt(diag P),
  // m = |M| h and delta = kShapeRoundoff (h + |K| |H| h) (the error of M = I - K H itself times h),
  // the entries of the computed A1 are within kShapeRoundoff m m^T + m delta^T + delta m^T +
  // delta delta^T of the exact (I - K H) P (I - K H)^T (|P_kl| <= h_k h_l); those of A2 within
  // kShapeRoundoff g g^T, g = |K| sqrt(diag R). Adding each bound's Gershgorin row sums to the
  // diagonal gives terms A1 + C1 and A2 + C2 that dominate the exact ones. The covers go in before
  // the weights: when a gain cancels a direction of P (A1 at round-off level, even with a
  // negative computed trace) the cover is what the bound keeps of it.
  for (int j = 0; j < n; ++j) sqrt_diag_(j) = std::sqrt(std::max(0.0, prior(j, j)));
  for (int k = 0; k < p_; ++k) sqrt_r_(k) = std::sqrt(std::max(0.0, r(k, k)));
  // Column-wise loops (contiguous); an Eigen product with |.| would evaluate |.| into a
  // temporary.
  hh_.setZero();
  f_.setZero();
  g_.setZero();
  delta_ = sqrt_diag_;
  for (int j = 0; j < n; ++j) {
    for (int k = 0; k < p_; ++k) hh_(k) += std::abs(h(k, j)) * sqrt_diag_(j);
    for (int i = 0; i < n; ++i) f_(i) += std::abs(m_(i, j)) * sqrt_diag_(j);
  }
  for (int k = 0; k < p_; ++k) {
    for (int i = 0; i < n; ++i) {
      delta_(i) += std::abs(k_(i, k)) * hh_(k);
      g_(i) += std::abs(k_(i, k)) * sqrt_r_(k);
    }
  }
  delta_ *= kShapeRoundoff;
  const double sum_f = f_.sum(), sum_g = g_.sum(), sum_delta = delta_.sum();
  for (int i = 0; i < n; ++i) {
    f_(i) = kShapeRoundoff * f_(i) * sum_f + f_(i) * sum_delta + delta_(i) * sum_f +
            delta_(i) * sum_delta;           // C1
    g_(i) = kShapeRoundoff * g_(i) * sum_g;  // C2
  }

  const double t1 = std::max(0.0, a1_.trace()) + f_.sum();
  const double t2 = std::max(0.0, a2_.trace()) + g_.sum();
  double w1 = 0, w2 = 0;
  if (optimal_eta) {
    // Minimum-trace member of the two-term family (derivations.md §1): alpha_i ∝ sqrt(tr A_i);
    // a term of zero trace (and zero cover) is zero (PSD) and drops out exactly.
    const double s1 = std::sqrt(t1), s2 = std::sqrt(t2);
    const double total = s1 + s2;
    w1 = s1 > 0 ? total / s1 : 0.0;
    w2 = s2 > 0 ? total / s2 : 0.0;
    eta_ = total > 0 ? s2 / total : 0.0;
  } else {
    w1 = 1 / (1 - eta);
    w2 = 1 / eta;
    eta_ = eta;
  }

  d_ = y;
  d_.noalias() -= h * center;
  new_center_ = center;
  new_center_.noalias() += k_ * d_;

  // P+ = w1 (A1 + C1) + w2 (A2 + C2), symmetrised; a1_ holds the result.
  for (int j = 0; j < n; ++j) {
    for (int i = j; i < n; ++i) {
      double value = 0.5 * (w1 * (a1_(i, j) + a1_(j, i)));
      if (w2 != 0) value += 0.5 * w2 * (a2_(i, j) + a2_(j, i));
      a1_(i, j) = value;
      a1_(j, i) = value;
    }
    a1_(j, j) += w1 * f_(j) + w2 * g_(j);
  }
  if (!new_center_.allFinite() || !a1_.allFinite()) return false;
  center = new_center_;
  shape = a1_;
  return true;
}

template class SbmUpdateT<Eigen::Dynamic>;
template class SbmUpdateT<2>;
template class SbmUpdateT<3>;
template class SbmUpdateT<4>;
template class SbmUpdateT<6>;

}  // namespace bb
