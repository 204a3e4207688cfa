#include "bb/core/intersection.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iomanip>
#include <sstream>
#include <vector>

#include "core/set_sampling.h"

namespace bb {
namespace {

using testing::FactoredSet;
using testing::InSet;
using testing::RandomSet;
using testing::ShapeKind;

constexpr double kInf = std::numeric_limits<double>::infinity();

// The direct matrix formulas of derivations.md §2, independent of the implementation:
// W = S / (1 - l) + R / l, K = P C^T W^-1 / (1 - l), c+ = c + K d, sigma2 = 1 - d^T W^-1 d,
// P+ = sigma2 (I - K C) P / (1 - l). In 1-D the shape is evaluated in the equivalent information
// form P+ = sigma2 / ((1 - l) / P + l C^2 / R), which has no cancellation and stays exact as
// l -> 1 (where 1-D optima live). `buggy` scales by (1 - l) instead of 1 / (1 - l), the slip of
// the toolbox strip intersection that derivations.md §2 warns about: (1 - l)^2 times the correct
// shape. Scalar = long double gives a reference with three more digits (for checking the O(p)
// formulas, whose own error is below that of the double-precision direct formulas).
template <typename Scalar>
struct MemberT {
  using V = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
  using M = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
  V center;
  M shape;
  Scalar sigma2 = 0;
};
using Member = MemberT<double>;

template <typename Scalar = double>
MemberT<Scalar> DirectMember(const Vec& c_in, const Mat& p_in, const Mat& cm_in, const Vec& y_in,
                             const Mat& r_in, double lambda_in, bool buggy = false,
                             bool completing_square = false) {
  using V = typename MemberT<Scalar>::V;
  using M = typename MemberT<Scalar>::M;
  const V c = c_in.cast<Scalar>(), y = y_in.cast<Scalar>();
  const M p = p_in.cast<Scalar>(), cm = cm_in.cast<Scalar>(), r = r_in.cast<Scalar>();
  const Scalar lambda = lambda_in;
  const int n = static_cast<int>(c.size());
  const V d = y - cm * c;
  const M s = cm * p * cm.transpose();
  const M w = s / (1 - lambda) + r / lambda;
  const M w_inv = w.ldlt().solve(M::Identity(w.rows(), w.cols()));
  const M k = p * cm.transpose() * w_inv / (1 - lambda);
  MemberT<Scalar> m;
  m.center = c + k * d;
  m.sigma2 = 1 - d.dot(w_inv * d);
  const Eigen::LLT<M> p_llt(p);
  if (completing_square && p_llt.info() == Eigen::Success) {
    // The family set before completing the square: q(x) = (1 - l)(x - c)^T P^-1 (x - c) +
    // l (y - C x)^T R^-1 (y - C x) <= 1, i.e. E(x*, (1 - q(x*)) M^-1) with M = (1 - l) P^-1 +
    // l C^T R^-1 C and x* its minimiser. q(x*) is a sum of squares and first-order insensitive
    // to an error in x*, so this stays accurate where W = S / (1 - l) + R / l is nearly singular.
    const M p_inv = p_llt.solve(M::Identity(n, n));
    const M r_inv = r.ldlt().solve(M::Identity(r.rows(), r.cols()));
    const M info = (1 - lambda) * p_inv + lambda * cm.transpose() * r_inv * cm;
    const Eigen::LDLT<M> info_ldlt(info);
    const V x_star =
        info_ldlt.solve((1 - lambda) * p_inv * c + lambda * cm.transpose() * r_inv * y);
    const V dx = x_star - c, dy = y - cm * x_star;
    m.center = x_star;
    m.sigma2 = 1 - ((1 - lambda) * dx.dot(p_inv * dx) + lambda * dy.dot(r_inv * dy));
    m.shape = m.sigma2 * info_ldlt.solve(M::Identity(n, n));
  } else if (n == 1 && p(0, 0) > 0) {
    const Scalar info =
        (1 - lambda) / p(0, 0) + lambda * (cm.transpose() * r.ldlt().solve(cm))(0, 0);
    m.shape = M::Constant(1, 1, m.sigma2 / info);
  } else {
    m.shape = m.sigma2 / (1 - lambda) * (M::Identity(n, n) - k * cm) * p;
  }
  if (buggy) m.shape *= (1 - lambda) * (1 - lambda);
  m.shape = (m.shape + m.shape.transpose()) / 2;
  return m;
}

// log det of a positive definite matrix; NaN when it is not numerically positive definite.
double LogDet(const Mat& p) {
  Eigen::LDLT<Mat> ldlt(p);
  if (!(ldlt.vectorD().minCoeff() > 0)) return std::nan("");
  return ldlt.vectorD().array().log().sum();
}

// lambda = 1 / (1 + e^-u) for u on a uniform grid over [-30, u_max] (dense near 0 and near 1).
// For a definite P in n >= 2 dimensions both objectives grow without bound as lambda -> 1, and
// the information form loses its accuracy there (((1 - l) P^-1 + ...) nearly singular), so scans
// stop at u_max = 15 (1 - lambda = 3e-7) unless n = 1 (a scalar, exact to the end).
std::vector<double> LambdaGrid(int points, double u_max = 15) {
  std::vector<double> out;
  for (int i = 0; i < points; ++i) {
    const double u = -30 + (u_max + 30) * i / (points - 1);
    out.push_back(1 / (1 + std::exp(-u)));
  }
  return out;
}

// ----------------------------------------------------------------------------------------------
// Strips.

// A random strip problem whose intersection contains a known point c + F z_true.
struct StripCase {
  FactoredSet prior;
  Vec a;
  double y = 0;
  double r = 0;
  Vec z_true;
};

StripCase RandomStripCase(Rng& rng, int n, ShapeKind kind, double scale, bool allow_exact) {
  StripCase sc;
  sc.prior = RandomSet(rng, n, kind, scale);
  sc.a = testing::RandomGaussian(rng, n, 1) * std::pow(10.0, Uniform(rng, -2, 2));
  const int k = static_cast<int>(sc.prior.factor.cols());
  // Sometimes measure a direction in which E is flat (S = 0).
  if (k < n && Uniform(rng, 0, 1) < 0.2) {
    Eigen::JacobiSVD<Mat> svd(sc.prior.factor.cols() > 0 ? sc.prior.factor : Mat::Zero(n, 1),
                              Eigen::ComputeFullU);
    sc.a = svd.matrixU().col(n - 1);
  }
  sc.z_true =
      k == 0 ? Vec() : (Uniform(rng, 0, 1) < 0.5 ? UniformOnSphere(rng, k) : UniformInBall(rng, k));
  const Vec x_true = sc.prior.center + (k == 0 ? Vec::Zero(n) : Vec(sc.prior.factor * sc.z_true));
  const double extent = std::sqrt(std::max(0.0, sc.a.dot(sc.prior.shape() * sc.a)));
  const double a_scale = sc.a.norm() * scale;
  sc.r = (extent + a_scale) * std::pow(10.0, Uniform(rng, -4, 0.3));
  if (allow_exact && Uniform(rng, 0, 1) < 0.1) sc.r = 0;
  const double u = Uniform(rng, 0, 1);
  const double v = u < 0.3 ? sc.r : u < 0.6 ? -sc.r : Uniform(rng, -sc.r, sc.r);
  sc.y = sc.a.dot(x_true) + v;
  return sc;
}

// Points of the true intersection E ∩ strip, in the coordinates z of x = c + F z: the known point,
// the rim (|z| = 1 on an edge of the strip), points on the edges inside E, boundary points of E
// inside the strip, and boundary points of the intersection found by ray casting.
std::vector<Vec> StripIntersectionPoints(Rng& rng, const StripCase& sc, int count) {
  const FactoredSet& e = sc.prior;
  const int k = static_cast<int>(e.factor.cols());
  std::vector<Vec> points = {e.center +
                             (k == 0 ? Vec::Zero(e.center.size()) : Vec(e.factor * sc.z_true))};
  if (k == 0) return points;
  const Vec b = e.factor.transpose() * sc.a;
  const double d = sc.y - sc.a.dot(e.center);
  auto inside = [&](const Vec& z) {
    return z.squaredNorm() <= 1 && std::abs(b.dot(z) - d) <= sc.r;
  };
  auto to_x = [&](const Vec& z) -> Vec { return e.center + e.factor * z; };
  const double b2 = b.squaredNorm();
  for (double edge : {d - sc.r, d + sc.r}) {
    if (!(b2 > 0)) break;
    const Vec z0 = b * (edge / b2);
    const double radius2 = 1 - edge * edge / b2;
    if (radius2 < 0) continue;
    for (int i = 0; i < count; ++i) {
      Vec u = UniformOnSphere(rng, k);
      u -= b * (b.dot(u) / b2);
      if (u.norm() < 1e-6) continue;
      u.normalize();
      points.push_back(to_x(z0 + std::sqrt(radius2) * u));                       // rim
      points.push_back(to_x(z0 + std::sqrt(radius2) * Uniform(rng, 0, 1) * u));  // edge
    }
    if (k == 1) points.push_back(to_x(z0));
  }
  for (int i = 0; i < 20 * count; ++i) {
    const Vec z = UniformOnSphere(rng, k);
    if (inside(z)) points.push_back(to_x(z));
  }
  if (inside(sc.z_true)) {
    for (int i = 0; i < count; ++i) {
      points.push_back(to_x(testing::RayCast(inside, sc.z_true, UniformOnSphere(rng, k), 2.0)));
    }
  }
  return points;
}

TEST(StripIntersection, OneDimensionalIntervalsAreExact) {
  Rng rng = MakeRng(41, {});
  for (int trial = 0; trial < 2000; ++trial) {
    const double scale = testing::RandomScale(rng);
    const double c = scale * Uniform(rng, -2, 2);
    const double p = scale * Uniform(rng, 0.01, 1);
    const double a = (Uniform(rng, 0, 1) < 0.5 ? -1 : 1) * std::pow(10.0, Uniform(rng, -3, 3));
    const double r = Uniform(rng, 0, 1) < 0.05 ? 0.0 : std::abs(a) * scale * Uniform(rng, 0, 1.5);
    const double y = a * (c + p * Uniform(rng, -1.6, 1.6)) + r * Uniform(rng, -1, 1);
    // Exact answer: [c - p, c + p] ∩ [(y - r) / a, (y + r) / a].
    const double lo = std::max(c - p, std::min((y - r) / a, (y + r) / a));
    const double hi = std::min(c + p, std::max((y - r) / a, (y + r) / a));
    const Ellipsoid e(Vec::Constant(1, c), Mat::Constant(1, 1, p * p));
    for (SetCriterion criterion : {SetCriterion::kMinTrace, SetCriterion::kMinDeterminant}) {
      const IntersectionResult result = IntersectStrip(e, Vec::Constant(1, a), y, r, criterion);
      const double tol = 1e-10 * (std::abs(c) + p + std::abs(y / a));
      if (hi < lo - tol) {
        EXPECT_TRUE(result.empty) << "trial " << trial;
        continue;
      }
      if (hi < lo) continue;  // within round-off of touching: either answer is right
      ASSERT_FALSE(result.empty) << "trial " << trial;
      EXPECT_NEAR(result.set.center()(0), (lo + hi) / 2, tol) << "trial " << trial;
      EXPECT_NEAR(std::sqrt(result.set.shape()(0, 0)), (hi - lo) / 2, tol) << "trial " << trial;
      EXPECT_TRUE(InSet(result.set, Vec::Constant(1, lo)));
      EXPECT_TRUE(InSet(result.set, Vec::Constant(1, hi)));
    }
  }
}

TEST(StripIntersection, StripThroughTheCentreOfADisc) {
  // Unit disc, strip |x_1| <= r. With t = q S / r^2 the trace ratio is
  // (r^2 t + 1)(t / 2 + 1) / (1 + t), minimal at t = sqrt(1 / r^2 - 1) - 1 when r < 1 / sqrt(2)
  // (otherwise the disc itself is the best member); then P+ = (r^2 t + 1) diag(1 / (1 + t), 1).
  const Ellipsoid disc = Ellipsoid::Ball(Vec::Zero(2), 1);
  for (double r : {0.05, 0.2, 0.5, 0.7, 0.72, 0.9}) {
    const IntersectionResult result = IntersectStrip(disc, Vec::Unit(2, 0), 0.0, r);
    ASSERT_FALSE(result.empty);
    if (r >= 1 / std::sqrt(2.0)) {
      EXPECT_TRUE(result.set.shape().isApprox(disc.shape())) << "r=" << r;
      EXPECT_EQ(result.lambda, 0.0);
      continue;
    }
    const double t = std::sqrt(1 / (r * r) - 1) - 1;
    const double k = r * r * t + 1;
    EXPECT_NEAR(result.set.shape()(0, 0), k / (1 + t), 1e-10) << "r=" << r;
    EXPECT_NEAR(result.set.shape()(1, 1), k, 1e-10) << "r=" << r;
    EXPECT_NEAR(result.set.shape()(0, 1), 0, 1e-15);
    EXPECT_NEAR(result.set.center().norm(), 0, 1e-15);
    // lambda = q / (1 + q) with q = t r^2 / S, S = 1.
    EXPECT_NEAR(result.lambda, t * r * r / (1 + t * r * r), 1e-10);
    // The corners (+-r, +-sqrt(1 - r^2)) are on its boundary.
    EXPECT_NEAR(result.set.NormalizedDistance((Vec(2) << r, std::sqrt(1 - r * r)).finished()), 1.0,
                1e-9);
  }
}

TEST(StripIntersection, OptimumBeatsABruteForceScanOverLambda) {
  Rng rng = MakeRng(42, {});
  const std::vector<double> grid = LambdaGrid(2001);
  const std::vector<double> grid_1d = LambdaGrid(2001, 30);
  int updated = 0;
  for (int trial = 0; trial < 120; ++trial) {
    const int n = 1 + trial % 8;
    const ShapeKind kind = trial % 3 == 0 ? ShapeKind::kIllConditioned : ShapeKind::kFull;
    StripCase sc = RandomStripCase(rng, n, kind, 1.0, false);
    if (!(sc.r > 0)) continue;
    const Ellipsoid e = sc.prior.set();
    const Mat cm = sc.a.transpose();
    const Vec y = Vec::Constant(1, sc.y);
    const Mat r2 = Mat::Constant(1, 1, sc.r * sc.r);
    for (SetCriterion criterion : {SetCriterion::kMinTrace, SetCriterion::kMinDeterminant}) {
      auto objective = [&](const Mat& shape) {
        return criterion == SetCriterion::kMinTrace ? shape.trace() : LogDet(shape);
      };
      double scan = objective(e.shape());  // lambda = 0
      for (double lambda : n == 1 ? grid_1d : grid) {
        const Member m = DirectMember(e.center(), e.shape(), cm, y, r2, lambda);
        // Only numerically valid members (near lambda = 1 the inverse can break down).
        if (!(m.sigma2 > 0) || !(Eigen::LDLT<Mat>(m.shape).vectorD().minCoeff() > 0)) continue;
        scan = std::min(scan, objective(m.shape));
      }
      const IntersectionResult result = IntersectStrip(e, sc.a, sc.y, sc.r, criterion);
      ASSERT_FALSE(result.empty);
      const double mine = objective(result.set.shape());
      // The slack on r (1e-13 of |y| + |a| |c|, relative to r up to ~1e-10 here) and the
      // round-off cover move the optimum by far less than this.
      const double tol = criterion == SetCriterion::kMinTrace ? 1e-8 * std::abs(scan) : 1e-8;
      EXPECT_LE(mine, scan + tol) << ToString(criterion) << " n=" << n << " trial " << trial;
      // And it is the member at its own lambda (not something smaller that is not a bound).
      if (result.lambda > 0 && result.lambda < 1 - 1e-9) {
        ++updated;
        const Member m = DirectMember(e.center(), e.shape(), cm, y, r2, result.lambda);
        // The round-off cover (kShapeRoundoff = 1e-14 relative, Gershgorin) moves log det by up
        // to ~1e-14 n^2 cond(P) ~ 1e-7 for the ill-conditioned cases.
        EXPECT_NEAR(objective(m.shape), mine,
                    criterion == SetCriterion::kMinTrace ? 1e-8 * mine : 1e-6);
        EXPECT_LE((m.center - result.set.center()).norm(), 1e-8 * std::sqrt(e.Trace()));
      }
    }
  }
  EXPECT_GT(updated, 80);
}

// The strip intersector works with the strip widened by 1e-13 (|y| + |a| |c|) (intersection.h: its
// cover for the innovation's round-off, ~450 ulps), so the segment ends it computes for a thin set
// may lie that far (in x: divided by |a|) from the exact intersection's ends: measured up to ~60
// ulps of |c| on sets ~1e-12 |c| long, more than the verdict's position resolution (a few ulps,
// containment.h). Points of the true intersection are therefore checked with that documented
// slack: x passes when it, or the point `slack` closer to the centre, is contained.
::testing::AssertionResult InStripResult(const Ellipsoid& set, const Vec& x, const Vec& a,
                                         double y) {
  const ::testing::AssertionResult plain = InSet(set, x);
  if (plain) return plain;
  const double slack = 1e-13 * (std::abs(y) + a.norm() * set.center().norm()) / a.norm();
  const Vec toward = set.center() - x;
  const double length = toward.norm();
  Vec moved = set.center();
  if (length > slack) moved = x + (slack / length) * toward;
  if (InSet(set, moved)) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure()
         << plain.message() << " (also " << slack << " closer to the centre)";
}

TEST(StripIntersection, ContainsEveryPointOfTheTrueIntersection) {
  Rng rng = MakeRng(43, {});
  long checked = 0;
  for (int trial = 0; trial < 1500; ++trial) {
    const int n = 1 + trial % 12;
    const ShapeKind kind = testing::RandomKind(rng);
    const double scale = testing::RandomScale(rng);
    const StripCase sc = RandomStripCase(rng, n, kind, scale, true);
    const Ellipsoid e = sc.prior.set();
    const std::vector<Vec> points = StripIntersectionPoints(rng, sc, 10);
    for (SetCriterion criterion : {SetCriterion::kMinTrace, SetCriterion::kMinDeterminant}) {
      const IntersectionResult result = IntersectStrip(e, sc.a, sc.y, sc.r, criterion);
      ASSERT_FALSE(result.empty) << "trial " << trial << " " << testing::ShapeKindName(kind);
      if (criterion == SetCriterion::kMinTrace) {
        EXPECT_LE(result.set.Trace(), e.Trace() * (1 + 1e-9) + 1e-300);
      }
      for (const Vec& x : points) {
        EXPECT_TRUE(InStripResult(result.set, x, sc.a, sc.y))
            << "trial " << trial << " " << testing::ShapeKindName(kind) << " n=" << n
            << " scale=" << scale << " r=" << sc.r << " " << ToString(criterion);
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 100000);
}

TEST(StripIntersection, EmptyTangentAndContainingStrips) {
  Rng rng = MakeRng(44, {});
  for (int trial = 0; trial < 300; ++trial) {
    const int n = 1 + trial % 10;
    const double scale = testing::RandomScale(rng);
    const FactoredSet s =
        RandomSet(rng, n, trial % 2 ? ShapeKind::kFull : ShapeKind::kRankDeficient, scale);
    const Ellipsoid e = s.set();
    const Vec a = testing::RandomGaussian(rng, n, 1);
    const double spread = std::sqrt(a.dot(e.shape() * a));
    if (!(spread > 1e-6 * scale * a.norm())) continue;
    const double r = spread * Uniform(rng, 0.01, 2);
    const double sign = Uniform(rng, 0, 1) < 0.5 ? -1 : 1;
    const double ac = a.dot(e.center());
    // Disjoint by a relative 1e-6 of the extent: empty.
    const double far = ac + sign * (spread + r) * (1 + 1e-6);
    EXPECT_TRUE(IntersectStrip(e, a, far, r).empty) << "trial " << trial;
    EXPECT_TRUE(IntersectStrip(e, a, far, r, SetCriterion::kMinDeterminant).empty);
    // Tangent: the intersection is the single point c + sign P a / sqrt(a^T P a).
    const Vec touch = e.center() + sign * e.shape() * a / spread;
    const double tangent = a.dot(touch) + sign * r;
    for (SetCriterion criterion : {SetCriterion::kMinTrace, SetCriterion::kMinDeterminant}) {
      const IntersectionResult result = IntersectStrip(e, a, tangent, r, criterion);
      ASSERT_FALSE(result.empty) << "trial " << trial;
      EXPECT_TRUE(InStripResult(result.set, touch, a, tangent)) << "trial " << trial;
      // Exact measurement of a tangent hyperplane.
      const IntersectionResult exact = IntersectStrip(e, a, a.dot(touch), 0.0, criterion);
      ASSERT_FALSE(exact.empty);
      EXPECT_TRUE(InStripResult(exact.set, touch, a, a.dot(touch)));
    }
    // A strip containing E leaves it unchanged.
    const IntersectionResult wide = IntersectStrip(e, a, ac + 0.1 * spread, 1.2 * spread);
    EXPECT_FALSE(wide.empty);
    EXPECT_EQ(wide.lambda, 0.0);
    EXPECT_EQ(wide.set.shape(), e.shape());
    EXPECT_EQ(wide.set.center(), e.center());
  }
}

TEST(StripIntersection, FlatDirectionIsConsistentOrEmpty) {
  // E flat along e_2 (P = diag(1, 0)): a strip on x_2 either contains E or misses it.
  const Ellipsoid flat(Vec::Zero(2), (Mat(2, 2) << 1, 0, 0, 0).finished());
  const Vec a = Vec::Unit(2, 1);
  EXPECT_FALSE(IntersectStrip(flat, a, 0.3, 0.5).empty);
  EXPECT_EQ(IntersectStrip(flat, a, 0.3, 0.5).set.shape(), flat.shape());
  EXPECT_FALSE(IntersectStrip(flat, a, 0.0, 0.0).empty);  // exact and consistent
  EXPECT_TRUE(IntersectStrip(flat, a, 0.6, 0.5).empty);
  EXPECT_TRUE(IntersectStrip(flat, a, 1e-6, 0.0).empty);
  // The point {0}.
  const Ellipsoid point(2);
  EXPECT_FALSE(IntersectStrip(point, Vec::Ones(2), 0.1, 0.1).empty);
  EXPECT_TRUE(IntersectStrip(point, Vec::Ones(2), 0.3, 0.1).empty);
  StripIntersector strip(2);
  Vec c = Vec::Zero(2);
  Mat p = Mat::Identity(2, 2);
  EXPECT_EQ(strip.Intersect(c, p, Vec::Ones(2), std::nan(""), 0.1).status,
            IntersectionStatus::kNonFinite);
  EXPECT_THROW(strip.Intersect(c, p, Vec::Ones(2), 0.0, -1.0), std::invalid_argument);
  EXPECT_THROW(strip.Intersect(c, p, Vec::Ones(3), 0.0, 1.0), std::invalid_argument);
  EXPECT_EQ(ToString(IntersectionStatus::kEmpty), "empty");
}

TEST(StripIntersection, NegativeControlTheSlippedScalingMissesTruePoints) {
  // The variant that scales by (1 - lambda) instead of 1 / (1 - lambda) is strictly smaller than
  // the correct member for every lambda in (0, 1), while every member passes through the rim of
  // the intersection, so the rim falls outside it. The same check that the correct bound passes
  // must catch it, or the soundness tests above could not fail.
  Rng rng = MakeRng(45, {});
  int cases = 0, buggy_missed = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const int n = 2 + trial % 6;
    const StripCase sc = RandomStripCase(rng, n, ShapeKind::kFull, 1.0, false);
    const Ellipsoid e = sc.prior.set();
    const IntersectionResult result = IntersectStrip(e, sc.a, sc.y, sc.r);
    if (result.empty || !(result.lambda > 0 && result.lambda < 1)) continue;
    ++cases;
    const Member buggy =
        DirectMember(e.center(), e.shape(), sc.a.transpose(), Vec::Constant(1, sc.y),
                     Mat::Constant(1, 1, sc.r * sc.r), result.lambda, /*buggy=*/true);
    const Ellipsoid buggy_set = Ellipsoid::Unchecked(buggy.center, buggy.shape);
    bool missed = false;
    for (const Vec& x : StripIntersectionPoints(rng, sc, 10)) {
      EXPECT_TRUE(InSet(result.set, x));
      missed = missed || !InSet(buggy_set, x);
    }
    buggy_missed += missed ? 1 : 0;
  }
  ASSERT_GT(cases, 100);
  EXPECT_GT(buggy_missed, cases / 2) << buggy_missed << " of " << cases;
}

// ----------------------------------------------------------------------------------------------
// Ellipsoidal measurement sets.

struct EllipsoidalCase {
  FactoredSet prior;
  Mat c_mat;
  Vec y;
  Mat r_mat;
  Vec z_true;
};

EllipsoidalCase RandomEllipsoidalCase(Rng& rng, int n, int p, ShapeKind kind, double scale) {
  EllipsoidalCase ec;
  ec.prior = RandomSet(rng, n, kind, scale);
  ec.c_mat = testing::RandomGaussian(rng, p, n) * std::pow(10.0, Uniform(rng, -1, 1));
  const Mat fr = testing::RandomFactor(
      rng, p, Uniform(rng, 0, 1) < 0.3 ? ShapeKind::kIllConditioned : ShapeKind::kFull,
      scale * std::pow(10.0, Uniform(rng, -3, 0.5)) * ec.c_mat.norm());
  ec.r_mat = fr * fr.transpose();
  const int k = static_cast<int>(ec.prior.factor.cols());
  ec.z_true =
      k == 0 ? Vec() : (Uniform(rng, 0, 1) < 0.5 ? UniformOnSphere(rng, k) : UniformInBall(rng, k));
  const Vec x_true = ec.prior.center + (k == 0 ? Vec::Zero(n) : Vec(ec.prior.factor * ec.z_true));
  const Vec v = fr * (Uniform(rng, 0, 1) < 0.5 ? UniformOnSphere(rng, p) : UniformInBall(rng, p));
  ec.y = ec.c_mat * x_true + v;
  return ec;
}

std::vector<Vec> EllipsoidalIntersectionPoints(Rng& rng, const EllipsoidalCase& ec, int count) {
  const FactoredSet& e = ec.prior;
  const int k = static_cast<int>(e.factor.cols());
  const int n = static_cast<int>(e.center.size());
  std::vector<Vec> points = {e.center + (k == 0 ? Vec::Zero(n) : Vec(e.factor * ec.z_true))};
  if (k == 0) return points;
  const Mat g = ec.c_mat * e.factor;
  const Vec d = ec.y - ec.c_mat * e.center;
  const Eigen::LLT<Mat> llt(ec.r_mat);
  auto inside = [&](const Vec& z) {
    return z.squaredNorm() <= 1 && llt.matrixL().solve(d - g * z).squaredNorm() <= 1;
  };
  auto to_x = [&](const Vec& z) -> Vec { return e.center + e.factor * z; };
  for (int i = 0; i < 20 * count; ++i) {
    const Vec z = UniformOnSphere(rng, k);
    if (inside(z)) points.push_back(to_x(z));
  }
  if (inside(ec.z_true)) {
    for (int i = 0; i < count; ++i) {
      points.push_back(to_x(testing::RayCast(inside, ec.z_true, UniformOnSphere(rng, k), 2.0)));
    }
  }
  return points;
}

TEST(EllipsoidalIntersection, FastFormulasMatchTheDirectOnes) {
  Rng rng = MakeRng(51, {});
  for (int trial = 0; trial < 100; ++trial) {
    const int n = 1 + trial % 8;
    const int p = 1 + trial % 4;
    const EllipsoidalCase ec = RandomEllipsoidalCase(rng, n, p, ShapeKind::kFull, 1.0);
    const Ellipsoid e = ec.prior.set();
    EllipsoidalIntersector intersector(n, p);
    ASSERT_TRUE(intersector.Prepare(e.center(), e.shape(), ec.c_mat, ec.y, ec.r_mat));
    // The intersector works with the radius enlarged by its round-off slack.
    const double grow = 1 + intersector.radius_slack();
    const Mat r_eff = grow * grow * ec.r_mat;
    using LongMat = Eigen::Matrix<long double, Eigen::Dynamic, Eigen::Dynamic>;
    const long double prior_log_det =
        Eigen::LDLT<LongMat>(e.shape().cast<long double>()).vectorD().array().log().sum();
    // Up to q = lambda / (1 - lambda) = 99. Beyond, the small generalised eigenvalues (absolute
    // accuracy ~eps mu_max) limit the O(p) formulas to ~q eps mu_max, which only matters for the
    // choice of lambda near 1, never for soundness (Apply uses the same consistent quantities).
    for (double lambda : {1e-6, 0.01, 0.1, 0.3, 0.5, 0.7, 0.9, 0.99}) {
      const auto m =
          DirectMember<long double>(e.center(), e.shape(), ec.c_mat, ec.y, r_eff, lambda);
      const double sigma2 = static_cast<double>(m.sigma2);
      const double trace = static_cast<double>(m.shape.trace());
      EXPECT_NEAR(intersector.Sigma2At(lambda), sigma2, 1e-10 * (1 + std::abs(sigma2)))
          << "lambda " << lambda;
      // tr P+ = N (tr P - correction) cancels when the measurement removes most of tr P: the
      // absolute error is then ~eps N tr P, N = sigma2 (1 + q). Both errors grow with q.
      const double q = lambda / (1 - lambda);
      EXPECT_NEAR(intersector.TraceAt(lambda), trace,
                  1e-9 * std::abs(trace) + 1e-12 * std::abs(sigma2) * (1 + q) * e.Trace())
          << "lambda " << lambda;
      if (m.sigma2 > 0) {
        const double log_ratio = static_cast<double>(
            Eigen::LDLT<LongMat>(m.shape).vectorD().array().log().sum() - prior_log_det);
        EXPECT_NEAR(intersector.LogDetRatioAt(lambda), log_ratio,
                    1e-8 * (1 + q) * (1 + std::abs(log_ratio)))
            << "lambda " << lambda;
      }
    }
    // The emptiness test is the minimum of sigma2 over lambda.
    double scan = 1;
    for (double lambda : LambdaGrid(3001)) scan = std::min(scan, intersector.Sigma2At(lambda));
    EXPECT_LE(intersector.MinSigma2(), scan + 1e-12);
    // The grid spacing (0.02 in logit(lambda)) can miss the minimum by ~1e-5.
    EXPECT_GE(intersector.MinSigma2(), scan - 1e-4 * (1 + std::abs(scan)));
    // The saddle-point form used by Intersect: 1 - min sigma2.
    EXPECT_NEAR(intersector.SaddleValue(), 1 - intersector.MinSigma2(),
                1e-6 * (1 + std::abs(intersector.MinSigma2())));
  }
}

TEST(EllipsoidalIntersection, OneRowMatchesTheStrip) {
  Rng rng = MakeRng(52, {});
  int compared = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const int n = 1 + trial % 8;
    const StripCase sc = RandomStripCase(rng, n, ShapeKind::kFull, 1.0, false);
    const Ellipsoid e = sc.prior.set();
    const Mat r2 = Mat::Constant(1, 1, sc.r * sc.r);
    for (SetCriterion criterion : {SetCriterion::kMinTrace, SetCriterion::kMinDeterminant}) {
      const IntersectionResult strip = IntersectStrip(e, sc.a, sc.y, sc.r, criterion);
      const IntersectionResult ell = IntersectEllipsoidalMeasurement(
          e, sc.a.transpose(), Vec::Constant(1, sc.y), r2, criterion);
      ASSERT_EQ(strip.empty, ell.empty);
      // Nearly tangent data leave a sliver whose size is set by the round-off slack, which the
      // two forms compute from different (equally valid) bounds: compare relative to the prior.
      EXPECT_NEAR(ell.set.Trace(), strip.set.Trace(), 1e-7 * strip.set.Trace() + 1e-12 * e.Trace())
          << "n=" << n << " " << ToString(criterion);
      if (criterion == SetCriterion::kMinDeterminant && strip.set.Trace() > 1e-6 * e.Trace()) {
        EXPECT_NEAR(LogDet(ell.set.shape()), LogDet(strip.set.shape()), 1e-6) << "n=" << n;
      }
      ++compared;
    }
  }
  EXPECT_EQ(compared, 400);
}

TEST(EllipsoidalIntersection, ContainsEveryPointOfTheTrueIntersection) {
  Rng rng = MakeRng(53, {});
  long checked = 0;
  for (int trial = 0; trial < 600; ++trial) {
    const int n = 1 + trial % 12;
    const int p = 1 + static_cast<int>(Uniform(rng, 0, 4));
    const ShapeKind kind = testing::RandomKind(rng);
    const double scale = testing::RandomScale(rng);
    const EllipsoidalCase ec = RandomEllipsoidalCase(rng, n, p, kind, scale);
    const Ellipsoid e = ec.prior.set();
    const std::vector<Vec> points = EllipsoidalIntersectionPoints(rng, ec, 10);
    for (SetCriterion criterion : {SetCriterion::kMinTrace, SetCriterion::kMinDeterminant}) {
      const IntersectionResult result =
          IntersectEllipsoidalMeasurement(e, ec.c_mat, ec.y, ec.r_mat, criterion);
      ASSERT_FALSE(result.empty) << "trial " << trial;
      for (const Vec& x : points) {
        EXPECT_TRUE(InSet(result.set, x))
            << "trial " << trial << " " << testing::ShapeKindName(kind) << " n=" << n << " p=" << p
            << " scale=" << scale << " " << ToString(criterion);
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 20000);
}

TEST(EllipsoidalIntersection, TwoEllipsoids) {
  Rng rng = MakeRng(54, {});
  for (int trial = 0; trial < 200; ++trial) {
    const int n = 1 + trial % 8;
    const double scale = testing::RandomScale(rng);
    const FactoredSet first = RandomSet(rng, n, testing::RandomKind(rng), scale);
    const FactoredSet second0 = RandomSet(rng, n, ShapeKind::kFull, scale);
    // Shift the second so that both contain a common point x0.
    const Vec x0 = testing::InteriorPoint(rng, first);
    const int k = static_cast<int>(second0.factor.cols());
    const Vec z2 = Uniform(rng, 0, 1) < 0.5 ? UniformOnSphere(rng, k) : UniformInBall(rng, k);
    FactoredSet second = second0;
    second.center = x0 - second0.factor * z2;
    const IntersectionResult result = IntersectEllipsoids(first.set(), second.set());
    ASSERT_FALSE(result.empty);
    EXPECT_TRUE(InSet(result.set, x0));
    const Eigen::LLT<Mat> llt2(second.shape());
    // Eigen's FullPivLU does not accept an n x 0 matrix (the zero shape).
    const Eigen::FullPivLU<Mat> lu1(first.factor.cols() == n ? first.factor : Mat::Identity(n, n));
    const bool first_invertible = first.factor.cols() == n && lu1.rank() == n;
    for (int i = 0; i < 200; ++i) {
      const Vec x = testing::BoundaryPoint(rng, first);
      if (llt2.matrixL().solve(x - second.center).squaredNorm() <= 1) {
        EXPECT_TRUE(InSet(result.set, x)) << "trial " << trial;
      }
      const Vec x2 = testing::BoundaryPoint(rng, second);
      if (first_invertible && lu1.solve(x2 - first.center).squaredNorm() <= 1) {
        EXPECT_TRUE(InSet(result.set, x2)) << "trial " << trial;
      }
    }
  }
  // Disjoint balls, tangent balls.
  const Ellipsoid unit = Ellipsoid::Ball(Vec::Zero(2), 1);
  EXPECT_TRUE(IntersectEllipsoids(unit, Ellipsoid::Ball((Vec(2) << 2.001, 0).finished(), 1)).empty);
  const IntersectionResult tangent =
      IntersectEllipsoids(unit, Ellipsoid::Ball((Vec(2) << 2, 0).finished(), 1));
  ASSERT_FALSE(tangent.empty);
  EXPECT_TRUE(InSet(tangent.set, Vec::Unit(2, 0)));
  // A degenerate first set with a definite second, and the reverse.
  const Ellipsoid segment(Vec::Zero(2), (Mat(2, 2) << 1, 0, 0, 0).finished());
  const Ellipsoid ball = Ellipsoid::Ball((Vec(2) << 1, 0).finished(), 0.5);
  for (const IntersectionResult& r :
       {IntersectEllipsoids(segment, ball), IntersectEllipsoids(ball, segment)}) {
    ASSERT_FALSE(r.empty);
    EXPECT_TRUE(InSet(r.set, (Vec(2) << 0.5, 0).finished()));
    EXPECT_TRUE(InSet(r.set, (Vec(2) << 1, 0).finished()));
    EXPECT_LT(r.set.Trace(), 1.0);
  }
  EXPECT_THROW(IntersectEllipsoids(segment, segment), std::invalid_argument);
}

TEST(EllipsoidalIntersection, OneDimensionalIntervalsAreExact) {
  Rng rng = MakeRng(55, {});
  for (int trial = 0; trial < 500; ++trial) {
    const double scale = testing::RandomScale(rng);
    const double c = scale * Uniform(rng, -2, 2), p = scale * Uniform(rng, 0.01, 1);
    const double c2 = c + scale * Uniform(rng, -1.5, 1.5), p2 = scale * Uniform(rng, 0.01, 1);
    const double lo = std::max(c - p, c2 - p2), hi = std::min(c + p, c2 + p2);
    const Ellipsoid e(Vec::Constant(1, c), Mat::Constant(1, 1, p * p));
    const IntersectionResult result = IntersectEllipsoidalMeasurement(
        e, Mat::Identity(1, 1), Vec::Constant(1, c2), Mat::Constant(1, 1, p2 * p2));
    const double tol = 1e-7 * (std::abs(c) + p + std::abs(c2) + p2);
    if (hi < lo - tol) {
      EXPECT_TRUE(result.empty);
      continue;
    }
    if (hi < lo) continue;
    ASSERT_FALSE(result.empty) << "trial " << trial;
    EXPECT_NEAR(result.set.center()(0), (lo + hi) / 2, tol) << "trial " << trial;
    EXPECT_NEAR(std::sqrt(result.set.shape()(0, 0)), (hi - lo) / 2, tol) << "trial " << trial;
  }
}

TEST(EllipsoidalIntersection, OptimumBeatsABruteForceScanOverLambda) {
  Rng rng = MakeRng(56, {});
  const std::vector<double> grid = LambdaGrid(1501);
  for (int trial = 0; trial < 48; ++trial) {
    const int n = 1 + trial % 7;
    const int p = 1 + trial % 3;
    const EllipsoidalCase ec = RandomEllipsoidalCase(rng, n, p, ShapeKind::kFull, 1.0);
    const Ellipsoid e = ec.prior.set();
    for (SetCriterion criterion : {SetCriterion::kMinTrace, SetCriterion::kMinDeterminant}) {
      auto objective = [&](const Mat& shape) {
        return criterion == SetCriterion::kMinTrace ? shape.trace() : LogDet(shape);
      };
      // In long double and in the completed-square form: with p > n, W = S / (1 - l) + R / l is
      // nearly singular as l -> 1 and sigma2 from W is off by far more than the tolerance.
      using LongMat = Eigen::Matrix<long double, Eigen::Dynamic, Eigen::Dynamic>;
      double scan = objective(e.shape());
      double scan_lambda = 0;
      for (double lambda : grid) {
        const auto m = DirectMember<long double>(e.center(), e.shape(), ec.c_mat, ec.y, ec.r_mat,
                                                 lambda, false, true);
        const Eigen::LDLT<LongMat> ldlt(m.shape);
        if (!(m.sigma2 > 0) || !(ldlt.vectorD().minCoeff() > 0)) continue;
        const double value = criterion == SetCriterion::kMinTrace
                                 ? static_cast<double>(m.shape.trace())
                                 : static_cast<double>(ldlt.vectorD().array().log().sum());
        if (value < scan) scan_lambda = lambda;
        scan = std::min(scan, value);
      }
      const IntersectionResult result =
          IntersectEllipsoidalMeasurement(e, ec.c_mat, ec.y, ec.r_mat, criterion);
      ASSERT_FALSE(result.empty);
      // Strong measurements (optimum at lambda > 1 - 1e-4, q mu up to ~1e10) leave only ~1 / q of
      // P along the measured directions; there the double-precision bound carries its round-off
      // cover and the exact-arithmetic optimum is out of reach by a little.
      // Elsewhere the round-off cover (kShapeRoundoff = 1e-14, a Gershgorin bound) moves log det
      // by up to ~n 1e-14 (sum_j sqrt(P_jj))^2 / l_min(P+).
      const bool strong = scan_lambda > 1 - 1e-4;
      const Eigen::SelfAdjointEigenSolver<Mat> eig(result.set.shape(), Eigen::EigenvaluesOnly);
      const double cover_effect =
          1e-14 * n * n * e.Trace() / std::max(eig.eigenvalues().minCoeff(), 1e-300);
      const double tol = criterion == SetCriterion::kMinTrace
                             ? (strong ? 1e-5 : 1e-8) * std::abs(scan)
                             : (strong ? 0.05 : 1e-7 * (1 + std::abs(scan)) + cover_effect);
      EXPECT_LE(objective(result.set.shape()), scan + tol)
          << std::setprecision(12) << ToString(criterion) << " n=" << n << " p=" << p << " lambda "
          << result.lambda << " scan lambda " << scan_lambda << " mine "
          << objective(result.set.shape()) << " scan " << scan << [&] {
               EllipsoidalIntersector ei(n, p);
               ei.Prepare(e.center(), e.shape(), ec.c_mat, ec.y, ec.r_mat);
               std::ostringstream out;
               out << std::setprecision(12) << " fast@mine " << ei.TraceAt(result.lambda)
                   << " fast@scan " << ei.TraceAt(scan_lambda);
               for (double u = -10; u <= 20; u += 1)
                 out << "\n u " << u << " " << ei.TraceAt(1 / (1 + std::exp(-u)));
               return out.str();
             }();
    }
  }
}

TEST(EllipsoidalIntersection, RejectsAnIndefiniteNoiseShape) {
  EllipsoidalIntersector intersector(2, 2);
  Vec c = Vec::Zero(2);
  Mat p = Mat::Identity(2, 2);
  EXPECT_THROW(intersector.Intersect(c, p, Mat::Identity(2, 2), Vec::Zero(2), Mat::Zero(2, 2)),
               std::invalid_argument);
  EXPECT_THROW(intersector.Intersect(c, p, Mat::Identity(3, 2), Vec::Zero(2), Mat::Identity(2, 2)),
               std::invalid_argument);
  Vec nan_y = Vec::Zero(2);
  nan_y(0) = std::nan("");
  EXPECT_EQ(intersector.Intersect(c, p, Mat::Identity(2, 2), nan_y, Mat::Identity(2, 2)).status,
            IntersectionStatus::kNonFinite);
}

}  // namespace
}  // namespace bb
