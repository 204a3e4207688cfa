// Outer ellipsoidal bounds of Minkowski sums E(c_1, P_1) (+) ... (+) E(c_k, P_k) (derivations.md
// §1; SBRL Lemma A.2; Kurzhanski and Valyi 1997), degenerate terms included: a segment {s g : |s|
// <= 1} is E(0, g g^T), and a box |w_i| <= q_i is the sum of its n axis segments E(0, q_i^2 e_i
// e_i^T).
//
// Guarantee: for every alpha in the open simplex (alpha_i > 0, sum alpha_i = 1) the sum is
// contained in E(sum_i c_i, sum_i P_i / alpha_i): for x = sum_i x_i and any direction d,
// Cauchy-Schwarz gives (d^T (x - c))^2 <= (sum_i sqrt(d^T P_i d))^2 <= sum_i d^T P_i d / alpha_i.
// Every result below is a member of this family (computed in double precision), so it is sound
// whatever the criterion and however early an iteration stops; the criterion only decides how tight
// it is.
#pragma once

#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "bb/core/ellipsoid.h"
#include "bb/core/linalg.h"

namespace bb {

// Which member of a family of sound outer bounds to pick (shared by minkowski.h and
// intersection.h).
enum class SetCriterion {
  kMinTrace,        // minimise tr P (the sum of squared semi-axes)
  kMinDeterminant,  // minimise log det P (the volume)
};

// "trace" / "determinant" (the spelling of the `criterion` estimator parameter).
std::string_view ToString(SetCriterion criterion);
std::optional<SetCriterion> SetCriterionFromString(std::string_view text);

// Allocation-free accumulator for the shape of a Minkowski sum, for estimator hot paths. Sized once
// at construction; Clear(), Add*() and Finish() never allocate. Centres are not tracked: the centre
// of the bound is the sum of the terms' centres, which the caller adds itself.
//
// Cost of Finish: min-trace O((shapes + general segments) n^2 + axis segments), no factorisation.
// Min-determinant: O(n^3 + terms * n^2) per fixed-point iteration (a Cholesky factor and the
// inverse of the current sum), at most max_iterations() iterations.
class MinkowskiSumBuilder {
 public:
  // Default iteration cap of the min-determinant fixed point. It converges linearly; 50 steps reach
  // ~1e-9 relative change in alpha on every case of the unit tests, and each iterate is sound.
  static constexpr int kDefaultMaxIterations = 50;

  // n: dimension; max_shapes: capacity for full shapes (AddShape); max_segments: capacity for
  // segments (AddSegment and AddAxisSegment together). Throws std::invalid_argument if negative.
  MinkowskiSumBuilder(int n, int max_shapes, int max_segments,
                      int max_iterations = kDefaultMaxIterations);

  int dim() const { return n_; }
  int max_iterations() const { return max_iterations_; }
  void set_max_iterations(int iterations);
  // Terms added since Clear(), zero terms (trace 0) included.
  int num_terms() const { return num_shapes_ + num_segments_ + num_axes_; }

  // Forgets all terms.
  void Clear();
  // A term E(., shape); shape symmetric PSD, n x n (the caller's invariant, not re-checked).
  // Throws std::invalid_argument on a size mismatch or when the capacity is exhausted.
  void AddShape(const MatRef& shape);
  // The segment {s g : |s| <= 1}, i.e. the degenerate term E(0, g g^T).
  void AddSegment(const VecRef& g);
  // The axis segment {s e_axis : |s| <= half_width}, i.e. E(0, half_width^2 e_axis e_axis^T). O(1).
  void AddAxisSegment(int axis, double half_width);

  // Writes the shape of the outer bound (n x n, symmetric) into `out`; returns the criterion that
  // was actually applied.
  //  - kMinTrace: P = (sum_i sqrt(tr P_i)) (sum_i P_i / sqrt(tr P_i)), i.e.
  //    alpha_i = sqrt(tr P_i) / sum_j sqrt(tr P_j), the exact minimiser of tr P over the family
  //    (derivations.md §1). Zero-trace terms (points) are skipped; no terms give P = 0.
  //  - kMinDeterminant: minimises log det sum_i P_i / alpha_i over the simplex by the fixed point
  //    alpha_i ∝ sqrt(tr(P(alpha)^-1 P_i)) (the stationarity condition), started from the
  //    min-trace alpha, keeping the best iterate; for two terms its limit is the root p of
  //    sum_i 1 / (l_i + p) = n / (p (p + 1)), l_i = eig(P_1 P_2^-1) (derivations.md §1). If the sum
  //    is singular (e.g. fewer segments than dimensions: det = 0 for every alpha) or numerically
  //    close to singular (Cholesky pivot ratio below kRankTol), it falls back to min-trace and
  //    returns kMinTrace.
  SetCriterion Finish(SetCriterion criterion, Eigen::Ref<Mat> out);

  // The weights alpha of the last Finish (one per term in the order added, 0 for skipped terms).
  // For tests and diagnostics.
  const Vec& weights() const { return alpha_; }

 private:
  double TermTrace(int term) const;
  // out += P_term / alpha.
  void AddScaledTerm(int term, double inv_alpha, Eigen::Ref<Mat> out) const;
  // tr(M P_term) for the symmetric M.
  double TraceProduct(int term, const Mat& m) const;
  void FinishMinTrace(Eigen::Ref<Mat> out);
  bool FinishMinDeterminant(Eigen::Ref<Mat> out);

  int n_;
  int max_shapes_;
  int max_segments_;
  int max_iterations_;
  int num_shapes_ = 0;
  int num_segments_ = 0;
  int num_axes_ = 0;
  Mat shapes_;             // n x (n * max_shapes), term i in columns [i n, (i + 1) n)
  Mat segments_;           // n x max_segments
  std::vector<int> axes_;  // capacity max_segments
  Vec axis_widths_;        // max_segments
  // Term order: shapes, then segments, then axis segments (weights() uses the same order).
  Vec alpha_;  // max_shapes + max_segments
  Vec trial_alpha_;
  Vec sqrt_trace_;
  Mat sum_;  // n x n workspaces for the min-det iteration
  Mat inverse_;
  Eigen::LLT<Mat> llt_;
};

// The minimum-trace (or minimum-determinant) outer bound of the Minkowski sum of `terms` (all of
// the same dimension, at least one). Centre sum_i c_i; shape as in MinkowskiSumBuilder::Finish.
// Throws std::invalid_argument on an empty span or mismatched dimensions.
Ellipsoid MinkowskiSum(std::span<const Ellipsoid> terms,
                       SetCriterion criterion = SetCriterion::kMinTrace);

// The two-term family of SBRL Lemma A.2: (1 + 1/p) P1 + (1 + p) P2, p > 0 (alpha_1 = p / (1 + p)).
// The min-trace member is p = sqrt(tr P1 / tr P2). Throws std::invalid_argument unless p > 0.
Mat MinkowskiFamilyShape(const MatRef& p1, const MatRef& p2, double p);
// E(c1 + c2, MinkowskiFamilyShape(P1, P2, p)).
Ellipsoid MinkowskiSumFamily(const Ellipsoid& e1, const Ellipsoid& e2, double p);

}  // namespace bb
