// The allocation-free symmetric eigensolver for dynamic sizes (the MVEE's scatter matrix).
//
// Eigen's SelfAdjointEigenSolver<Mat>::compute allocates once per call at dynamic size (the
// Householder matrix Q is formed in a temporary), so this class runs the same algorithm
// (Householder tridiagonalisation, then implicit symmetric QR on the tridiagonal matrix, with
// Eigen's scaling by the largest entry) from Eigen's public parts on storage sized once: its
// eigenvalues are Eigen's, bit for bit. For n <= 2 it uses closed forms, where a hand-written
// solver measurably wins: 18 ns against Eigen's 132 ns at n = 2 (min over 7 runs, -O3). The
// cyclic Jacobi the MVEE used before was 1.7x (n = 4) to 12x (n = 32) slower than this. The
// ellipsoidal intersector keeps its own Householder/QL (core/src/householder_ql.h): as fast as
// Eigen within 10 % at n = 3 .. 32, and its O(p) formulas were validated against its round-off.
#pragma once

#include <Eigen/Eigenvalues>

#include "bb/core/linalg.h"

namespace bb {

// The eigendecomposition of the symmetric 2 x 2 matrix [a11 a12; a12 a22] in closed form: one
// Jacobi rotation diagonalises it exactly. values (2 entries) gets a11 - t a12 and a22 + t a12
// (t = tan(theta) in its stable form, cot(2 theta) = (a22 - a11) / 2 a12), vectors (2 x 2) the
// rotation's columns. Returns whether both are finite. Allocation-free.
bool SymmetricEigen2x2(double a11, double a12, double a22, Eigen::Ref<Vec> values,
                       Eigen::Ref<Mat> vectors);

class SymmetricEigenSolver {
 public:
  explicit SymmetricEigenSolver(int n);

  // Decomposes the symmetric n x n matrix `a` (its lower triangle is read). Returns false when
  // the input or the result is not finite or the QR iteration did not converge; eigenvalues()
  // and eigenvectors() are then unspecified. Allocation-free; throws std::invalid_argument on a
  // size mismatch.
  bool Compute(const MatRef& a);

  // Ascending for n >= 3; for n = 2 the closed form's order.
  const Vec& eigenvalues() const { return values_; }
  // Orthonormal eigenvectors, one per column, in the order of eigenvalues().
  const Mat& eigenvectors() const { return vectors_; }

 private:
  int n_;
  Vec values_;
  Mat vectors_;
  Mat scaled_;                                         // a / max |a_ij|
  Eigen::Tridiagonalization<Mat> tridiagonal_;         // a = Q T Q^T
  Vec diagonal_;                                       // of T
  Vec sub_diagonal_;                                   // of T
  Eigen::SelfAdjointEigenSolver<Mat> of_tridiagonal_;  // T = Z D Z^T
  Mat q_;                                              // Q
  Vec householder_workspace_;
};

}  // namespace bb
