// Cholesky kernels at small fixed sizes, for the containment check (ContainmentChecker, kFast) and
// the ukf's sigma points: Eigen's LLT and triangular solve spend most of their time at n <= 8 in
// their blocking and call overhead, so these do the same arithmetic, operation for operation,
// unrolled at compile time. The factor and the solve must be Eigen's bit for bit (the distance is a
// published figure): each function names the Eigen 3.4 code it replays, and
// tests/core/containment_test.cc compares the checker's fast and reference algorithms (the latter
// on Eigen's own calls) bit for bit.
//
// Matrices are column-major arrays of N x N doubles; only their lower triangles are read or
// written. The build does not contract a * b + c into a fused multiply-add (no FMA in the target),
// and neither does Eigen's packet arithmetic then, so a product and a sum round separately here as
// they do there.
#pragma once

#include <algorithm>
#include <cmath>

namespace bb::small_kernels {

// The largest N with a fixed-size kernel. The replay holds for N <= 4 in every build (portable
// SSE2, x86-64-v3 AVX2 and native AVX-512, each checked bit for bit by the test). Above that
// Eigen's products take instruction-set dependent paths (wider packets, other column blocking):
// measured, the kernels already differ in the last bits at N = 5 to 8 with AVX2 and at N = 5 with
// AVX-512, so larger N use Eigen's own calls. (The triangular solve replays Eigen's first panel
// only, EIGEN_TUNE_TRIANGULAR_PANEL_WIDTH = 8: N may never exceed 8.)
inline constexpr int kSmallDim = 4;

// LLT<MatrixXd, Lower>::compute for N < 32 (llt_inplace<double, Lower>::unblocked): for column k,
// x = a_kk - (l_k0^2 + l_k1^2 + ...) summed left to right (A10.squaredNorm(), a strided row: no
// vectorisation); l_kk = sqrt(x), failing where x <= 0; then l_ik = (a_ik - c_i) / l_kk with c_i =
// ((0 + l_i0 l_k0) + l_i1 l_k1) + ... (the matrix-vector product A21 -= A20 A10^T: each entry
// accumulated from zero over the columns in order, then subtracted; one remaining row takes the
// dot-product path, the same sum). False where LLT reports NumericalIssue.
template <int N>
bool SmallCholesky(const double* a, double* l) {
  for (int k = 0; k < N; ++k) {
    double x = a[k + k * N];
    if (k > 0) {
      double squares = l[k] * l[k];
      for (int j = 1; j < k; ++j) squares += l[k + j * N] * l[k + j * N];
      x -= squares;
    }
    if (x <= 0) return false;
    x = std::sqrt(x);
    l[k + k * N] = x;
    for (int i = k + 1; i < N; ++i) {
      double value = a[i + k * N];
      if (k > 0) {
        double c = 0;
        for (int j = 0; j < k; ++j) c += l[i + j * N] * l[k + j * N];
        value -= c;
      }
      l[i + k * N] = value / x;
    }
  }
  return true;
}

// llt.matrixL().solveInPlace(v) for N <= 8 (triangular_solve_vector<..., OnTheLeft, Lower,
// ColMajor>, one panel): for i in order, where v_i != 0, v_i /= l_ii and v_r -= v_i l_ri below it.
template <int N>
void SmallForwardSolve(const double* l, double* v) {
  static_assert(N <= kSmallDim);
  for (int i = 0; i < N; ++i) {
    if (v[i] != 0) {
      v[i] /= l[i + i * N];
      for (int r = i + 1; r < N; ++r) v[r] -= v[i] * l[r + i * N];
    }
  }
}

// ||L^-1||_1 ||L^-1||_inf for the lower triangular L, L^-1 formed in `inverse` column by column
// (the reciprocals of the diagonal first, then only products): a bound, so its rounding needs no
// replay (ContainmentChecker::Factor says why it suffices). Not finite when the inverse overflows.
template <int N>
double SmallInverseFactorBound(const double* l, double* inverse) {
  for (int i = 0; i < N; ++i) inverse[i + i * N] = 1 / l[i + i * N];
  for (int j = 0; j < N; ++j) {
    for (int i = j + 1; i < N; ++i) {
      double sum = 0;
      for (int k = j; k < i; ++k) sum += l[i + k * N] * inverse[k + j * N];
      inverse[i + j * N] = -sum * inverse[i + i * N];
    }
  }
  double norm_1 = 0, norm_inf = 0;
  for (int j = 0; j < N; ++j) {
    double col = 0, row = 0;
    for (int i = j; i < N; ++i) col += std::abs(inverse[i + j * N]);
    for (int k = 0; k <= j; ++k) row += std::abs(inverse[j + k * N]);
    norm_1 = std::max(norm_1, col);
    norm_inf = std::max(norm_inf, row);
  }
  return norm_1 * norm_inf;
}

// The largest absolute column sum of the symmetric matrix whose lower triangle `a` holds
// (||A||_1), in any order: it enters only the bound's test.
template <int N>
double SmallSymmetricL1Norm(const double* a) {
  double norm = 0;
  for (int c = 0; c < N; ++c) {
    double sum = 0;
    for (int i = c; i < N; ++i) sum += std::abs(a[i + c * N]);
    for (int j = 0; j < c; ++j) sum += std::abs(a[c + j * N]);
    norm = std::max(norm, sum);
  }
  return norm;
}

}  // namespace bb::small_kernels
