#include "bb/core/containment.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "bb/core/small_cholesky.h"

namespace bb {
namespace {

using small_kernels::kSmallDim;

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Above this reciprocal condition number (LLT estimate, accurate within a small factor) the shape
// is comfortably full rank (l_min / l_max >> kRankTol), so the Cholesky path gives the same answer
// as the eigendecomposition, for O(n^3 / 3) instead of ~9 n^3.
constexpr double kCholeskyRcond = 1e-8;

// The sufficient test for a reciprocal condition estimate above kCholeskyRcond (Factor): a
// diagonal dominance of at least kDominanceRatio relative to the largest column sum, for shapes
// of dimension at most kDominanceMaxDim.
constexpr double kDominanceRatio = 100 * kCholeskyRcond;
constexpr Eigen::Index kDominanceMaxDim = 100;

// The bound on ||A^-1||_1 from the inverse of the Cholesky factor (Factor) costs O(n^3 / 6), the
// condition estimate about twelve triangular solves, O(12 n^2) with a fixed cost per solve that
// dominates at small n: the bound goes first up to this dimension.
constexpr Eigen::Index kInverseBoundMaxDim = 16;

// What the fixed-size kernels made of a small shape (Factor).
enum class SmallFactorOutcome {
  kFailed,     // the Cholesky factorisation failed, as Eigen's LLT fails
  kProven,     // factored, and the bound proves it comfortably full rank
  kUndecided,  // factored, but the bound does not decide: the reference path runs
};

template <int N>
SmallFactorOutcome SmallFactor(const double* shape, double* factor, double* inverse) {
  using namespace small_kernels;
  if (!SmallCholesky<N>(shape, factor)) return SmallFactorOutcome::kFailed;
  const double bound = SmallInverseFactorBound<N>(factor, inverse) * SmallSymmetricL1Norm<N>(shape);
  return kDominanceRatio * bound <= 1 ? SmallFactorOutcome::kProven
                                      : SmallFactorOutcome::kUndecided;
}

// SmallFactor<n> and SmallForwardSolve<n> for 1 <= n <= kSmallDim.
SmallFactorOutcome SmallFactorAt(int n, const double* shape, double* factor, double* inverse) {
  switch (n) {
    case 1:
      return SmallFactor<1>(shape, factor, inverse);
    case 2:
      return SmallFactor<2>(shape, factor, inverse);
    case 3:
      return SmallFactor<3>(shape, factor, inverse);
    default:
      return SmallFactor<kSmallDim>(shape, factor, inverse);
  }
}

void SmallForwardSolveAt(int n, const double* factor, double* v) {
  using namespace small_kernels;
  switch (n) {
    case 1:
      return SmallForwardSolve<1>(factor, v);
    case 2:
      return SmallForwardSolve<2>(factor, v);
    case 3:
      return SmallForwardSolve<3>(factor, v);
    default:
      return SmallForwardSolve<kSmallDim>(factor, v);
  }
}

// Bisection on the secular equation stops when the bracket cannot shrink any more (adjacent
// doubles): from [0, hi] that takes at most ~1100 halvings. The cap only guards the loop.
constexpr int kMaxBisections = 2200;

// Eigen's SelfAdjointEigenSolver gives up after this many QR sweeps per dimension
// (SelfAdjointEigenSolver::m_maxIterations); the replica below must stop where it stops.
constexpr int kEigenMaxIterations = 30;

// gamma_{n+2} = (n + 2) u / (1 - (n + 2) u) for points of n entries.
double Gamma(Eigen::Index n) { return RoundoffGamma(static_cast<int>(n) + 2); }

// r = 4 gamma_{n+2} |m| for the magnitudes m_i = max(|c_i|, |x_i|), stored (n entries): the
// stable norm of a stored vector, which is what Eigen computes for the expression too (it
// evaluates it into a temporary first).
double ResolutionOf(const Vec& magnitudes) {
  // stableNorm: the magnitudes may be near the largest double, whose squares overflow.
  return 4 * Gamma(magnitudes.size()) * magnitudes.stableNorm();
}

// Whether the Euclidean distance from z to E(0, diag(w)) is at most r, w_i >= 0 the widened
// effective eigenvalues (0: a flat direction without extent, whose component counts in full).
// The nearest point is y_i = w_i z_i / (w_i + mu) with mu >= 0 the root of the secular equation
// phi(mu) = sum w_i z_i^2 / (w_i + mu)^2 = 1 (mu = 0 when the range part of z is already inside).
// phi decreases and the distance D(mu) = |z - y(mu)| increases in mu, so a bracket
// phi(lo) >= 1 >= phi(hi) gives D(lo) <= D* <= D(hi): bisection stops as soon as the bracket
// decides the comparison with r, or when it cannot shrink any more (then D at its midpoint does).
bool WithinDistance(const VecRef& z, const VecRef& w, double r) {
  double inside = 0, fixed_sq = 0, z_range_sq = 0, w_max = 0;
  for (Eigen::Index i = 0; i < z.size(); ++i) {
    if (w(i) > 0) {
      inside += z(i) * z(i) / w(i);
      z_range_sq += z(i) * z(i);
      w_max = std::max(w_max, w(i));
    } else {
      fixed_sq += z(i) * z(i);
    }
  }
  const double r_sq = r * r;
  if (inside <= 1) return fixed_sq <= r_sq;
  auto phi = [&](double mu) {
    double sum = 0;
    for (Eigen::Index i = 0; i < z.size(); ++i) {
      if (w(i) > 0) {
        const double q = z(i) / (w(i) + mu);
        sum += w(i) * q * q;
      }
    }
    return sum;
  };
  auto distance_sq = [&](double mu) {
    double sum = fixed_sq;
    for (Eigen::Index i = 0; i < z.size(); ++i) {
      if (w(i) > 0) {
        const double q = mu * z(i) / (w(i) + mu);
        sum += q * q;
      }
    }
    return sum;
  };
  // phi(mu) <= w_max |z|^2 / mu^2, so mu = sqrt(w_max) |z| gives phi <= 1 (doubled if round-off
  // says otherwise).
  double lo = 0;
  double hi = std::sqrt(w_max) * std::sqrt(z_range_sq);
  for (int i = 0; i < 64 && phi(hi) > 1; ++i) hi *= 2;
  for (int i = 0; i < kMaxBisections; ++i) {
    if (distance_sq(hi) <= r_sq) return true;
    if (distance_sq(lo) > r_sq) return false;
    const double mid = 0.5 * (lo + hi);
    if (mid <= lo || mid >= hi) break;
    (phi(mid) >= 1 ? lo : hi) = mid;
  }
  return distance_sq(0.5 * (lo + hi)) <= r_sq;
}

}  // namespace

ContainmentChecker::ContainmentChecker(int dim, ContainmentAlgorithm algorithm)
    : algorithm_(algorithm) {
  if (dim < 0) throw std::invalid_argument("ContainmentChecker: negative dimension");
  Resize(dim);
}

void ContainmentChecker::Resize(int dim) {
  dim_ = dim;
  const Eigen::Index n = dim;
  const Eigen::Index below = n > 1 ? n - 1 : 0;
  offset_.resize(n);
  shape_.setZero(n, n);
  magnitudes_.resize(n);
  // Factoring a matrix of the size sizes the factor's storage (assigning a new LLT would copy its
  // uninitialised status).
  llt_.compute(Mat::Identity(n, n));
  factor_.setZero(n, n);
  inverse_.setZero(n, n);
  w_.resize(n);
  g_.resize(n);
  estimate_.resize(n);
  sign_.resize(n);
  old_sign_.resize(n);
  vectors_.resize(n, n);
  lambda_.resize(n);
  sub_diagonal_.resize(below);
  householder_coeffs_.resize(below);
  householder_workspace_.resize(n);
  z_.resize(n);
  off_range_.resize(n);
  widened_.resize(n);
}

// The offset and the shape divided by a common scale s (and r with them): every entry of the
// offset and every diagonal entry of the shape is then at most 1 in magnitude, so products,
// squares and the factorisations below cannot overflow, and the largest of them is ~1, so nothing
// relevant underflows either. Distances are invariant under the scaling. s = 0 means x == c and
// P == 0: the point set containing x.
//
// Only the lower triangle of the scaled shape is formed: it is all that the factorisations, the
// column sums, the diagonal and the trace below read (LLT and the eigensolver read the lower
// triangle; the upper one stays as Resize zeroed it). The resolution r / s is formed only when a
// decision needs it (ScaledResolution).
bool ContainmentChecker::Scale(const Ellipsoid& set, const VecRef& x) {
  // x - c can overflow for finite x and c of opposite signs near the largest double: then the
  // problem is halved first (offset / 2, shape / 4), which changes no distance.
  double half = 1;
  offset_ = x - set.center();
  if (!offset_.allFinite()) {
    half = 0.5;
    offset_ = 0.5 * x - 0.5 * set.center();
  }
  const Mat& shape = set.shape();
  const double max_diagonal = std::max(0.0, shape.diagonal().maxCoeff());
  const double s = std::max(offset_.lpNorm<Eigen::Infinity>(), half * std::sqrt(max_diagonal));
  if (s == 0) return false;
  offset_ /= s;
  // (P / s) / s rather than P / s^2: s^2 may overflow or underflow where neither quotient does.
  const Eigen::Index n = dim_;
  const double quarter = half * half;
  for (Eigen::Index j = 0; j < n; ++j) {
    for (Eigen::Index i = j; i < n; ++i) {
      shape_(i, j) = (shape(i, j) / s) / s;
      if (half != 1) shape_(i, j) *= quarter;
    }
  }
  magnitudes_ = set.center().cwiseAbs().cwiseMax(x.cwiseAbs());
  scale_ = s;
  half_ = half;
  resolution_known_ = false;
  return true;
}

// r / s in the units of the scaled problem, formed on first use after Scale.
double ContainmentChecker::ScaledResolution() {
  if (!resolution_known_) {
    resolution_ = half_ * (ResolutionOf(magnitudes_) / scale_);
    resolution_known_ = true;
  }
  return resolution_;
}

// An upper bound on ScaledResolution() without the stable norm: |m|_2 <= sqrt(n) max_i m_i, and
// the factor 1 + 1e-6 covers the rounding of both computations (a few ulps each). Not finite
// when the quotient overflows (the caller then forms the resolution itself).
double ContainmentChecker::ScaledResolutionBound() const {
  const Eigen::Index n = magnitudes_.size();
  const double norm_bound = std::sqrt(static_cast<double>(n)) * magnitudes_.maxCoeff();
  return half_ * ((4 * Gamma(n) * norm_bound * (1 + 1e-6)) / scale_);
}

// Above kCholeskyRcond (LLT's estimate) the shape is comfortably full rank. The largest absolute
// column sum is taken as LLT::compute takes it, for the estimate.
//
// The estimate costs about six pairs of triangular solves, two thirds of a whole check at n = 2,
// so a sufficient test comes first, whose answer is the estimate's. LLT factors A, the symmetric
// matrix of the shape's lower triangle, and its column sums are those of A. When A is strictly
// diagonally dominant, delta = min_i (a_ii - sum_{j != i} |a_ij|) > 0, then ||A^-1||_1 =
// ||A^-1||_inf <= 1 / delta (Varah's bound). Every candidate of the estimate of ||A^-1||_1 is
// ||x||_1 / ||b||_1 for a computed solve x of A x = b, which is backward stable, so the estimate
// is at most ||A^-1||_1 (1 + e) with e of order n^3 u cond(A), and the estimated reciprocal
// condition number is at least (delta / ||A||_1) (1 - e) up to the rounding of the norm. With
// delta >= kDominanceRatio ||A||_1 (a hundred times the cut) and n <= kDominanceMaxDim, cond(A)
// <= n / kDominanceRatio and e < 1e-3: the estimate is certainly above kCholeskyRcond, and the
// computed delta (2 a_ii less the column sum, within n u ||A||_1 of the exact one) does not
// change that.
//
// The second sufficient test (InverseFactorBound) holds for any shape the factor proves well
// conditioned, dominant or not: with L the computed factor, ||A^-1||_1 <= ||L^-T||_1 ||L^-1||_1 =
// ||L^-1||_inf ||L^-1||_1 =: U, up to the rounding of the factor (L L^T = A + dA with |dA| of
// order n^2 u |A|) and of the inverse (relative errors of order n u cond(L)), which for cond(A)
// <= n / kDominanceRatio are below 1e-9. So U ||A||_1 <= 1 / kDominanceRatio gives, exactly as
// the dominance does, an estimate above kDominanceRatio (1 - 1e-3), far above kCholeskyRcond. U
// overestimates ||A^-1||_1 by at most a factor n (both norms of L^-1 are within sqrt(n) of its
// 2-norm, whose square is ||A^-1||_2 <= ||A^-1||_1), so the test passes for every shape with
// cond_1(A) <= 1 / (n kDominanceRatio): the estimate decides only the shapes near the cut.
// Otherwise the estimate decides.
//
// kFast at n <= kSmallDim factors with the fixed-size kernels (small_cholesky.h, Eigen's
// arithmetic replayed) into factor_ and tries the bound on it; only when the bound does not decide
// does the reference path below run (Eigen's LLT, the dominance, the estimate). The other paths
// of Check that need Eigen's factor (the hyperplane bound) compute it then (FactorForSolves).
bool ContainmentChecker::Factor() {
  small_factor_ = false;
  if (algorithm_ == ContainmentAlgorithm::kFast && dim_ <= kSmallDim) {
    switch (SmallFactorAt(dim_, shape_.data(), factor_.data(), inverse_.data())) {
      case SmallFactorOutcome::kFailed:
        return false;
      case SmallFactorOutcome::kProven:
        small_factor_ = true;
        return true;
      case SmallFactorOutcome::kUndecided:
        break;
    }
  }
  const Eigen::Index n = dim_;
  l1_norm_ = 0;
  double dominance = kInf;
  for (Eigen::Index col = 0; col < n; ++col) {
    const double abs_col_sum =
        shape_.col(col).tail(n - col).lpNorm<1>() + shape_.row(col).head(col).lpNorm<1>();
    if (abs_col_sum > l1_norm_) l1_norm_ = abs_col_sum;
    dominance = std::min(dominance, 2 * shape_(col, col) - abs_col_sum);
  }
  llt_.compute(shape_);
  if (llt_.info() != Eigen::Success) return false;
  if (n <= kDominanceMaxDim && dominance > 0 && dominance >= kDominanceRatio * l1_norm_) {
    return true;
  }
  if (algorithm_ == ContainmentAlgorithm::kFast && n <= kInverseBoundMaxDim &&
      kDominanceRatio * InverseFactorBound() * l1_norm_ <= 1) {
    return true;
  }
  return Rcond() > kCholeskyRcond;
}

// w_ = L^-1 offset_ with the factor Factor() made.
void ContainmentChecker::WhitenOffset() {
  w_ = offset_;
  if (small_factor_) {
    SmallForwardSolveAt(dim_, factor_.data(), w_.data());
  } else {
    llt_.matrixL().solveInPlace(w_);
  }
}

// llt_ for the solves the kernels do not replay: computed from the shape when the kernels made the
// factor (the same factor, bit for bit).
const Eigen::LLT<Mat>& ContainmentChecker::FactorForSolves() {
  if (small_factor_) {
    llt_.compute(shape_);
    small_factor_ = false;
  }
  return llt_;
}

// U = ||L^-1||_inf ||L^-1||_1 for the factor L of llt_ (see Factor), L^-1 formed column by column
// by forward substitution in inverse_. Not finite when the inverse overflows (then the estimate
// decides).
double ContainmentChecker::InverseFactorBound() {
  const Eigen::Index n = dim_;
  const Mat& l = llt_.matrixLLT();  // L in the lower triangle
  // The reciprocals of the diagonal first: independent divisions, then only products.
  for (Eigen::Index i = 0; i < n; ++i) inverse_(i, i) = 1 / l(i, i);
  for (Eigen::Index j = 0; j < n; ++j) {
    for (Eigen::Index i = j + 1; i < n; ++i) {
      double sum = 0;
      for (Eigen::Index k = j; k < i; ++k) sum += l(i, k) * inverse_(k, j);
      inverse_(i, j) = -sum * inverse_(i, i);
    }
  }
  double norm_1 = 0, norm_inf = 0;
  for (Eigen::Index j = 0; j < n; ++j) {
    double col = 0, row = 0;
    for (Eigen::Index i = j; i < n; ++i) col += std::abs(inverse_(i, j));
    for (Eigen::Index k = 0; k <= j; ++k) row += std::abs(inverse_(j, k));
    norm_1 = std::max(norm_1, col);
    norm_inf = std::max(norm_inf, row);
  }
  return norm_1 * norm_inf;
}

// LLT::rcond() (Eigen's rcond_estimate_helper and rcond_invmatrix_L1_norm_estimate, Hager's
// method as Higham refines it), operation for operation on the workspace: Eigen's version
// allocates its vectors on every call.
double ContainmentChecker::Rcond() {
  const Eigen::Index n = dim_;
  if (n == 0) return std::numeric_limits<double>::infinity();
  if (l1_norm_ == 0) return 0;
  if (n == 1) return 1;
  // An estimate of |P^-1|_1 from a few solves.
  Vec& v = estimate_;
  v.setConstant(1.0 / static_cast<double>(n));
  llt_.solveInPlace(v);
  double lower_bound = v.lpNorm<1>();
  double old_lower_bound = lower_bound;
  Eigen::Index v_max_abs_index = -1;
  Eigen::Index old_v_max_abs_index = v_max_abs_index;
  for (int k = 0; k < 4; ++k) {
    for (Eigen::Index i = 0; i < n; ++i) sign_(i) = v(i) < 0 ? -1.0 : 1.0;
    if (k > 0 && sign_ == old_sign_) break;
    v = sign_;
    llt_.solveInPlace(v);
    v.cwiseAbs().maxCoeff(&v_max_abs_index);
    if (v_max_abs_index == old_v_max_abs_index) break;
    v.setZero();
    v(v_max_abs_index) = 1;
    llt_.solveInPlace(v);  // v = P^-1 e_j
    lower_bound = v.lpNorm<1>();
    if (lower_bound <= old_lower_bound) break;
    old_sign_ = sign_;
    old_v_max_abs_index = v_max_abs_index;
    old_lower_bound = lower_bound;
  }
  double alternating_sign = 1;
  for (Eigen::Index i = 0; i < n; ++i) {
    v(i) = alternating_sign * (1 + (static_cast<double>(i) / static_cast<double>(n - 1)));
    alternating_sign = -alternating_sign;
  }
  llt_.solveInPlace(v);
  const double alternate_lower_bound = (2 * v.lpNorm<1>()) / (3 * static_cast<double>(n));
  const double inverse_norm = std::max(lower_bound, alternate_lower_bound);
  return inverse_norm == 0 ? 0 : (1 / inverse_norm) / l1_norm_;
}

// SelfAdjointEigenSolver<Mat>::compute of the scaled shape, step for step on the workspace
// (Eigen's forms the eigenvectors with a temporary): scale by the largest entry of the lower
// triangle, tridiagonalise in place, form Q in place, then implicit symmetric QR, which sorts the
// eigenvalues ascending. lambda_ gets the eigenvalues, vectors_ the eigenvectors when `vectors`.
bool ContainmentChecker::Eigendecompose(bool vectors) {
  const Eigen::Index n = dim_;
  if (n == 1) {
    lambda_(0) = shape_(0, 0);
    vectors_(0, 0) = 1;
    return true;
  }
  vectors_ = shape_.triangularView<Eigen::Lower>();
  double scale = vectors_.cwiseAbs().maxCoeff();
  if (scale == 0) scale = 1;
  vectors_.triangularView<Eigen::Lower>() /= scale;
  Eigen::internal::tridiagonalization_inplace(vectors_, householder_coeffs_);
  lambda_ = vectors_.diagonal();
  sub_diagonal_ = vectors_.diagonal<-1>();
  if (vectors) {
    Eigen::HouseholderSequence<Mat, Vec>(vectors_, householder_coeffs_)
        .setLength(n - 1)
        .setShift(1)
        .evalTo(vectors_, householder_workspace_);
  }
  const Eigen::ComputationInfo info = Eigen::internal::computeFromTridiagonal_impl(
      lambda_, sub_diagonal_, kEigenMaxIterations, vectors, vectors_);
  lambda_ *= scale;
  return info == Eigen::Success;
}

// The eigendecomposition of the scaled shape with the rank tolerance applied: eigenvalues at or
// below kRankTol l_max (round-off negatives included) are raised to that cut, which is 0 for a
// zero shape (a point); z_ = V^T offset.
bool ContainmentChecker::Decompose() {
  if (!Eigendecompose(true)) return false;
  cut_ = kRankTol * std::max(0.0, lambda_.maxCoeff());
  for (Eigen::Index i = 0; i < lambda_.size(); ++i) {
    if (!(lambda_(i) > cut_ && lambda_(i) > 0)) lambda_(i) = cut_;
  }
  z_.noalias() = vectors_.transpose() * offset_;
  return true;
}

// The plain distance from the eigen form: the range part z_i^2 / l_i plus the flat part
// |z_off|^2 / cut, +infinity when the flat part alone exceeds 1 (or the cut is 0).
double ContainmentChecker::EigenDistance() {
  double distance = 0;
  off_range_.setZero();
  for (Eigen::Index i = 0; i < z_.size(); ++i) {
    if (lambda_(i) > cut_) {  // flat directions were raised to the cut exactly
      distance += z_(i) * z_(i) / lambda_(i);
    } else {
      off_range_(i) = z_(i);
    }
  }
  const double off_range = off_range_.stableNorm();
  if (off_range == 0) return distance;
  if (cut_ == 0) return kInf;
  const double ratio_sq = (off_range * off_range) / cut_;
  return ratio_sq > 1 ? kInf : distance + ratio_sq;
}

// A point inside the widened set or within r of it: contained when the set is resolvable (its
// largest semi-axis clearly above r), unresolved otherwise. Below the resolution the computed
// offset is mostly the rounding of where the set and the truth are, so even a point that came out
// inside proves nothing (a Kalman filter whose 1e-4 set sits at 1e20 has c = y = x exactly).
// `have_form`: lambda_ holds the effective eigenvalues already.
Containment ContainmentChecker::Resolvability(bool have_form) {
  const double widen = 1 + kContainmentTol;
  // max diag P <= l_max: a cheap lower bound first, against a bound on r first (the same
  // decision whenever it decides: the bound is at least r).
  const double max_diagonal = std::max(0.0, shape_.diagonal().maxCoeff());
  const double semi_axis_bound = std::sqrt(widen * max_diagonal);
  if (algorithm_ == ContainmentAlgorithm::kFast &&
      semi_axis_bound > kResolvableRatio * ScaledResolutionBound()) {
    return Containment::kContained;
  }
  const double threshold = kResolvableRatio * ScaledResolution();
  if (semi_axis_bound > threshold) return Containment::kContained;
  double l_max = 0;
  if (have_form) {
    l_max = lambda_.maxCoeff();
  } else {
    if (!Eigendecompose(false)) return Containment::kUnresolved;
    l_max = std::max(0.0, lambda_.maxCoeff());
  }
  return std::sqrt(widen * l_max) > threshold ? Containment::kContained : Containment::kUnresolved;
}

double ContainmentChecker::ScaledDistance(bool cholesky) {
  if (cholesky) {
    WhitenOffset();
    return w_.squaredNorm();
  }
  return Decompose() ? EigenDistance() : kNaN;
}

double ContainmentChecker::NormalizedDistance(const Ellipsoid& set, const VecRef& x) {
  if (x.size() != set.dim()) {
    throw std::invalid_argument("Ellipsoid::NormalizedDistance: point has the wrong size");
  }
  if (set.dim() == 0) return 0;
  if (!x.allFinite() || !set.center().allFinite() || !set.shape().allFinite()) return kNaN;
  if (set.dim() != dim_) Resize(set.dim());
  if (!Scale(set, x)) return 0;
  return ScaledDistance(Factor());
}

ContainmentCheck ContainmentChecker::Check(const Ellipsoid& set, const VecRef& x) {
  if (x.size() != set.dim()) {
    throw std::invalid_argument(
        fmt::format("CheckContainment: the point has {} entries, the set {}", x.size(), set.dim()));
  }
  ContainmentCheck out;
  if (set.dim() == 0) return out;
  if (!x.allFinite() || !set.center().allFinite() || !set.shape().allFinite()) {
    return {Containment::kUnresolved, kNaN};
  }
  if (set.dim() != dim_) Resize(set.dim());
  if (!Scale(set, x)) return out;
  const double widen = 1 + kContainmentTol;

  // Fast path: a comfortably full-rank shape.
  double distance = kNaN;
  const bool cholesky = Factor();
  if (cholesky) {
    WhitenOffset();
    distance = w_.squaredNorm();
    if (distance <= widen) return {Resolvability(false), distance};
    // Sound bounds on the Euclidean distance D from x to E' = E(c, widen P) (scaled units).
    const double norm = offset_.norm();
    if (std::isfinite(distance)) {
      // The radial point c + (x - c) / sqrt(distance / widen) lies on E': D <= |x - c| (1 -
      // 1 / sqrt(distance / widen)).
      const double upper = norm * (1 - std::sqrt(widen / distance));
      if (upper <= ScaledResolution()) return {Resolvability(false), distance};
      // The hyperplane with normal g = P^-1 (x - c) separates x from E': D >= (g^T (x - c) -
      // h_E'(g)) / |g| = sqrt(d) (sqrt(d) - sqrt(widen)) / |g|.
      g_ = w_;
      FactorForSolves().matrixL().transpose().solveInPlace(g_);
      const double lower =
          std::sqrt(distance) * (std::sqrt(distance) - std::sqrt(widen)) / g_.norm();
      if (lower > ScaledResolution()) return {Containment::kMissed, distance};
    }
    // E' lies in the ball of radius sqrt(widen l_max) <= sqrt(widen tr P) around c.
    if (norm - std::sqrt(widen * shape_.trace()) > ScaledResolution()) {
      return {Containment::kMissed, distance};
    }
  }
  if (!Decompose()) return {Containment::kUnresolved, kNaN};
  if (!cholesky) {
    distance = EigenDistance();
    if (distance <= widen) return {Resolvability(true), distance};
  }
  if (std::isnan(distance)) return {Containment::kUnresolved, distance};
  widened_ = widen * lambda_;
  if (!WithinDistance(z_, widened_, ScaledResolution())) return {Containment::kMissed, distance};
  return {Resolvability(true), distance};
}

namespace {

// The free functions' workspace: one per thread, resized when the dimension changes. Its results
// do not depend on what it checked before, so sharing it between callers is invisible to them.
ContainmentChecker& ThreadChecker() {
  thread_local ContainmentChecker checker(0);
  return checker;
}

}  // namespace

// Defined here rather than in ellipsoid.cc: the distance shares its scaling with the verdict.
double Ellipsoid::NormalizedDistance(const VecRef& x) const {
  return ThreadChecker().NormalizedDistance(*this, x);
}

bool Ellipsoid::Contains(const VecRef& x) const {
  return CheckContainment(*this, x).verdict == Containment::kContained;
}

std::string_view ToString(Containment verdict) {
  switch (verdict) {
    case Containment::kContained:
      return "contained";
    case Containment::kMissed:
      return "missed";
    case Containment::kUnresolved:
      return "unresolved";
  }
  return "unknown";
}

double PositionResolution(const VecRef& center, const VecRef& x) {
  if (center.size() != x.size()) {
    throw std::invalid_argument("PositionResolution: the point and the centre differ in size");
  }
  const Vec magnitudes = center.cwiseAbs().cwiseMax(x.cwiseAbs());
  return ResolutionOf(magnitudes);
}

bool WithinDistanceOfAxisEllipsoid(const VecRef& z, const VecRef& w, double r) {
  if (z.size() != w.size()) {
    throw std::invalid_argument(
        "WithinDistanceOfAxisEllipsoid: the point and the semi-axes differ in size");
  }
  return WithinDistance(z, w, r);
}

ContainmentCheck CheckContainment(const Ellipsoid& set, const VecRef& x) {
  return ThreadChecker().Check(set, x);
}

}  // namespace bb
