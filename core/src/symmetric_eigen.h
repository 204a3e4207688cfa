// A symmetric eigensolver that does not allocate, for the ellipsoidal intersector's hot path
// (intersection.h). Internal to bb_core.
#pragma once

#include "bb/core/linalg.h"

namespace bb::intersection_internal {

// Symmetric eigendecomposition in place, without allocation: on entry v holds a symmetric
// matrix, on exit its eigenvectors (columns) and d its eigenvalues. e is a workspace of the same
// size as d. Householder tridiagonalisation and the implicit QL algorithm (tred2 / tql2 of
// EISPACK, as in the public-domain JAMA library). Returns false if QL did not converge.
bool SymmetricEigen(Eigen::Ref<Mat> v, Eigen::Ref<Vec> d, Eigen::Ref<Vec> e);

}  // namespace bb::intersection_internal
