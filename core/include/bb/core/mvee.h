// The minimum-volume ellipsoid enclosing a finite set of points (the Loewner-John ellipsoid of
// their convex hull), by Khachiyan's barycentric coordinate ascent (Khachiyan 1996) with the
// Kumar-Yildirim initialisation and Wolfe-Atwood away steps (Kumar and Yildirim 2005; Todd and
// Yildirim 2007), followed by an exact containment scaling.
//
// Guarantees (for finite input):
//  - Containment, always: the returned E(c, P) contains every input point, i.e. its
//    NormalizedDistance is <= 1 + kContainmentTol. The iteration only approximates the optimum, so
//    the final shape is rescaled by the largest normalised distance of the points, evaluated on
//    the stored shape (see kMveeScaleSlack); this holds whether or not the iteration converged.
//  - Near-optimality, when the points are full-dimensional (report.rank == n) and the iteration
//    converged: vol(E) <= (1 + tolerance)^(n/2) vol(MVEE) (up to kMveeScaleSlack), with the
//    a-posteriori certificate report.volume_ratio_bound >= vol(E) / vol(MVEE). Proof of the bound:
//    for weights u on the simplex with mean c_u and covariance S_u of the points, every enclosing
//    E(c, P) has 1 >= sum_i u_i (x_i - c)^T P^-1 (x_i - c) >= tr(P^-1 S_u), hence by the AM-GM
//    inequality det(n S_u) <= det P (weak duality of Khachiyan's dual). The result is
//    E(c_u, s n S_u) with s = max_i (x_i - c_u)^T (n S_u)^-1 (x_i - c_u) >= 1, so its volume is
//    at most s^(n/2) times the optimum, and the stopping rule is s <= 1 + tolerance.
//
// Degenerate input. The points are first centred and whitened along the principal axes of their
// scatter (the MVEE is affine-equivariant, so this changes nothing in exact arithmetic and makes
// the iteration scale-free: clouds at 1e-9 and at 1e9 behave alike). Principal axes whose spread
// (standard deviation) is below kMveeFlatRatio times the largest are "flat": the iteration then
// runs in the remaining r-dimensional subspace, and the flat directions get a semi-axis
// proportional to rho = max(largest deviation of a point from the subspace, kMveeFlatRatio * the
// largest spread), combined through the product bound
//   alpha z^T P_r^-1 z + (1 - alpha) |e|^2 / rho^2 <= 1,  alpha = r / n
// (z: the in-subspace part, e: the flat part) before the exact scaling. This is a documented
// regularisation: the result still contains every point, is full-rank with a condition number
// of about kMveeFlatRatio^-2 at most (so containment checks stay accurate in double precision),
// and is the optimum within the subspace when the points are exactly flat, but its volume is not
// minimal (report.volume_ratio_bound is +inf). Points that all coincide give the zero-shape
// ellipsoid at that point (or the smallest ball about their centroid when they differ only by
// round-off).
#pragma once

#include "bb/core/ellipsoid.h"
#include "bb/core/linalg.h"
#include "bb/core/symmetric_eigen.h"

