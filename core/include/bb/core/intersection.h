// Outer ellipsoidal bounds of the intersection of an ellipsoid E(c, P) with a measurement set:
// a strip {x : |a^T x - y| <= r} (one row of box observation noise) or an ellipsoidal set
// {x : (y - C x)^T R^-1 (y - C x) <= 1} (derivations.md §2, the corrected form; NOT eq. 10 of the
// SBRL paper).
//
// The family: for every lambda in [0, 1), every x in both sets satisfies
//   (1 - lambda) (x - c)^T P^-1 (x - c) + lambda (y - C x)^T R^-1 (y - C x) <= 1,
// and that set is E(c+, P+) with d = y - C c, S = C P C^T, W = S / (1 - lambda) + R / lambda,
// K = P C^T W^-1 / (1 - lambda), c+ = c + K d, sigma2 = 1 - d^T W^-1 d,
// P+ = sigma2 (I - K C) P / (1 - lambda). lambda = 0 is "no update" (E itself) and always allowed,
// so a result is never larger than the prior in the chosen criterion. The intersection is empty
// iff sigma2(lambda) < 0 for some lambda (for a strip: |d| > sqrt(S) + r); an empty intersection is
// reported as such, never as a shape.
//
// Round-off. Every function here works with a slightly enlarged measurement set (a sound
// enlargement): the strip half-width r becomes r + slack and the ellipsoidal radius 1 becomes
// 1 + slack, where the slack covers the round-off of the innovation d (1e-13 of |y| + |C| |c|,
// ~450 ulps, room for n <= 64 accumulated operations). The emptiness test also allows for the
// round-off of S along directions in which P is (nearly) flat (1e-13 |a|^2 tr P); data within
// that band get the measurement set enlarged just enough to be consistent. Data exactly tangent
// to E thus give a thin set instead of a spurious "empty", and exact measurements (r = 0) are
// very thin strips. The round-off of the shape update itself is covered by adding its Gershgorin
// bound (relative 1e-14) to P+.
#pragma once

#include <string_view>

#include "bb/core/ellipsoid.h"
#include "bb/core/linalg.h"
#include "bb/core/minkowski.h"

namespace bb {

enum class IntersectionStatus {
  kUpdated,    // (c, P) was replaced by a strictly better (in the criterion) outer bound
  kUnchanged,  // E itself is the best member (lambda = 0), e.g. the measurement set contains E
  kEmpty,      // the sets do not intersect: the data contradict the bounds; (c, P) untouched
  kNonFinite,  // NaN or infinity in the inputs or the intermediate quantities; (c, P) untouched
};

std::string_view ToString(IntersectionStatus status);

struct IntersectionStep {
  IntersectionStatus status = IntersectionStatus::kUnchanged;
  double lambda = 0;   // the lambda of the bound (0 when unchanged, empty or non-finite)
  bool exact = false;  // the result is the exact intersection (rank-one P, see below); lambda = 0
};

// Result of the allocating convenience forms.
struct IntersectionResult {
  bool empty = false;
  Ellipsoid set;       // the outer bound; the input set when empty (do not use it then)
  double lambda = 0;   // as in IntersectionStep
  bool exact = false;  // as in IntersectionStep
};

// Allocation-free strip intersection for estimator hot paths: O(n^2) per call (one product P a
// and one rank-one update), no factorisation, no allocation.
//
// For a strip every quantity is rational in q = lambda / (1 - lambda); with t = q S / r^2 the
// trace ratio tr P+ / tr P is F(t) = A(t) B(t) / (1 + t)^2 with A = rho t^2 + (1 - Delta) t + 1,
// B = (1 - kappa) t + 1, rho = r^2 / S, Delta = (d^2 - r^2) / S, kappa = |P a|^2 / (S tr P). The
// numerator of F' is a cubic that is convex on t >= 0; its relevant root (where F' turns from
// negative to positive) is found by monotone Newton iteration from the right and compared with
// t = 0 (no update). For the determinant the stationarity condition is the quadratic
// (n - 1) rho t^2 + (2 n rho - 1 + Delta) t - (1 + n Delta) = 0 (cf. Fogel and Huang 1982).
// When P is rank one (always in 1-D), E is a segment and its intersection with the strip is a
// sub-segment, computed exactly (exact = true): tighter than every member of the family (in 1-D
// the family is not exact when the strip overlaps the interval partially), so 1-D results are
// exact interval intersections. P counts as rank one when tr P - |P a|^2 / S <= 1e-13 tr P (the
// round-off of that test for an exactly rank-one P is ~3 n eps). If E is negligibly thin along a
// (sqrt(S) < 1e-8 (r + slack)) the strip can only shave a sliver off E and E is kept (kUnchanged).
//
// StripIntersectorT<N> is the one implementation, with the state dimension N known at compile
// time (n = 2, 3, 4 and 6 are compiled) or Eigen::Dynamic (StripIntersector). Every
// instance runs the same code on the same numbers; a fixed size only lets the compiler unroll
// the O(n^2) loops and keep the vectors in registers.
template <int N>
class StripIntersectorT {
 public:
  using VecN = Eigen::Matrix<double, N, 1>;
  using MatN = Eigen::Matrix<double, N, N>;

