// EllipsoidalIntersector, IntersectEllipsoidalMeasurement and IntersectEllipsoids
// (intersection.h).
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <boost/math/tools/minima.hpp>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>

#include "bb/core/intersection.h"
#include "householder_ql.h"
#include "intersection_tolerances.h"
#include "triangular_solve.h"

namespace bb {
namespace {

using namespace intersection_internal;  // NOLINT(google-build-using-namespace): internal helpers

constexpr double kInf = std::numeric_limits<double>::infinity();

// Range of log q explored for the ellipsoidal update around the natural scale q ~ 1 / max mu.
// Emptiness: q mu_max from e^-40 (4e-18) to e^40 (2e17), beyond which sigma2 equals its limit to
// double precision. The bound: q mu_max <= 1e12 at most, for two reasons. (1) Its shape
// N (P - H Phi H^T) subtracts from P a correction that, for q mu_i >> 1, leaves ~1 / (q mu_i) of P
// along the measured directions; with round-off ~eps |P| per entry that residue must stay above
// ~1e-12 |P| to mean anything. (2) Generalised eigenvalues are accurate to ~p eps mu_max only, so
// a direction with mu_i = 0 (C sees a direction in which P is flat) comes out with mu_i and
// g_i = |P C^T v_i|^2 of round-off size (~eps^2 mu_max tr P); its spurious term g_i q / (1 + q
// mu_i) must stay negligible, which it does (~1e-20 tr P) for q mu_max <= 1e12. Beyond that a
// measurement is exact to working precision anyway.
constexpr double kLogQRange = 40.0;
constexpr double kLogMaxQMu = 27.631021115928547;  // log(1e12)
// Below q mu_max = 1e-10 the bound differs from the prior by less than ~1e-10 relative: the
// objective's search starts there (the emptiness search keeps the full range).
constexpr double kLogMinQMu = 23.025850929940457;  // -log(1e-10)
// For q mu_i >> 1 the shape keeps only ~1 / (q mu_i) of P along direction i, so the computed
// P+ carries round-off ~N eps |P| that the Gershgorin cover (kShapeRoundoff) adds back; the
// optimiser therefore minimises the bound as it will be computed: N (remaining + cover) for the
// trace, and for the determinant (whose O(p) formula cannot see the cover) the exact value plus
// n log(1 + n cover / remaining), an upper estimate of what the cover adds to log det.
// Directions with mu_i above this fraction of mu_max are treated as saturating,
// g_i q / (1 + q mu_i) = g_i / mu_i - g_i / (mu_i (1 + q mu_i)), so that tr P - correction is
// the constant tr P - sum_i g_i / mu_i (the trace of the part of P that C does not see, 0 for a
// full-rank C with p >= n) plus terms without cancellation. Below it mu_i is round-off.
constexpr double kSaturatingMu = 1e-12;

// 13 nodes over the ~51 units of log q searched for the bound: one per factor ~70 in q. The
// objective varies on the scale of q itself (one decade moves it by O(1)), so a basin is
// bracketed by two nodes.
constexpr int kGridPoints = 13;
// Brent's precision in log q (bits of the argument): ~1e-6 relative, and the objective is flat at
// the optimum, so it moves by ~1e-12 relative at most; it converges in ~20 evaluations.
constexpr int kBrentBits = 20;
constexpr std::uintmax_t kBrentMaxIter = 100;
// Safeguarded Newton in log q: converges quadratically from the vertex of the parabola through
// the best grid node and its neighbours, typically in 3 to 5 steps. It stops after a step below
// 1e-3: by quadratic convergence the point it lands on is then within ~1e-6 of the root, and the
// objective is flat there (second order), so ~1e-12 relative.
constexpr int kNewtonMaxIter = 40;
constexpr double kNewtonTol = 1e-3;
// The saddle value has a kink at the root (first order in the error of u), so its Newton
// iteration runs to 1e-10 in log q: the value is then right to ~1e-10 relative.
constexpr double kSaddleTol = 1e-10;

}  // namespace

EllipsoidalIntersector::EllipsoidalIntersector(int n, int p)
    : n_(n),
      p_(p),
      d_(p),
      cp_(p, n),
      s_(p, p),
      r_llt_(p),
      r_cached_(p, p),
      v_(p, p),
      mu_(p),
      e_(p),
      g_(p),
      phi_(p),
      work_p_(p),
      work_p2_(p),
      work_n_(n),
      saturated_gain_(p),
      direct_gain_(p),
      cover_gain_(p),
      e_sq_(p),
      abs_h_sum_(p),
      saved_center_(n),
      saved_shape_(n, n),
      ct_v_(n, p),
      h_(n, p),
      strip_(n) {
  if (n < 0 || p < 1) {
    throw std::invalid_argument(
        fmt::format("EllipsoidalIntersector: bad sizes n = {}, p = {}", n, p));
  }
}

bool EllipsoidalIntersector::Prepare(const VecRef& center, const MatRef& shape, const MatRef& c_mat,
                                     const VecRef& y, const MatRef& r_mat) {
  if (center.size() != n_ || shape.rows() != n_ || shape.cols() != n_ || c_mat.rows() != p_ ||
      c_mat.cols() != n_ || y.size() != p_ || r_mat.rows() != p_ || r_mat.cols() != p_) {
    throw std::invalid_argument(fmt::format(
        "EllipsoidalIntersector: sizes center {}, shape {} x {}, C {} x {}, y {}, R {} x {} for "
        "n = {}, p = {}",
        center.size(), shape.rows(), shape.cols(), c_mat.rows(), c_mat.cols(), y.size(),
        r_mat.rows(), r_mat.cols(), n_, p_));
  }
  // R is usually the same from call to call (an estimator's noise bound): factor it once.
  if (!r_factored_ || r_mat != r_cached_) {
    r_factored_ = false;
    r_llt_.compute(r_mat);
    if (r_llt_.info() != Eigen::Success || !(r_llt_.matrixLLT().diagonal().minCoeff() > 0)) {
      if (!r_mat.allFinite()) return false;
      throw std::invalid_argument("EllipsoidalIntersector: R is not positive definite");
    }
    r_cached_ = r_mat;
    r_factored_ = true;
  }
  d_ = y;
  d_.noalias() -= c_mat * center;
  cp_.noalias() = c_mat * shape;
  s_.noalias() = cp_ * c_mat.transpose();
  trace_ = shape.trace();
  if (!d_.allFinite() || !s_.allFinite() || !std::isfinite(trace_)) return false;
  // L^-1 S L^-T = L^-1 (L^-1 S)^T for the symmetric S, whose eigenvectors u give v = L^-T u with
  // v^T R v = I and v^T S v = mu.
  const Mat& l = r_llt_.matrixLLT();
  ForwardSubstitute(l, s_);
  s_.transposeInPlace();
  ForwardSubstitute(l, s_);
  Symmetrize(s_);
  v_ = s_;
  if (!SymmetricEigen(v_, mu_, work_p_)) return false;
  BackSubstituteTransposed(l, v_);
  mu_ = mu_.cwiseMax(0.0);
  e_.noalias() = v_.transpose() * d_;
  h_.noalias() = cp_.transpose() * v_;
  for (int i = 0; i < p_; ++i) g_(i) = h_.col(i).squaredNorm();

  // Slack (see the file comment of intersection.h): round-off of e = V^T d, and of mu along
  // directions in which P is flat.
  for (int i = 0; i < p_; ++i) {
    double bound = std::abs(y(i));
    for (int j = 0; j < n_; ++j) bound += std::abs(c_mat(i, j) * center(j));
    work_p_(i) = bound;
  }
  double e_round = 0;
  double flat_slack = 0;
  const double trace_pos = std::max(0.0, trace_);
  // |C^T v_i|^2 <= |C|_F^2 |v_i|^2: a cheaper upper bound is enough for a slack.
  const double c_frobenius_sq = c_mat.squaredNorm();
  for (int i = 0; i < p_; ++i) {
    double bound = 0;
    for (int j = 0; j < p_; ++j) bound += std::abs(v_(j, i)) * work_p_(j);
    e_round += bound * bound;
    const double dmu = kFlatRoundoff * c_frobenius_sq * v_.col(i).squaredNorm() * trace_pos;
    if (dmu > 0) {
      flat_slack = std::max(flat_slack, dmu / (std::sqrt(mu_(i) + dmu) + std::sqrt(mu_(i))));
    }
  }
  const double slack = kRelSlack * (1 + std::sqrt(e_round));
  radius_slack_ = slack;
  sqrt_diag_sum_ = 0;
  for (int j = 0; j < n_; ++j) sqrt_diag_sum_ += std::sqrt(std::max(0.0, shape(j, j)));
  // Radius 1 -> 1 + slack, i.e. R -> (1 + slack)^2 R: v -> v / (1 + slack). Also prepares the
  // q-independent parts of the objective.
  Rescale(1 / (1 + slack));
  band_factor_ = (1 + slack) / (1 + slack + flat_slack);

  return mu_.allFinite() && e_.allFinite() && g_.allFinite() && std::isfinite(log_q_center_);
}

void EllipsoidalIntersector::RefreshObjective() {
  const double mu_max = mu_.maxCoeff();
  unseen_trace_ = trace_;
  for (int i = 0; i < p_; ++i) {
    const bool saturating = mu_(i) > kSaturatingMu * mu_max;
    saturated_gain_(i) = saturating ? g_(i) / mu_(i) : 0.0;
    direct_gain_(i) = saturating ? 0.0 : g_(i);
    unseen_trace_ -= saturated_gain_(i);
    abs_h_sum_(i) = h_.col(i).cwiseAbs().sum();
    cover_gain_(i) = kShapeRoundoff * abs_h_sum_(i) * abs_h_sum_(i);
    e_sq_(i) = e_(i) * e_(i);
  }
  // Exactly 0 when C sees all of P; below round-off of the subtraction, take it as 0.
  if (unseen_trace_ < 1e-12 * (p_ + 1) * trace_) unseen_trace_ = 0;
}

void EllipsoidalIntersector::Rescale(double f) {
  mu_ *= f * f;
  e_ *= f;
  g_ *= f * f;
  h_ *= f;
  const double mu_max = mu_.maxCoeff();
  log_q_center_ = mu_max > 0 ? -std::log(mu_max) : 0.0;
  RefreshObjective();
}

double EllipsoidalIntersector::ScaleAt(double q) const {
  double sum = 0;
  for (int i = 0; i < p_; ++i) {
    sum += e_(i) * e_(i) / (1 + q * mu_(i));
  }
  return 1 + q * (1 - sum);
}

double EllipsoidalIntersector::CorrectionAt(double q) const {
  double sum = 0;
  for (int i = 0; i < p_; ++i) {
    sum += g_(i) * q / (1 + q * mu_(i));
  }
  return sum;
}

double EllipsoidalIntersector::LogDetTermAt(double q) const {
  double sum = 0;
  for (int i = 0; i < p_; ++i) {
    sum += std::log1p(q * mu_(i));
  }
  return sum;
}

namespace {
double LambdaToQ(double lambda) {
  if (!(lambda >= 0 && lambda < 1)) {
    throw std::invalid_argument(fmt::format("lambda = {} is not in [0, 1)", lambda));
  }
  return lambda / (1 - lambda);
}
}  // namespace

double EllipsoidalIntersector::Sigma2At(double lambda) const {
  const double q = LambdaToQ(lambda);
  return ScaleAt(q) / (1 + q);
}

double EllipsoidalIntersector::TraceAt(double lambda) const {
  const double q = LambdaToQ(lambda);
  return ScaleAt(q) * (trace_ - CorrectionAt(q));
}

double EllipsoidalIntersector::LogDetRatioAt(double lambda) const {
  const double q = LambdaToQ(lambda);
  return n_ * std::log(ScaleAt(q)) - LogDetTermAt(q);
}

double EllipsoidalIntersector::MinSigma2() const {
  // sigma2 is convex in lambda, hence unimodal in log q.
  auto sigma2 = [&](double log_q) {
    const double q = std::exp(log_q);
    return ScaleAt(q) / (1 + q);
  };
  std::uintmax_t iterations = kBrentMaxIter;
  const auto [arg, value] = boost::math::tools::brent_find_minima(
      sigma2, log_q_center_ - kLogQRange, log_q_center_ + kLogQRange, kBrentBits, iterations);
  (void)arg;
  return std::min({value, sigma2(log_q_center_ - kLogQRange), sigma2(log_q_center_ + kLogQRange)});
}

double EllipsoidalIntersector::ObjectiveAt(double log_q, SetCriterion criterion) const {
  return ObjectiveAtQ(std::exp(log_q), criterion);
}

double EllipsoidalIntersector::ObjectiveAtQ(double q, SetCriterion criterion) const {
  // One division per direction: N, tr P - sum_i g_i phi_i without cancellation (see
  // kSaturatingMu) and the round-off cover.
  double scale = 1 + q;
  double remaining = unseen_trace_;
  double cover = kShapeRoundoff * sqrt_diag_sum_ * sqrt_diag_sum_;
  for (int i = 0; i < p_; ++i) {
    const double inv = 1 / (1 + q * mu_(i));
    const double phi = q * inv;
    scale -= e_sq_(i) * phi;
    remaining += saturated_gain_(i) * inv + (cover_gain_(i) - direct_gain_(i)) * phi;
  }
  if (!(scale > 0) || !(remaining > 0)) return kInf;
  if (criterion == SetCriterion::kMinTrace) return scale * (remaining + cover);
  double cover_part = cover;
  for (int i = 0; i < p_; ++i) cover_part += cover_gain_(i) * q / (1 + q * mu_(i));
  remaining -= cover_part - cover;  // the determinant weighs the cover separately
  if (!(remaining > 0)) return kInf;
  return n_ * (std::log(scale) + std::log1p(n_ * cover_part / remaining)) - LogDetTermAt(q);
}

bool EllipsoidalIntersector::TraceWithSlopes(double q, double& f, double& f1, double& f2) const {
  // F = N M with M = remaining + cover, and with inv_i = 1 / (1 + q mu_i):
  // N' = 1 - sum e^2 inv^2, N'' = 2 sum e^2 mu inv^3, M' = sum (cg - g) inv^2,
  // M'' = 2 sum mu (g - cg) inv^3 (derivatives in q).
  double n0 = 1 + q, n1 = 1, n2 = 0;
  double m0 = unseen_trace_ + kShapeRoundoff * sqrt_diag_sum_ * sqrt_diag_sum_, m1 = 0, m2 = 0;
  for (int i = 0; i < p_; ++i) {
    const double inv = 1 / (1 + q * mu_(i));
    const double inv2 = inv * inv;
    const double phi = q * inv;
    n0 -= e_sq_(i) * phi;
    n1 -= e_sq_(i) * inv2;
    n2 += 2 * e_sq_(i) * mu_(i) * inv2 * inv;
    m0 += saturated_gain_(i) * inv - direct_gain_(i) * phi + cover_gain_(i) * phi;
    m1 += (cover_gain_(i) - g_(i)) * inv2;
    m2 += 2 * mu_(i) * (g_(i) - cover_gain_(i)) * inv2 * inv;
  }
  if (!(n0 > 0) || !(m0 > 0)) return false;
  f = n0 * m0;
  f1 = n1 * m0 + n0 * m1;
  f2 = n2 * m0 + 2 * n1 * m1 + n0 * m2;
  return std::isfinite(f1) && std::isfinite(f2);
}

void EllipsoidalIntersector::Apply(double q, Eigen::Ref<Vec> center, Eigen::Ref<Mat> shape) {
  const double scale = ScaleAt(q);
  scale_check_ = scale;
  for (int i = 0; i < p_; ++i) {
    phi_(i) = q / (1 + q * mu_(i));
    work_p_(i) = phi_(i) * e_(i);
  }
  center.noalias() += h_ * work_p_;
  // Gershgorin bound of the entry round-off (see kShapeRoundoff), from the prior diagonal.
  double sum_h = 0;
  for (int j = 0; j < n_; ++j) {
    work_n_(j) = std::sqrt(std::max(0.0, shape(j, j)));
    sum_h += work_n_(j);
  }
  for (int k = 0; k < p_; ++k) {
    ct_v_.col(k) = std::sqrt(phi_(k)) * h_.col(k);  // reuse: H Phi^(1/2)
  }
  shape.noalias() -= ct_v_ * ct_v_.transpose();
  shape *= scale;
  Symmetrize(shape);
  for (int i = 0; i < n_; ++i) {
    double cover = work_n_(i) * sum_h;
    for (int k = 0; k < p_; ++k) cover += phi_(k) * std::abs(h_(i, k)) * abs_h_sum_(k);
    shape(i, i) += scale * kShapeRoundoff * cover;
  }
}

bool EllipsoidalIntersector::IntersectSegment(Eigen::Ref<Vec> center, Eigen::Ref<Mat> shape,
                                              const MatRef& c_mat, IntersectionStep& step) {
  // P - P e_j e_j^T P / P_jj is PSD with trace tr P - |P e_j|^2 / P_jj, zero iff P is rank one.
  Eigen::Index j = 0;
  const double pjj = shape.diagonal().maxCoeff(&j);
  if (!(pjj > 0) || !(trace_ > 0)) return false;
  if (n_ > 1 && trace_ - shape.col(j).squaredNorm() / pjj > kRankOneTol * trace_) return false;
  // E = {c + tau u : |tau| <= 1}, u = P e_j / sqrt(P_jj). In the coordinates of V (R^-1 = V V^T)
  // the measurement set is |e - tau w|^2 <= 1 with w = V^T C u (slack included in V and e).
  work_n_ = shape.col(j) / std::sqrt(pjj);
  work_p2_.noalias() = c_mat * work_n_;
  work_p_.noalias() = v_.transpose() * work_p2_;
  work_p_ /= 1 + radius_slack_;  // V carries the slack as 1 / (1 + slack), see Rescale
  const double ww = work_p_.squaredNorm();
  if (!(ww > 0)) {
    if (e_.squaredNorm() > 1) step.status = IntersectionStatus::kEmpty;
    return true;
  }
  // |e - tau w|^2 = |e - tau0 w|^2 + ww (tau - tau0)^2 with tau0 = w.e / ww; the residual is
  // computed as a vector norm (no cancellation, unlike expanding the quadratic).
  const double tau0 = work_p_.dot(e_) / ww;
  work_p2_ = e_ - tau0 * work_p_;
  const double residual = work_p2_.squaredNorm();
  if (residual > 1) {
    step.status = IntersectionStatus::kEmpty;
    return true;
  }
  const double reach = std::sqrt((1 - residual) / ww);
  const double lo = std::max(-1.0, tau0 - reach);
  const double hi = std::min(1.0, tau0 + reach);
  if (lo > hi) {
    step.status = IntersectionStatus::kEmpty;
    return true;
  }
  const double half = 0.5 * (hi - lo);
  if (!(half < 1)) return true;  // the measurement set contains the segment
  center.noalias() += (0.5 * (lo + hi)) * work_n_;
  const double factor = half * half;
  for (int col = 0; col < n_; ++col) {
    for (int row = 0; row < n_; ++row) shape(row, col) = factor * (work_n_(row) * work_n_(col));
  }
  step.status = center.allFinite() && shape.allFinite() ? IntersectionStatus::kUpdated
                                                        : IntersectionStatus::kNonFinite;
  step.exact = step.status == IntersectionStatus::kUpdated;
  return true;
}

void EllipsoidalIntersector::Optimize(SetCriterion criterion, double& log_q, double& value) const {
  // Coarse grid in log q (the objective need not be unimodal: for one row it can have a local
  // maximum before its minimum), then a 1-D search between the neighbours of the best node: for
  // the trace safeguarded Newton on the analytic slope, for the determinant Brent's minimiser.
  const double lo = log_q_center_ - kLogMinQMu;
  const double hi = log_q_center_ + kLogMaxQMu;
  const double h = (hi - lo) / (kGridPoints - 1);
  const double ratio = std::exp(h);
  int best_node = -1;
  double best = kInf;
  std::array<double, kGridPoints> qs{};
  std::array<double, kGridPoints> values{};
  double q = std::exp(lo);
  for (int i = 0; i < kGridPoints; ++i, q *= ratio) {
    qs[i] = q;
    values[i] = ObjectiveAtQ(q, criterion);
    if (values[i] < best) {
      best = values[i];
      best_node = i;
    }
  }
  log_q = 0;
  value = kInf;
  if (best_node < 0) return;
  log_q = lo + best_node * h;
  value = best;
  const bool interior = best_node > 0 && best_node < kGridPoints - 1;
  if (criterion == SetCriterion::kMinTrace && interior) {
    // The best node is below both neighbours, so a minimum lies in (q_{k-1}, q_{k+1}): Newton on
    // dF/du = 0 in u = log q (analytic derivatives), safeguarded in that bracket (a step that
    // leaves it becomes the geometric midpoint), started at the vertex of the parabola through
    // the three nodes. q is updated multiplicatively with a short series for exp(du): it only has
    // to converge, not to follow u exactly (every q gives a sound bound, and the same q is used
    // for the objective and for the update).
    double qa = qs[best_node - 1], qb = qs[best_node + 1];
    const double left = values[best_node - 1], right = values[best_node + 1];
    const double curvature2 = left - 2 * best + right;
    double x = qs[best_node];
    if (curvature2 > 0 && left < kInf && right < kInf) {
      x *= std::exp(0.5 * h * (left - right) / curvature2);
    }
    bool converged = false;
    double f = 0, f1 = 0, f2 = 0;
    for (int iter = 0; iter < kNewtonMaxIter; ++iter) {
      if (!TraceWithSlopes(x, f, f1, f2)) break;
      (f1 < 0 ? qa : qb) = x;
      const double slope = x * f1;                  // dF/du
      const double curvature = slope + x * x * f2;  // d2F/du2
      double du = curvature > 0 ? -slope / curvature : kInf;
      double next = kInf;
      if (std::abs(du) <= 0.5) {
        next = x * (1 + du * (1 + du * (0.5 + du * (1.0 / 6 + du * (1.0 / 24 + du / 120)))));
      } else if (std::abs(du) < 50) {
        next = x * std::exp(du);
      }
      if (!(next > qa && next < qb)) {
        next = std::sqrt(qa * qb);
        du = kInf;
      }
      x = next;
      if (std::abs(du) <= kNewtonTol) {
        converged = true;
        break;
      }
    }
    const double v = converged ? ObjectiveAtQ(x, criterion) : kInf;
    if (v < value) {
      log_q = std::log(x);
      value = v;
      return;
    }
    // Not converged (round-off in the slopes): fall back to Brent below.
  }
  if (!interior) return;  // the best node is an end of the range: its limit
  const double a = lo + (best_node - 1) * h;
  const double b = lo + (best_node + 1) * h;
  auto objective = [&](double x) { return ObjectiveAt(x, criterion); };
  std::uintmax_t iterations = kBrentMaxIter;
  const auto [arg, min] =
      boost::math::tools::brent_find_minima(objective, a, b, kBrentBits, iterations);
  if (min < value) {
    log_q = arg;
    value = min;
  }
}

void EllipsoidalIntersector::CentreForms(double q, double& prior, double& measurement,
                                         double* gap_slope) const {
  // In the coordinates of V: c+ - c = H Phi e has P-norm^2 A = sum_i mu_i phi_i^2 e_i^2
  // (H^T P^+ H = diag(mu)), and y - C c+ has R-norm^2 B = sum_i e_i^2 / (1 + q mu_i)^2.
  // d(A - B)/dq = 2 (1 + q) sum_i mu_i e_i^2 / (1 + q mu_i)^3 > 0.
  prior = 0;
  measurement = 0;
  double slope = 0;
  for (int i = 0; i < p_; ++i) {
    const double inv = 1 / (1 + q * mu_(i));
    const double phi = q * inv;
    prior += mu_(i) * phi * phi * e_sq_(i);
    measurement += e_sq_(i) * inv * inv;
    slope += mu_(i) * e_sq_(i) * inv * inv * inv;
  }
  if (gap_slope != nullptr) *gap_slope = 2 * (1 + q) * slope * q;  // d/d(log q)
}

double EllipsoidalIntersector::Saddle(bool decide_only) const {
  // min_x max(a(x), b(x)) for the prior and measurement forms a, b equals max over lambda of
  // min_x [(1 - lambda) a + lambda b] = 1 - min sigma2 (a minimax of a convex-linear function),
  // and its minimiser is a family centre c+(q). Along those centres A = a(c+) increases and
  // B = b(c+) decreases with q, so the saddle is where they are equal: a monotone root in
  // u = log q, bracketed on a grid and found by safeguarded Newton. With decide_only the search
  // stops as soon as the answer to "<= 1?" is known: max(A, B) <= 1 at some q proves a common
  // point; A > 1 left of the root or B > 1 right of it proves there is none. O(p) per step.
  const double lo = log_q_center_ - kLogQRange;
  const double hi = log_q_center_ + kLogQRange;
  const double h = (hi - lo) / (kGridPoints - 1);
  const double ratio = std::exp(h);
  double a = 0, b = 0;
  double q = std::exp(lo);
  CentreForms(q, a, b, nullptr);
  if (a >= b) return std::max(a, b);
  if (decide_only && (b <= 1 || a > 1)) return b <= 1 ? b : a;
  double u_left = lo, u_right = hi;
  bool crossed = false;
  for (int i = 1; i < kGridPoints; ++i) {
    q *= ratio;
    CentreForms(q, a, b, nullptr);
    if (decide_only && std::max(a, b) <= 1) return std::max(a, b);
    if (a >= b) {
      u_left = lo + (i - 1) * h;
      u_right = lo + i * h;
      crossed = true;
      if (decide_only && b > 1) return b;  // B right of the root exceeds 1
      break;
    }
    if (decide_only && a > 1) return a;  // A left of the root exceeds 1
  }
  if (!crossed) return b;  // B still dominates at the largest q: its limit
  double u = 0.5 * (u_left + u_right);
  double value = kInf;
  for (int iter = 0; iter < kNewtonMaxIter; ++iter) {
    double slope = 0;
    CentreForms(std::exp(u), a, b, &slope);
    value = std::max(a, b);
    if (decide_only && (value <= 1 || (a < b ? a > 1 : b > 1))) return value;
    const double gap = a - b;
    (gap < 0 ? u_left : u_right) = u;
    double next = slope > 0 ? u - gap / slope : 0.5 * (u_left + u_right);
    if (!(next > u_left && next < u_right)) next = 0.5 * (u_left + u_right);
    const double step = std::abs(next - u);
    u = next;
    if (step <= kSaddleTol * (1 + std::abs(u))) break;
  }
  CentreForms(std::exp(u), a, b, nullptr);
  return std::min(value, std::max(a, b));
}

double EllipsoidalIntersector::SaddleValue() const { return Saddle(false); }

IntersectionStep EllipsoidalIntersector::Intersect(Eigen::Ref<Vec> center, Eigen::Ref<Mat> shape,
                                                   const MatRef& c_mat, const VecRef& y,
                                                   const MatRef& r_mat, SetCriterion criterion) {
  IntersectionStep step;
  if (p_ == 1 && c_mat.rows() == 1 && c_mat.cols() == n_ && y.size() == 1 && r_mat.rows() == 1 &&
      r_mat.cols() == 1) {
    // One row is the strip |c^T x - y| <= sqrt(R): the same family, optimised in closed form.
    const double r = r_mat(0, 0);
    if (!std::isfinite(r) || !std::isfinite(y(0)) || !c_mat.allFinite()) {
      step.status = IntersectionStatus::kNonFinite;
      return step;
    }
    if (!(r > 0)) throw std::invalid_argument("EllipsoidalIntersector: R is not positive definite");
    work_n_ = c_mat.row(0).transpose();
    return strip_.Intersect(center, shape, work_n_, y(0), std::sqrt(r), criterion);
  }
  if (!Prepare(center, shape, c_mat, y, r_mat)) {
    step.status = IntersectionStatus::kNonFinite;
    return step;
  }
  if (IntersectSegment(center, shape, c_mat, step)) {
    if (step.status == IntersectionStatus::kEmpty) {
      // Tangent within the round-off of S along flat directions: enlarge the radius (a superset).
      Rescale(band_factor_);
      radius_slack_ = (1 + radius_slack_) / band_factor_ - 1;
      step = IntersectionStep();
      IntersectSegment(center, shape, c_mat, step);
    }
    return step;
  }
  double log_q = 0, value = kInf;
  Optimize(criterion, log_q, value);
  // A common point settles emptiness without a search: the prior centre, or the centre of the
  // chosen member (usually inside both sets).
  double at_member_prior = kInf, at_member_measurement = kInf;
  if (value < kInf) CentreForms(std::exp(log_q), at_member_prior, at_member_measurement, nullptr);
  const bool common_point =
      e_sq_.sum() <= 1 || (at_member_prior <= 1 && at_member_measurement <= 1);
  if (!common_point && Saddle(true) > 1) {
    // Tangent within the round-off of S along flat directions: enlarge the radius (a superset).
    Rescale(band_factor_);
    radius_slack_ = (1 + radius_slack_) / band_factor_ - 1;
    if (Saddle(true) > 1) {
      step.status = IntersectionStatus::kEmpty;
      return step;
    }
    Optimize(criterion, log_q, value);
  }
  const double at_zero = criterion == SetCriterion::kMinTrace ? trace_ : 0.0;
  // Strict improvement beyond the round-off of the objective.
  const double margin = criterion == SetCriterion::kMinTrace ? 1e-15 * std::abs(trace_) : 1e-15;
  if (!(value < at_zero - margin)) return step;
  const double q = std::exp(log_q);
  saved_center_ = center;
  saved_shape_ = shape;
  Apply(q, center, shape);
  if (!center.allFinite() || !shape.allFinite()) {
    center = saved_center_;
    shape = saved_shape_;
    step.status = IntersectionStatus::kNonFinite;
    return step;
  }
  // In exact arithmetic P+ is PSD; a negative diagonal entry beyond round-off means the
  // eigendecomposition was too inaccurate for this data, and E itself is the sound answer.
  for (int i = 0; i < n_; ++i) {
    if (shape(i, i) < -kShapeRoundoff * scale_check_ * trace_) {
      center = saved_center_;
      shape = saved_shape_;
      return step;
    }
  }
  step.status = IntersectionStatus::kUpdated;
  step.lambda = q / (1 + q);
  return step;
}

IntersectionResult IntersectEllipsoidalMeasurement(const Ellipsoid& set, const MatRef& c_mat,
                                                   const VecRef& y, const MatRef& r_mat,
                                                   SetCriterion criterion) {
  IntersectionResult result;
  Vec center = set.center();
  Mat shape = set.shape();
  EllipsoidalIntersector intersector(set.dim(), static_cast<int>(c_mat.rows()));
  const IntersectionStep step = intersector.Intersect(center, shape, c_mat, y, r_mat, criterion);
  if (step.status == IntersectionStatus::kNonFinite) {
    throw std::invalid_argument("IntersectEllipsoidalMeasurement: non-finite input");
  }
  result.empty = step.status == IntersectionStatus::kEmpty;
  result.lambda = step.lambda;
  result.exact = step.exact;
  result.set = step.status == IntersectionStatus::kUpdated
                   ? Ellipsoid::Unchecked(std::move(center), std::move(shape))
                   : set;
  return result;
}

IntersectionResult IntersectEllipsoids(const Ellipsoid& first, const Ellipsoid& second,
                                       SetCriterion criterion) {
  if (first.dim() != second.dim()) {
    throw std::invalid_argument("IntersectEllipsoids: dimensions differ");
  }
  // The family is symmetric in the two sets; the measurement role needs a definite shape.
  Eigen::LLT<Mat> llt(second.shape());
  const bool second_definite = llt.info() == Eigen::Success;
  const Ellipsoid& prior = second_definite ? first : second;
  const Ellipsoid& measured = second_definite ? second : first;
  const Mat identity = Mat::Identity(first.dim(), first.dim());
  IntersectionResult result = IntersectEllipsoidalMeasurement(prior, identity, measured.center(),
                                                              measured.shape(), criterion);
  if (!second_definite && !result.exact) result.lambda = 1 - result.lambda;
  return result;
}

}  // namespace bb