// Guaranteed interval (box) steps for linear models with sparse matrices, in midpoint-radius form
// {x : |x_i - c_i| <= h_i}: the arithmetic of the sm-box estimator, shared by its sparse form
// (sparse/) and its dense adapter (estimators/).
//
// Both steps are sound in floating point: the box they return contains every point the exact
// step would produce. Predict inflates the radius by a relative slack of a few ulps (Rump's
// midpoint-radius bound of a rounded dot product) plus an absolute term for underflow; the update
// rounds every bound outward with std::nextafter (round-to-nearest puts the exact result of one
// operation between the neighbours of the rounded one). docs/estimators/sm-box.md derives both.
#pragma once

#include "bb/core/linalg.h"
#include "bb/core/sparse_linear_model.h"

namespace bb {

// c_out = A c + B u, h_out = |A| h + q + slack: the box containing {A x + B u + w : |x - c| <= h,
// |w| <= q}. O(nnz(A) + nnz(B)), no allocation. c_out and h_out must not alias c or h.
void IntervalPredict(const SparseMat& a, const SparseMat& b, const VecRef& c, const VecRef& h,
                     const VecRef& u, const VecRef& q, Eigen::Ref<Vec> c_out,
                     Eigen::Ref<Vec> h_out);

// Intersects the box (c, h), in place, with the strips |C_i x - y_i| <= r_i, one row after the
// other: a row with one entry s at column j gives the exact interval (y_i +- r_i) / s on axis j;
// a row with several entries narrows each variable of its support to the interval the others
// leave it (interval constraint propagation, one pass). Returns false when some intersection is
// empty (the data contradict the bounds): the box is then partly updated and still contains every
// point of the original box that satisfies the rows processed so far; callers that want the
// predicted box back keep a copy. O(nnz(C)), no allocation.
bool IntervalIntersectStrips(const SparseMat& c_rows, const VecRef& y, const VecRef& r,
                             Eigen::Ref<Vec> c, Eigen::Ref<Vec> h);

// The half-widths of a box that contains the ellipsoid's bounding box: sqrt(P_ii) rounded up.
void BoundingHalfWidthsUp(const MatRef& shape, Eigen::Ref<Vec> h);

// max_i |x_i - c_i| / h_i (0/0 = 0, a positive offset over a zero width = +inf): <= 1 when x is
// in the box. NaN when anything is not finite.
double BoxNormalisedDistance(const VecRef& c, const VecRef& h, const VecRef& x);

// The state and steps of sm-box, whichever interface it is served through (the dense
// Estimator's adapter, the sparse track's SparseEstimator): a box c +- h propagated by
// IntervalPredict and narrowed by IntervalIntersectStrips, every workspace sized at
// construction, so that a step allocates nothing.
class IntervalBoxFilter {
 public:
  // q, r: the half-widths of the process and observation noise boxes.
  IntervalBoxFilter(const SparseMat& a, const SparseMat& b, const SparseMat& c_rows, Vec q, Vec r);

  // Starts from the box centre +- half (both n entries, half >= 0).
  void Reset(const VecRef& centre, const VecRef& half);
  void Predict(const VecRef& u);
  // False when the data contradict the bounds; the predicted box is then kept (it is sound
  // whenever the bounds held up to this step).
  bool Update(const VecRef& y);

  const Vec& centre() const { return centre_; }
  const Vec& half() const { return half_; }

 private:
  SparseMat a_;
  SparseMat b_;
  SparseMat c_rows_;
  Vec q_;
  Vec r_;
  Vec centre_;
  Vec half_;
  Vec next_centre_;
  Vec next_half_;
};

}  // namespace bb
