// The sbm measurement update (SEED-NOTES item 3): see SbmUpdate in sbm.h for the math.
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
// (kJacobiTol)^2 of the diagonal's (the eigenvalues are then accurate to ~kJacobiTol |A|; the
// search only needs them to pick eta, since the gain is recomputed directly). Converges
// quadratically: 3-6 sweeps for p <= 32.
constexpr double kJacobiTol = 1e-12;
constexpr int kJacobiMaxSweeps = 50;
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

SbmUpdate::SbmUpdate(int n, int p)
    : n_(n),
      p_(p),
      k_(Mat::Zero(n, p)),
      pht_(n, p),
      s_(p, p),
      w_(p, p),
      kt_(p, n),
      llt_(p),
      r_reg_(p, p),
      r_llt_(p),
      ss_(p, p),
      sst_(p, p),
      mm_(p, p),
      mmt_(p, p),
      u_(p, p),
      mu_(p),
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
      new_center_(n) {
  if (n < 1 || p < 0) {
    throw std::invalid_argument(fmt::format("SbmUpdate: bad dimensions n = {}, p = {}", n, p));
  }
}

double SbmUpdate::OptimalGainAt(double eta, const MatRef& r) {
  // K = P H^T (S + a R)^-1 with a = (1 - eta) / eta; K^T = W^-1 (P H^T)^T since W is symmetric.
  const double a = (1 - eta) / eta;
  w_.noalias() = s_ + a * r;
  const double scale = w_.diagonal().maxCoeff();
  if (!(scale > 0) || !std::isfinite(scale)) {
    // S = 0 means P H^T = 0 (P is PSD): the measurement says nothing about the set.
    k_.setZero();
    return trace_p_ / (1 - eta);
  }
  w_.diagonal().array() += kGainRegularize * scale;
  llt_.compute(w_);
  if (llt_.info() != Eigen::Success) {
    k_.setZero();
    return trace_p_ / (1 - eta);
  }
  kt_ = pht_.transpose();
  llt_.solveInPlace(kt_);
  k_ = kt_.transpose();
  // At the optimum P+ = (I - K H) P / (1 - eta), so tr P+ = (tr P - <K, P H^T>) / (1 - eta).
  return (trace_p_ - k_.cwiseProduct(pht_).sum()) / (1 - eta);
}

double SbmUpdate::OptimalLogit(const MatRef& r) {
  // In the generalised eigenbasis S u_i = mu_i R u_i (u_i^T R u_j = delta_ij), with
  // q = eta / (1 - eta) and M = H P P H^T (so tr(K H P) = tr(W^-1 M) at the optimal gain):
  //   phi(q) = (1 + q) (tr P - sum_i g_i q / (1 + q mu_i)),  g_i = u_i^T M u_i,
  // O(p) per evaluation. R is regularised like W (kGainRegularize): only the choice of eta
  // depends on it. R = 0 (exact measurements): the noise term vanishes for every gain and eta,
  // so the smallest eta is best.
  const double r_scale = r.diagonal().maxCoeff();
  if (!(r_scale > 0) || !std::isfinite(r_scale)) return -kLogitRange;
  r_reg_ = r;
  r_reg_.diagonal().array() += kGainRegularize * r_scale;
  r_llt_.compute(r_reg_);
  if (r_llt_.info() != Eigen::Success) return -kLogitRange;
  // S' = L^-1 S L^-T and M' = L^-1 M L^-T, both symmetric.
  const auto lower = r_llt_.matrixL();
  ss_ = s_;
  lower.solveInPlace(ss_);
  sst_ = ss_.transpose();
  lower.solveInPlace(sst_);
  mm_.noalias() = pht_.transpose() * pht_;
  lower.solveInPlace(mm_);
  mmt_ = mm_.transpose();
  lower.solveInPlace(mmt_);
  JacobiEigen(sst_, u_);
  for (int i = 0; i < p_; ++i) {
    mu_(i) = std::max(0.0, sst_(i, i));  // S is PSD; a negative value is round-off
    double g = 0;
    for (int k = 0; k < p_; ++k) {
      for (int j = 0; j < p_; ++j) g += u_(j, i) * mmt_(j, k) * u_(k, i);
    }
    gq_(i) = std::max(0.0, g);
  }
  const auto phi = [this](double log_q) {
    const double q = std::exp(log_q);
    double sum = 0;
    for (int i = 0; i < p_; ++i) sum += gq_(i) * q / (1 + q * mu_(i));
    return (1 + q) * (trace_p_ - sum);
  };
  std::uintmax_t iterations = kBrentIterations;
  return boost::math::tools::brent_find_minima(phi, -kLogitRange, kLogitRange, kBrentBits,
                                               iterations)
      .first;
}

