// Random matrices for the tests, drawn from a seeded stream so every failure replays: iid normal
// entries, random rotations, and the symmetric PSD factor of a shape.
#pragma once

#include <Eigen/Eigenvalues>
#include <Eigen/QR>

#include "bb/core/linalg.h"
#include "bb/core/random.h"

namespace bb::testing {

// rows x cols iid N(0, 1) entries, drawn column by column.
inline Mat RandomGaussian(Rng& rng, int rows, int cols) {
  Mat m(rows, cols);
  for (int j = 0; j < cols; ++j) {
    for (int i = 0; i < rows; ++i) m(i, j) = StandardNormal(rng);
  }
  return m;
}

// A random n x n orthogonal matrix (the Q of a Gaussian matrix).
inline Mat RandomOrthogonal(Rng& rng, int n) {
  Eigen::HouseholderQR<Mat> qr(RandomGaussian(rng, n, n));
  return qr.householderQ() * Mat::Identity(n, n);
}

// The square factor V sqrt(max(L, 0)) of a symmetric shape V L V^T: F F^T = shape up to
// round-off, one column per eigenvalue (zero columns for the flat directions).
inline Mat SymmetricSquareRoot(const Mat& shape) {
  Eigen::SelfAdjointEigenSolver<Mat> eig(shape);
  return eig.eigenvectors() * eig.eigenvalues().cwiseMax(0.0).cwiseSqrt().asDiagonal();
}

}  // namespace bb::testing
