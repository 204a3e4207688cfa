#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "bb/core/intersection.h"
#include "core/intersection_reference.h"
#include "core/set_sampling.h"

namespace bb {
namespace {

using testing::DirectMember;
using testing::FactoredSet;
using testing::InSet;
using testing::LambdaGrid;
using testing::LogDet;
using testing::Member;
using testing::RandomSet;
using testing::RandomStripCase;
using testing::ShapeKind;
using testing::StripCase;

constexpr double kInf = std::numeric_limits<double>::infinity();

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
  testing::AppendSphereAndBoundaryPoints(inside, to_x, sc.z_true, count, rng, points);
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

}  // namespace
}  // namespace bb