  // n must be N for a fixed size (std::invalid_argument otherwise).
  explicit StripIntersectorT(int n);

  // Replaces (center, shape) by the outer bound of E(center, shape) ∩ {x : |a^T x - y| <= r}
  // when that is better than E in `criterion`; leaves them untouched when the result is
  // kUnchanged, kEmpty or kNonFinite. shape must be symmetric PSD (the caller's invariant).
  // Throws std::invalid_argument on a size mismatch or r < 0.
  IntersectionStep Intersect(Eigen::Ref<VecN> center, Eigen::Ref<MatN> shape,
                             const Eigen::Ref<const VecN>& a, double y, double half_width,
                             SetCriterion criterion = SetCriterion::kMinTrace);

 private:
  // Intersect after its argument checks, on views of any stride.
  template <typename Center, typename Shape>
  IntersectionStep Solve(Center& center, Shape& shape, const Eigen::Ref<const VecN>& a, double y,
                         double half_width, SetCriterion criterion);

  VecN g_;  // P a
  VecN h_;  // sqrt of the prior diagonal (round-off cover)
};

extern template class StripIntersectorT<Eigen::Dynamic>;
extern template class StripIntersectorT<2>;
extern template class StripIntersectorT<3>;
extern template class StripIntersectorT<4>;
extern template class StripIntersectorT<6>;

using StripIntersector = StripIntersectorT<Eigen::Dynamic>;

IntersectionResult IntersectStrip(const Ellipsoid& set, const VecRef& a, double y,
                                  double half_width,
                                  SetCriterion criterion = SetCriterion::kMinTrace);

// Allocation-free intersection with an ellipsoidal measurement set, for p x n matrices C and a
// positive definite p x p R. Cost O(p n^2 + n p^2 + p^3) per call: one generalised
// eigendecomposition S v_i = mu_i R v_i (v_i^T R v_j = delta_ij, computed with a preallocated
// Householder tridiagonalisation and implicit QL, core/src/householder_ql.h), after which, with q =
// lambda / (1 - lambda), e_i = v_i^T d, g_i = |P C^T v_i|^2 and phi_i = q / (1 + q mu_i),
//   sigma2 / (1 - lambda) = N(q) = 1 + q - sum_i e_i^2 phi_i,
//   tr P+ = N(q) (tr P - sum_i g_i phi_i),
//   log det P+ - log det P = n log N(q) - sum_i log(1 + q mu_i)
// cost O(p) per lambda (derivations.md §2). Emptiness: the sets are disjoint iff sigma2 < 0 for
// some lambda (Gilitschenski and Hanebeck 2012); by a minimax argument min sigma2 = 1 - min_x
// max(prior form, measurement form), whose minimiser is the family centre where both forms are
// equal: a monotone O(p) root (SaddleValue; skipped when the prior centre or the chosen member's
// centre is a common point); MinSigma2 computes the same by Brent's method. The criterion is
// minimised over log q (q mu_max in [1e-10, 1e12]) on a 13-node grid, then by safeguarded Newton
// on the analytic slope (trace) or Brent's method (determinant), and compared with lambda = 0;
// the minimised trace includes the round-off cover, i.e. it is the trace of the bound as
// computed. One row (p = 1) is the strip |c^T x - y| <= sqrt(R) and is handed to the closed form
// of StripIntersector. A rank-one P (always in 1-D) gives the exact sub-segment, as for strips.
// The Cholesky factor of R is kept while R does not change. With C = I and y = c_2, R = P_2 this
// intersects two ellipsoids.
class EllipsoidalIntersector {
 public:
  EllipsoidalIntersector(int n, int p);

  // Replaces (center, shape) by the outer bound of E(center, shape) ∩ {x : (y - C x)^T R^-1
  // (y - C x) <= 1} when that is better than E in `criterion`; leaves them untouched otherwise.
  // Throws std::invalid_argument on size mismatches or an R that is not positive definite.
  IntersectionStep Intersect(Eigen::Ref<Vec> center, Eigen::Ref<Mat> shape, const MatRef& c_mat,
                             const VecRef& y, const MatRef& r_mat,
                             SetCriterion criterion = SetCriterion::kMinTrace);

