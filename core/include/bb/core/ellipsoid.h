// Ellipsoids E(c, P) = {c + P^{1/2} z : |z| <= 1} with a symmetric positive semidefinite shape P.
//
// For a nonsingular P this is {x : (x - c)^T P^-1 (x - c) <= 1}; a singular P gives a flat
// (degenerate) ellipsoid inside the affine set c + range(P), which is how segments and boxes enter
// Minkowski sums.
#pragma once

#include <limits>

#include "bb/core/linalg.h"

namespace bb {

class Box;

// Relative shape tolerance of the containment verdict (containment.h): x is contained when it lies
// in E(c, (1 + kContainmentTol) P) up to the absolute position resolution. Set operations are
// evaluated in double precision with O(n) operations per entry; the distance of a point exactly on
// the boundary comes out as 1 +- a few hundred ulps for n <= 64, well below 1e-9. Being relative to
// the set's own size, it is scale invariant and cannot hide a miss far from the origin.
inline constexpr double kContainmentTol = 1e-9;

// Relative rank tolerance for degenerate shapes: eigenvalues of P below kRankTol * max eigenvalue
// are treated as zero (the direction is outside range(P)).
inline constexpr double kRankTol = 1e-12;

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
  // (x - c)^T P^+ (x - c) with the pseudo-inverse on range(P), computed after dividing the offset
  // and the shape by a common scale (so nothing overflows or underflows at any magnitude); 1 on
  // the boundary. Directions whose eigenvalue is below kRankTol l_max count with the resolution
  // kRankTol l_max (a semi-axis that cannot be told from zero): their part |z_off|^2 /
  // (kRankTol l_max) is added, and the distance is +infinity when that part exceeds 1 (the point
  // is off the flat by more than 1e-6 sqrt(l_max); for a point set, any offset at all). NaN when
  // the centre, the shape or x is not finite. This is the reported distance; the verdict is
  // CheckContainment's (containment.h), which also accounts for the position resolution.
  double NormalizedDistance(const VecRef& x) const;
  // CheckContainment(*this, x).verdict == Containment::kContained (containment.h).
  bool Contains(const VecRef& x) const;
  // {A x + b : x in E} = E(A c + b, A P A^T). A may be rectangular.
  Ellipsoid AffineMap(const MatRef& a, const VecRef& b) const;
  // The tightest axis-aligned box containing E: c_i +- sqrt(P_ii).
  Box BoundingBox() const;

 private:
  Vec center_;
  Mat shape_;
};

}  // namespace bb
