// The hand-written symmetric eigensolver of the ellipsoidal intersector (Householder + QL)
// (intersection.h). Internal to bb_core. Kept beside SymmetricEigenSolver (symmetric_eigen.h):
// with Eigen's QR in its place the intersector's O(p) trace formula moved by up to 10 % on
// rank-deficient S (p > n, round-off eigenvalues), which sbm_update_test's
// NeverTighterThanTheIntersection catches; its speed is Eigen's within 10 % (see
// symmetric_eigen.h).
#pragma once

#include "bb/core/linalg.h"

namespace bb::intersection_internal {

// Symmetric eigendecomposition in place, without allocation: on entry v holds a symmetric
// matrix, on exit its eigenvectors (columns) and d its eigenvalues. e is a workspace of the same
// size as d. Householder tridiagonalisation and the implicit QL algorithm (tred2 / tql2 of
// EISPACK, as in the public-domain JAMA library). Returns false if QL did not converge.
bool SymmetricEigen(Eigen::Ref<Mat> v, Eigen::Ref<Vec> d, Eigen::Ref<Vec> e);

}  // namespace bb::intersection_internal