namespace bb {

// Principal axes of a cloud whose spread is below this fraction of the largest spread are treated
// as flat (see the file comment). A containment check on E(c, P) in double precision is accurate
// to about n eps cond(P) relative; capping the axis ratio at 1e-3 caps cond(P) at about 1e6 for
// the clouds a particle filter produces, i.e. errors around 1e-10, below kContainmentTol. Thinner
// real clouds get a fatter (still enclosing) ellipsoid.
inline constexpr double kMveeFlatRatio = 1e-3;

// The final containment scaling multiplies the shape by s (1 + kMveeScaleSlack), s the largest
// normalised distance computed on the stored shape. The slack absorbs the round-off between that
// evaluation and Ellipsoid::NormalizedDistance (different factorisations of nearby matrices,
// about n eps cond(P), see above), costs a relative n/2 * 1e-10 in volume, and keeps the farthest
// point at 1 - 1e-10 rather than 1 +- round-off.
inline constexpr double kMveeScaleSlack = 1e-10;

struct MveeOptions {
  // Khachiyan's epsilon: stop when every point has (x_i - c_u)^T (n S_u)^-1 (x_i - c_u) <=
  // 1 + tolerance, which certifies vol <= (1 + tolerance)^(n/2) vol(MVEE) (see above). > 0.
  double tolerance = 1e-6;
  // Iteration cap; the result is enclosing even when it is hit (report.converged = false). >= 0.
  int max_iterations = 100000;
};

struct MveeReport {
  int iterations = 0;
  bool converged = false;  // the tolerance was met (in the subspace, for a flat cloud)
  // Dimension of the subspace the iteration ran in (n: full-dimensional; 0: the ball fallback
  // for coincident points or a shape that could not be factored).
  int rank = 0;
  // vol(result) / vol(MVEE) <= volume_ratio_bound: s^(n/2) (1 + kMveeScaleSlack)^(n/2) for a
  // full-dimensional cloud (the weak-duality bound holds for any weights, so also when the
  // iteration stopped early), +inf for the flat regularisation or the ball fallback.
  double volume_ratio_bound = 0;
  double scale = 0;  // s, the largest normalised distance before the final scaling
};

// Allocation-free solver: all workspaces are sized for `dim` and up to `max_points` points at
// construction, so Compute performs no heap allocation when `out` already has dimension dim.
// Cost: O(m n^2 + n^3) for the centring, whitening and scaling plus O(a n) per iteration over the
// a <= m points still in play (the inverse of the design matrix is kept by Sherman-Morrison
// updates and recomputed exactly, over every point, every few iterations and before the stopping
// rule is accepted; points that provably support no optimal design, Harman and Pronzato 2007, are
// left out of the iterations in between). Measured at n = 4, tolerance 1e-3: about 0.03, 0.2 and
// 2-3 ms for 100, 1000 and 10000 points (docs/estimators/pf.md).
class MveeSolver {
 public:
  // Throws std::invalid_argument unless dim >= 1 and max_points >= 1.
  MveeSolver(int dim, int max_points);

  int dim() const { return n_; }
  int max_points() const { return max_m_; }

  // The enclosing ellipsoid of the columns of `points` (dim x m, 1 <= m <= max_points) into *out.
  // Throws std::invalid_argument for a size mismatch, non-finite points or invalid options
  // (programming errors: callers check their data first).
  MveeReport Compute(const MatRef& points, const MveeOptions& options, Ellipsoid* out);

 private:
  bool ComputeDesignInverse(int r, int active);
  void RefreshDesign(int r, int active);
  void SwapPoints(int r, int i, int j);
  int EliminatePoints(int r, int active, double m_max);
  bool IterateKhachiyan(int r, int m, const MveeOptions& options, MveeReport* report);
  void InitializeKumarYildirim(int r, int m);
  void ApplyStep(int r, int active, int index, double beta);
  void EnclosingBall(const MatRef& points, Ellipsoid* out, MveeReport* report);

  int n_;
  int max_m_;
  Vec reference_;  // the first point: centring on differences keeps large offsets out
  Vec mean_;       // mean of the differences
  Mat centered_;   // n x max_m: points - reference - mean
  Mat scatter_;    // n x n
  SymmetricEigenSolver scatter_eigen_;  // its principal axes
  Mat to_white_;                        // rows 0..r-1: the whitening map of the active axes
  Mat from_white_;                      // columns 0..r-1: its inverse (axes scaled by their spread)
  Mat flat_;                            // columns 0..n-r-1: the flat axes
  Mat lifted_;        // (n + 1) x max_m: whitened points with a row of ones (Khachiyan's lifting)
  Mat work_;          // (n + 1) x max_m
  Vec weights_;       // u, max_m
  Vec lifted_norms_;  // M_i = q_i^T X^-1 q_i, max_m
  Vec products_;      // q_i^T g, max_m
  Mat design_;        // X = sum_i u_i q_i q_i^T, (n + 1) x (n + 1)
  Mat design_inv_;    // X^-1
  Vec g_;             // X^-1 q_j
  Mat basis_;         // Kumar-Yildirim: orthonormal basis of the chosen differences
  Vec direction_;
  Vec center_white_;
  Mat shape_white_;
  Mat small_;              // n x n scratch
  Mat shape_;              // n x n: the shape before scaling, then its Cholesky factor
  Mat inv_factor_;         // n x n: L^-1
  Mat inv_factor_lifted_;  // (n + 1) x (n + 1): the inverse Cholesky factor of X
  Vec center_;
};

// Convenience wrapper (allocates a solver). Same guarantees as MveeSolver::Compute.
Ellipsoid MinVolumeEnclosingEllipsoid(const MatRef& points, const MveeOptions& options = {},
                                      MveeReport* report = nullptr);

}  // namespace bb