bool SbmUpdate::Apply(Eigen::Ref<Vec> center, Eigen::Ref<Mat> shape, const MatRef& h,
                      const VecRef& y, const MatRef& r, const Mat* fixed_gain, double eta) {
  CheckSize("center", center.rows(), center.cols(), n_, 1);
  CheckSize("shape", shape.rows(), shape.cols(), n_, n_);
  CheckSize("H", h.rows(), h.cols(), p_, n_);
  CheckSize("y", y.rows(), y.cols(), p_, 1);
  CheckSize("R", r.rows(), r.cols(), p_, p_);
  if (fixed_gain != nullptr) CheckSize("gain", fixed_gain->rows(), fixed_gain->cols(), n_, p_);
  if (!(eta >= 0 && eta < 1)) {
    throw std::invalid_argument(fmt::format("SbmUpdate::Apply: eta = {} is outside [0, 1)", eta));
  }
  const bool optimal_eta = eta == kSbmOptimalEta;

  trace_p_ = shape.trace();
  if (fixed_gain != nullptr) {
    k_ = *fixed_gain;
  } else {
    pht_.noalias() = shape * h.transpose();
    s_.noalias() = h * pht_;
    if (!optimal_eta) {
      OptimalGainAt(eta, r);
    } else {
      OptimalGainAt(1 / (1 + std::exp(-OptimalLogit(r))), r);
    }
  }

  // A1 = M P M^T with M = I - K H; A2 = K R K^T.
  m_.noalias() = -k_ * h;
  m_.diagonal().array() += 1;
  mp_.noalias() = m_ * shape;
  a1_.noalias() = mp_ * m_.transpose();
  kr_.noalias() = k_ * r;
  a2_.noalias() = kr_ * k_.transpose();

  const double t1 = std::max(0.0, a1_.trace());
  const double t2 = std::max(0.0, a2_.trace());
  double w1 = 0, w2 = 0;
  if (optimal_eta) {
    // Minimum-trace member of the two-term family (SEED-NOTES item 1): alpha_i ∝ sqrt(tr A_i);
    // a term of zero trace is zero (PSD) and drops out exactly.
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

  // Gershgorin cover (kShapeRoundoff): f = (|M| + |K| |H|) sqrt(diag P) also covers the round-off
  // of M itself; g = |K| sqrt(diag R).
  for (int j = 0; j < n_; ++j) sqrt_diag_(j) = std::sqrt(std::max(0.0, shape(j, j)));
  for (int k = 0; k < p_; ++k) sqrt_r_(k) = std::sqrt(std::max(0.0, r(k, k)));
  // Column-wise loops (contiguous); an Eigen product with |.| would evaluate |.| into a
  // temporary.
  hh_.setZero();
  f_.setZero();
  g_.setZero();
  for (int j = 0; j < n_; ++j) {
    for (int k = 0; k < p_; ++k) hh_(k) += std::abs(h(k, j)) * sqrt_diag_(j);
    for (int i = 0; i < n_; ++i) f_(i) += std::abs(m_(i, j)) * sqrt_diag_(j);
  }
  for (int k = 0; k < p_; ++k) {
    for (int i = 0; i < n_; ++i) {
      f_(i) += std::abs(k_(i, k)) * hh_(k);
      g_(i) += std::abs(k_(i, k)) * sqrt_r_(k);
    }
  }
  const double sum_f = f_.sum(), sum_g = g_.sum();

  d_ = y;
  d_.noalias() -= h * center;
  new_center_ = center;
  new_center_.noalias() += k_ * d_;

  // P+ = w1 A1 + w2 A2, symmetrised, plus the cover; a1_ holds the result.
  for (int j = 0; j < n_; ++j) {
    for (int i = j; i < n_; ++i) {
      double value = 0.5 * (w1 * (a1_(i, j) + a1_(j, i)));
      if (w2 != 0) value += 0.5 * w2 * (a2_(i, j) + a2_(j, i));
      a1_(i, j) = value;
      a1_(j, i) = value;
    }
  }
  for (int i = 0; i < n_; ++i) {
    a1_(i, i) += kShapeRoundoff * (w1 * f_(i) * sum_f + w2 * g_(i) * sum_g);
  }
  if (!new_center_.allFinite() || !a1_.allFinite()) return false;
  center = new_center_;
  shape = a1_;
  return true;
}

}  // namespace bb