  // The two phases of Intersect, exposed so the O(p) formulas can be checked against the direct
  // ones. Prepare does the O(p n^2 + n p^2 + p^3) set-up (with the slack-enlarged R, see the file
  // comment) and returns false on non-finite quantities; it throws like Intersect.
  bool Prepare(const VecRef& center, const MatRef& shape, const MatRef& c_mat, const VecRef& y,
               const MatRef& r_mat);
  // After Prepare, O(p) each, for lambda in [0, 1).
  double Sigma2At(double lambda) const;
  double TraceAt(double lambda) const;
  double LogDetRatioAt(double lambda) const;
  // The minimum of sigma2 over lambda in [0, 1) (negative iff the sets are disjoint), by Brent's
  // method on the convex sigma2.
  double MinSigma2() const;
  // min_x max((x - c)^T P^+ (x - c), (y - C x)^T R^-1 (y - C x)) = 1 - MinSigma2(), computed as the
  // monotone root where the two forms of the family centre c+(q) are equal (what Intersect uses:
  // the sets intersect iff it is <= 1).
  double SaddleValue() const;
  // The relative enlargement of the measurement radius applied by Prepare (R -> (1 + s)^2 R).
  double radius_slack() const { return radius_slack_; }

 private:
  double ScaleAt(double q) const;       // N(q)
  double CorrectionAt(double q) const;  // sum_i g_i phi_i
  double LogDetTermAt(double q) const;  // sum_i log(1 + q mu_i)
  double ObjectiveAt(double log_q, SetCriterion criterion) const;
  void Apply(double q, Eigen::Ref<Vec> center, Eigen::Ref<Mat> shape);
  // Scales the measurement radius by 1 / f (R -> R / f^2) in the prepared quantities and
  // refreshes the q-independent parts of the objective.
  void Rescale(double f);
  // The q-independent parts of ObjectiveAt (called by Rescale).
  void RefreshObjective();
  // The objective at q.
  double ObjectiveAtQ(double q, SetCriterion criterion) const;
  // The trace objective f and its first and second derivatives in q; false if invalid there.
  bool TraceWithSlopes(double q, double& f, double& f1, double& f2) const;
  // The exact intersection when P is rank one; false if P is not (then nothing is changed).
  bool IntersectSegment(Eigen::Ref<Vec> center, Eigen::Ref<Mat> shape, const MatRef& c_mat,
                        IntersectionStep& step);
  // Grid over log q, then Newton (trace) or Brent (determinant), for the minimum of the
  // objective (value = inf when none is finite).
  void Optimize(SetCriterion criterion, double& log_q, double& value) const;
  // The prior and measurement forms a(c+), b(c+) of the family centre at q, and optionally the
  // slope of their difference in log q.
  void CentreForms(double q, double& prior, double& measurement, double* gap_slope) const;
  // SaddleValue; with decide_only it stops once the value is known to be <= 1 or > 1.
  double Saddle(bool decide_only) const;

  int n_;
  int p_;
  double trace_ = 0;
  double log_q_center_ = 0;  // -log(max mu), the natural scale of q
  double band_factor_ = 1;   // Rescale factor that adds the flat-direction slack of S
  double radius_slack_ = 0;
  Vec d_;   // innovation y - C c
  Mat cp_;  // C P (p x n)
  Mat s_;   // C P C^T, then the transformed L^-1 S L^-T
  Eigen::LLT<Mat> r_llt_;
  Mat r_cached_;  // the R that r_llt_ factors
  bool r_factored_ = false;
  Mat v_;    // p x p generalised eigenvectors (columns)
  Vec mu_;   // generalised eigenvalues
  Vec e_;    // V^T d
  Vec g_;    // |P C^T v_i|^2
  Vec phi_;  // workspace
  Vec work_p_;
  Vec work_p2_;
  Vec work_n_;
  Vec saturated_gain_;        // g_i / mu_i where mu_i is above round-off (see kSaturatingMu)
  Vec direct_gain_;           // g_i where it is not
  Vec cover_gain_;            // kShapeRoundoff (sum_j |H_ji|)^2
  Vec e_sq_;                  // e_i^2
  Vec abs_h_sum_;             // sum_j |H_ji|, for the round-off cover
  double unseen_trace_ = 0;   // tr P - sum_i g_i / mu_i over saturating directions
  double sqrt_diag_sum_ = 0;  // sum_j sqrt(P_jj)
  Vec saved_center_;
  Mat saved_shape_;
  double scale_check_ = 1;  // N(q) of the last Apply
  Mat ct_v_;                // scratch, n x p (H Phi^(1/2) in Apply)
  Mat h_;                   // P C^T V (n x p)
  StripIntersector strip_;  // p = 1 is a strip
};

IntersectionResult IntersectEllipsoidalMeasurement(
    const Ellipsoid& set, const MatRef& c_mat, const VecRef& y, const MatRef& r_mat,
    SetCriterion criterion = SetCriterion::kMinTrace);

// E(c1, P1) ∩ E(c2, P2) (C = I, y = c2, R = P2). The family is symmetric in the two sets, so
// either may be the definite one: when P2 is not positive definite the roles are swapped (and
// lambda reported as 1 - lambda). Throws std::invalid_argument if neither is definite.
IntersectionResult IntersectEllipsoids(const Ellipsoid& first, const Ellipsoid& second,
                                       SetCriterion criterion = SetCriterion::kMinTrace);

}  // namespace bb
