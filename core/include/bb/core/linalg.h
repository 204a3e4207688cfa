// Linear-algebra aliases and the numerical tolerances every library shares.
#pragma once

#include <Eigen/Dense>

namespace bb {

using Vec = Eigen::VectorXd;
using Mat = Eigen::MatrixXd;
using VecRef = Eigen::Ref<const Eigen::VectorXd>;
using MatRef = Eigen::Ref<const Eigen::MatrixXd>;

// Relative tolerance for "is this matrix symmetric": |P - P^T|_max <= kSymmetryTol * max(1,
// |P|_max). Shapes read from files are typed by hand with ~1e-12 round-off at most; 1e-9 accepts
// those and still rejects a typo.
inline constexpr double kSymmetryTol = 1e-9;

// Relative tolerance for "is this matrix positive semidefinite": the smallest eigenvalue must be
// >= -kPsdTol * max(1, largest |eigenvalue|). An eigen solver on a symmetric matrix is accurate to
// about n * eps * |P|, so 1e-9 leaves room for n up to ~10^6 while rejecting a genuinely indefinite
// shape.
inline constexpr double kPsdTol = 1e-9;

// True when every entry is finite (no NaN, no infinity).
bool AllFinite(const MatRef& m);

// True when m is square and symmetric within kSymmetryTol (relative, see above).
bool IsSymmetric(const MatRef& m);

// True when m is symmetric and positive semidefinite within kPsdTol (relative, see above).
bool IsSymmetricPsd(const MatRef& m);

// (m + m^T) / 2 in place: removes the asymmetry that round-off adds to updated shapes.
void Symmetrize(Eigen::Ref<Mat> m);

}  // namespace bb
