// Ellipsoids E(c, P) = {c + P^{1/2} z : |z| <= 1} with a symmetric positive semidefinite shape P.
//
// For a nonsingular P this is {x : (x - c)^T P^-1 (x - c) <= 1}; a singular P gives a flat
// (degenerate) ellipsoid inside the affine set c + range(P), which is how segments and boxes enter
// Minkowski sums (SEED-NOTES item 1).
#pragma once

#include <limits>

#include "bb/core/linalg.h"

namespace bb {

class Box;

// Containment slack: x is contained when NormalizedDistance(x) <= 1 + kContainmentTol. Set
// operations are evaluated in double precision with O(n) operations per entry; the distance of a
// point exactly on the boundary comes out as 1 +- a few hundred ulps for n <= 64, well below 1e-9.
// Points that a sound bound misses by a real margin are off by far more.
inline constexpr double kContainmentTol = 1e-9;

// Relative rank tolerance for degenerate shapes: eigenvalues of P below kRankTol * max eigenvalue
// are treated as zero (the direction is outside range(P)).
inline constexpr double kRankTol = 1e-12;

// Position resolution of NormalizedDistance, relative to max(|c|, |x|). Points and centres come
// out of sums and products with a round-off of up to ~1e-13 |x| (450 ulps). For a set whose
// semi-axis h is not much larger than that (a tangent intersection, an exact measurement, a
// point), such an error alone would move the distance of a boundary point by ~2e-13 |x| / h,
// i.e. far beyond kContainmentTol. NormalizedDistance therefore measures with P + D^2 I,
// D = kPositionResolution max(|c|, |x|): by Cauchy-Schwarz a point within e of the set then has a
// distance <= 1 + (e / D)^2, below 1 + 1e-9 for e <= 3e-13 |x|; the distance of a boundary point
// of a set with semi-axes h changes by a relative (D / h)^2 at most (1e-8 for h = 1e-4 |x|).
inline constexpr double kPositionResolution = 1e-8;

class Ellipsoid {
 public:
  Ellipsoid() = default;
  // The point {0} in R^n (zero shape).
  explicit Ellipsoid(int n) : center_(Vec::Zero(n)), shape_(Mat::Zero(n, n)) {}
  // Checks sizes, finiteness, symmetry and positive semidefiniteness (kSymmetryTol, kPsdTol);
  // throws std::invalid_argument naming the failed check. The stored shape is symmetrised.
  Ellipsoid(Vec center, Mat shape);
  // No checks: for estimator code that maintains the invariants itself.
  static Ellipsoid Unchecked(Vec center, Mat shape);
  // The ball of radius r around c.
  static Ellipsoid Ball(const VecRef& center, double radius);

  int dim() const { return static_cast<int>(center_.size()); }
  const Vec& center() const { return center_; }
  const Mat& shape() const { return shape_; }
  // Mutable access for in-place updates; the caller keeps P symmetric PSD.
  Vec& mutable_center() { return center_; }
  Mat& mutable_shape() { return shape_; }

  // tr P: the sum of squared semi-axes.
  double Trace() const { return shape_.trace(); }
  // log vol = log(unit-ball volume in R^n) + 1/2 log det P; -infinity for a degenerate shape.
  double LogVolume() const;
  // h(d) = max_{x in E} d^T x = d^T c + sqrt(d^T P d).
  double Support(const VecRef& direction) const;
  // (x - c)^T P^+ (x - c) with the pseudo-inverse on range(P); +infinity when x - c has a
  // component outside range(P) larger than the rank tolerance allows. 1 on the boundary.
  // Precisely: with D = kPositionResolution max(|c|, |x|) and the eigenvalues l_i of P, the sum of
  // z_i^2 / (l_i + D^2) over the range (l_i > kRankTol l_max), plus |z_off|^2 / (kRankTol l_max +
  // D^2) for the off-range part z_off, which gives +infinity when that term exceeds 1 (the point is
  // off the flat by more than its resolution sqrt(kRankTol) sqrt(l_max) = 1e-6 sqrt(l_max)).
  double NormalizedDistance(const VecRef& x) const;
  // NormalizedDistance(x) <= 1 + tol.
  bool Contains(const VecRef& x, double tol = kContainmentTol) const;
  // {A x + b : x in E} = E(A c + b, A P A^T). A may be rectangular.
  Ellipsoid AffineMap(const MatRef& a, const VecRef& b) const;
  // The tightest axis-aligned box containing E: c_i +- sqrt(P_ii).
  Box BoundingBox() const;

 private:
  Vec center_;
  Mat shape_;
};

}  // namespace bb
