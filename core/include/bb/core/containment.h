// The containment verdict: does a belief set E(c, P), computed in floating point, contain the true
// state x? (docs/containment.md derives the tolerances.)
//
// x is contained iff it lies in E(c, (1 + kContainmentTol) P) (+) B(r) and the set is resolvable
// there: the relative kContainmentTol covers the round-off of the set computation relative to the
// set's own size, and r = PositionResolution(c, x) is the absolute floating-point error of forming
// x and c themselves. A miss is a point farther than r from the widened set. Neither tolerance
// grows with the distance from the origin beyond the rounding that the magnitudes there really
// carry, so a small set far from the origin is judged as finely as its arithmetic allows. A set is
// resolvable when its largest semi-axis exceeds kResolvableRatio r; a set that is not cannot be
// told from the rounding of where it and the truth are, so a point that is not a miss is then
// kUnresolved, as it is when the distance cannot be computed (a non-finite point, centre or
// shape). The one exception is exact: x == c with P == 0 (a point set at its own point) is
// contained.
#pragma once

#include <string_view>

#include "bb/core/ellipsoid.h"
#include "bb/core/linalg.h"

namespace bb {

// The unit round-off of IEEE double precision, u = 2^-53.
inline constexpr double kUnitRoundoff = 0x1p-53;

// gamma_k = k u / (1 - k u): a sum of k products computed in floating point is off by at most
// gamma_k times the sum of the magnitudes of its terms (Higham, Accuracy and Stability of
// Numerical Algorithms, 2nd ed., §3.1).
constexpr double RoundoffGamma(int terms) {
  return terms * kUnitRoundoff / (1 - terms * kUnitRoundoff);
}

// A set is resolvable at its location when its largest semi-axis exceeds kResolvableRatio times
// the position resolution r: the rounding of where the set and the truth are then moves the truth
// by at most a quarter of the set's extent. Below that, the verdict would be the rounding's, not
// the estimator's: kUnresolved unless the point is a miss by more than r. (Sound filters do make
// sets this thin, e.g. a tangent interval intersection 5e-14 wide at 0.38, i.e. ~100 r: a larger
// ratio would call their exact answers unresolved.)
inline constexpr double kResolvableRatio = 4;

enum class Containment {
  kContained,   // x in E(c, (1 + kContainmentTol) P) (+) B(r), the set resolvable
  kMissed,      // farther than r from E(c, (1 + kContainmentTol) P)
  kUnresolved,  // not a miss, but the set is not resolvable at its location; or the distance
                // cannot be computed
};

// "contained", "missed", "unresolved".
std::string_view ToString(Containment verdict);

struct ContainmentCheck {
  Containment verdict = Containment::kContained;
  double distance = 0;  // Ellipsoid::NormalizedDistance(x): the plain (x - c)^T P^+ (x - c)
};

// The absolute position resolution r at which the verdict is taken: the Euclidean norm of
// r_i = 4 gamma_{n+2} max(|c_i|, |x_i|), gamma_k = k u / (1 - k u). A component that comes out of
// one step of an n-term affine map (n products, the input term and the noise or gain term)
// carries a rounding error of at most gamma_{n+2} times the magnitudes summed. The truth carries
// one such step; the centre a prediction and an update, whose correction and re-centring (an
// intersection's endpoints, midpoint and half-width) cost up to two more: 4 gamma_{n+2} in all.
// A few ulps of the magnitudes involved (12 u |x| for n = 1), never a fixed fraction of them.
// 0 at the origin; not finite when x or c is not.
double PositionResolution(const VecRef& center, const VecRef& x);

// The verdict and the distance for the point x (x.size() == set.dim(), else
// std::invalid_argument). Works on the offset and shape divided by a common scale, so it neither
// overflows nor underflows for finite inputs. Fast path: one Cholesky factorisation of the scaled
// shape, and its diagonal for resolvability, decide every point with distance <= 1 +
// kContainmentTol; for the others sound bounds on
// the Euclidean distance to the widened set (the radial point c + (x - c) / sqrt(d'), and a
// supporting hyperplane) settle most cases, and the exact distance (eigendecomposition and the
// monotone secular equation, bracketed by bisection) the rest. Degenerate shapes use the rank
// tolerance of Ellipsoid::NormalizedDistance: flat directions count with the semi-axis
// sqrt(kRankTol l_max); a point set contains its own point, misses what is farther than r and
// leaves the rest unresolved. Runs on the calling thread's own ContainmentChecker (as does
// Ellipsoid::NormalizedDistance), which allocates when the dimension differs from the thread's
// previous check; a loop that must not allocate per step keeps a ContainmentChecker of its own.
ContainmentCheck CheckContainment(const Ellipsoid& set, const VecRef& x);

// How a ContainmentChecker computes the verdict. Both give the same verdicts and distances, bit
// for bit (tests/core/containment_test.cc compares them on random, near-boundary, degenerate, tiny
// and huge cases): kFast proves the shape well conditioned from the inverse of its Cholesky factor
// before it runs the condition estimate (see containment.cc); kReference is the algorithm as it
// was before that, the condition estimate wherever diagonal dominance does not decide, kept as
// the reference those tests compare with.
enum class ContainmentAlgorithm { kFast, kReference };

// CheckContainment and Ellipsoid::NormalizedDistance on a workspace sized once: the no-allocation
// contract of the per-step check. Construction sizes every temporary the check can need for sets
// of dimension dim() (the scaled offset and shape, the Cholesky factor and its condition estimate,
// the eigendecomposition and the vectors built from it); after that, Check and NormalizedDistance
// on a set of that dimension perform no heap allocation on any path (fast path, bounds, exact
// distance, degenerate shapes). Eigen's LLT::rcond and SelfAdjointEigenSolver::compute allocate on
// every call, so the checker runs the same algorithms step by step on the workspace: verdicts and
// distances are those that Eigen's calls give, bit for bit, and do not depend on what the
// workspace checked before. A set of another dimension resizes the workspace first (allocating,
// once). Not thread-safe: keep one per thread; the trial loop and the closed-loop runner each own
// one (tests/core/containment_alloc_test.cc checks the contract).
class ContainmentChecker {
 public:
  // dim >= 0 (std::invalid_argument otherwise).
  explicit ContainmentChecker(int dim,
                              ContainmentAlgorithm algorithm = ContainmentAlgorithm::kFast);

  int dim() const { return dim_; }
  // CheckContainment(set, x).
  ContainmentCheck Check(const Ellipsoid& set, const VecRef& x);
  // set.NormalizedDistance(x).
  double NormalizedDistance(const Ellipsoid& set, const VecRef& x);

 private:
  void Resize(int dim);
  // The offset and shape divided by a common scale; false when x == c and P == 0.
  bool Scale(const Ellipsoid& set, const VecRef& x);
  bool Factor();  // the Cholesky factor of the scaled shape; whether it is comfortably full rank
  double InverseFactorBound();
  void WhitenOffset();
  const Eigen::LLT<Mat>& FactorForSolves();
  double Rcond();
  bool Eigendecompose(bool vectors);
  bool Decompose();  // the eigen form with the rank tolerance applied
  double EigenDistance();
  double ScaledResolution();
  double ScaledResolutionBound() const;
  Containment Resolvability(bool have_form);
  double ScaledDistance(bool cholesky);

  ContainmentAlgorithm algorithm_ = ContainmentAlgorithm::kFast;
  int dim_ = 0;
  // The scaled problem (see containment.cc).
  Vec offset_;
  Mat shape_;  // the lower triangle
  double scale_ = 1, half_ = 1;
  Vec magnitudes_;         // max(|c_i|, |x_i|), for the position resolution
  double resolution_ = 0;  // valid when resolution_known_
  bool resolution_known_ = false;
  // The Cholesky path: the factor, the max absolute column sum of the shape, the whitened offset
  // w = L^-1 offset and g = L^-T w, and the condition estimate's vectors.
  Eigen::LLT<Mat> llt_;
  // kFast: the fixed-size kernels' factor (when small_factor_, instead of llt_'s) and L^-1, for
  // the bound on the condition.
  Mat factor_, inverse_;
  bool small_factor_ = false;
  double l1_norm_ = 0;
  Vec w_, g_;
  Vec estimate_, sign_, old_sign_;
  // The eigen path: the eigenvectors (the tridiagonalisation in place first), the eigenvalues
  // (then raised to the rank cut), the sub-diagonal, the Householder coefficients and workspace;
  // V^T offset, its flat part, and the widened eigenvalues.
  Mat vectors_;
  Vec lambda_, sub_diagonal_, householder_coeffs_, householder_workspace_;
  Vec z_, off_range_, widened_;
  double cut_ = 0;
};

// Whether the Euclidean distance from the point z to the axis-aligned ellipsoid E(0, diag(w)) is
// at most r. w_i >= 0 are squared semi-axes (0: a direction without extent, whose component of z
// counts in full), r >= 0. The exact test behind CheckContainment's misses (the nearest point from
// the monotone secular equation, bracketed by bisection until the bracket decides the comparison
// or cannot shrink), exposed so that other ellipsoid-distance tests share it (the shield's
// ellipse-disk test in policies/, after its own eigendecomposition). Allocation-free; throws
// std::invalid_argument when z and w differ in size.
bool WithinDistanceOfAxisEllipsoid(const VecRef& z, const VecRef& w, double r);

}  // namespace bb
