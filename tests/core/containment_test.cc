// The containment verdict: analytic cases, tiny and huge scales, far from the origin, degenerate
// shapes, extreme and random points.
#include "bb/core/containment.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "core/set_sampling.h"

namespace bb {
namespace {

using testing::BoundaryPoint;
using testing::FactoredSet;
using testing::RandomScale;
using testing::RandomSet;
using testing::ShapeKind;

constexpr double kInf = std::numeric_limits<double>::infinity();

Vec Vec2(double a, double b) { return (Vec(2) << a, b).finished(); }

Ellipsoid Interval(double center, double half_width) {
  return Ellipsoid(Vec::Constant(1, center), Mat::Constant(1, 1, half_width * half_width));
}

Containment VerdictAt(const Ellipsoid& set, double x) {
  return CheckContainment(set, Vec::Constant(1, x)).verdict;
}

TEST(PositionResolution, IsAFewUlpsOfTheMagnitudes) {
  EXPECT_EQ(PositionResolution(Vec::Zero(3), Vec::Zero(3)), 0.0);
  // n = 1: 4 gamma_3 max(|c|, |x|) = 12 u / (1 - 3 u) |x|.
  const double r = PositionResolution(Vec::Constant(1, 1e6), Vec::Constant(1, -2e6));
  EXPECT_NEAR(r, 12 * kUnitRoundoff * 2e6, 1e-15 * r);
  // Componentwise maxima, then the Euclidean norm; no overflow near the largest double.
  const Vec big = Vec::Constant(2, 1e308);
  EXPECT_TRUE(std::isfinite(PositionResolution(big, -big)));
  EXPECT_NEAR(PositionResolution(big, -big), 4 * 4 * kUnitRoundoff * std::sqrt(2.0) * 1e308,
              1e-12 * 1e300);
}

TEST(CheckContainment, AnalyticUnitDisk) {
  const Ellipsoid disk(Vec::Zero(2), Mat::Identity(2, 2));
  const auto check = [&](double x, double y) { return CheckContainment(disk, Vec2(x, y)); };
  EXPECT_EQ(check(0.6, 0.8).verdict, Containment::kContained);
  EXPECT_NEAR(check(0.6, 0.8).distance, 1.0, 1e-15);
  EXPECT_EQ(check(0.3, 0.4).verdict, Containment::kContained);
  EXPECT_NEAR(check(0.3, 0.4).distance, 0.25, 1e-15);
  // Outside by 1e-6: far more than the relative 1e-9 and the ~1e-16 resolution at the origin.
  EXPECT_EQ(check(1 + 1e-6, 0).verdict, Containment::kMissed);
  EXPECT_EQ(check(3, 4).verdict, Containment::kMissed);
  EXPECT_NEAR(check(3, 4).distance, 25, 1e-13);
  // Within the relative tolerance.
  EXPECT_EQ(check(1 + 1e-10, 0).verdict, Containment::kContained);
}

TEST(CheckContainment, SmallSetFarFromTheOriginMissesWhatItMisses) {
  // Half-width 1e-4 at 1e6: the old fixed 1e-8 relative resolution (1e-2 here) contained all of
  // [c - 1e-2, c + 1e-2]. The resolution at 1e6 is ~7e-10.
  const Ellipsoid set = Interval(1e6, 1e-4);
  EXPECT_EQ(VerdictAt(set, 1e6 + 0.9e-4), Containment::kContained);
  EXPECT_EQ(VerdictAt(set, 1e6 + 1.5e-4), Containment::kMissed);
  EXPECT_EQ(VerdictAt(set, 1e6 - 1e-3), Containment::kMissed);
  EXPECT_NEAR(CheckContainment(set, Vec::Constant(1, 1e6 + 2e-4)).distance, 4.0, 1e-5);
  // The same set at the origin gives the same verdicts.
  const Ellipsoid at_zero = Interval(0, 1e-4);
  EXPECT_EQ(VerdictAt(at_zero, 0.9e-4), Containment::kContained);
  EXPECT_EQ(VerdictAt(at_zero, 1.5e-4), Containment::kMissed);
}

TEST(CheckContainment, HugeCentreAndTruthNearZeroIsAMissNotDistanceZero) {
  // A centre at 5e305 with a small set and the truth at 0.4: the old D^2 term overflowed and
  // gave distance 0.
  const Ellipsoid set = Interval(5e305, 0.1);
  const ContainmentCheck check = CheckContainment(set, Vec::Constant(1, 0.4));
  EXPECT_EQ(check.verdict, Containment::kMissed);
  EXPECT_GT(check.distance, 1e300);
  // x - c overflows for these: the check halves the problem first. The distance itself, ~2e308,
  // is then beyond the largest double: +infinity, and a miss.
  const Ellipsoid wide = Interval(-1e308, 1e154);
  const ContainmentCheck far = CheckContainment(wide, Vec::Constant(1, 1e308));
  EXPECT_EQ(far.verdict, Containment::kMissed);
  EXPECT_GT(far.distance, 1e300);
  // A half-width of 1e154 is far below the resolution at 1e308 (~1e293): even the centre itself,
  // and its neighbouring double 2e292 away, are unresolved.
  EXPECT_EQ(VerdictAt(wide, -1e308), Containment::kUnresolved);
  EXPECT_EQ(VerdictAt(wide, std::nextafter(-1e308, 0.0)), Containment::kUnresolved);
}

TEST(CheckContainment, ScaleInvariantFromTinyToHuge) {
  Rng rng = MakeRng(11, {});
  for (int trial = 0; trial < 200; ++trial) {
    const int n = 1 + trial % 6;
    const FactoredSet base = RandomSet(rng, n, ShapeKind::kFull, 1.0);
    const Vec x = base.center + 1.3 * (BoundaryPoint(rng, base) - base.center);
    const Vec inside = base.center + 0.7 * (BoundaryPoint(rng, base) - base.center);
    const ContainmentCheck reference = CheckContainment(base.set(), x);
    ASSERT_EQ(reference.verdict, Containment::kMissed);
    // Up to where the shape (scale^2) is still a normal double.
    for (double scale : {1e-140, 1e-70, 1e-20, 1e20, 1e70, 1e140}) {
      const Ellipsoid scaled =
          Ellipsoid::Unchecked(scale * base.center, scale * scale * base.shape());
      const ContainmentCheck check = CheckContainment(scaled, scale * x);
      EXPECT_EQ(check.verdict, Containment::kMissed) << "scale " << scale;
      EXPECT_NEAR(check.distance, reference.distance, 1e-9 * reference.distance)
          << "scale " << scale;
      EXPECT_EQ(CheckContainment(scaled, scale * inside).verdict, Containment::kContained);
    }
  }
}

TEST(CheckContainment, ResolutionAdmitsRoundingButNotMisses) {
  // Semi-axis 1 at 1e8: r = 4 gamma_3 1e8 ~ 1.3e-7. A point 1e-8 beyond the boundary is beyond
  // the relative tolerance (5e-10 here) but within r: contained. 1e-6 beyond is a miss.
  const Ellipsoid set = Interval(1e8, 1);
  EXPECT_EQ(VerdictAt(set, 1e8 + 1 + 1e-8), Containment::kContained);
  EXPECT_EQ(VerdictAt(set, 1e8 - 1 - 1e-8), Containment::kContained);
  EXPECT_EQ(VerdictAt(set, 1e8 + 1 + 1e-6), Containment::kMissed);
}

TEST(CheckContainment, SetBelowTheResolutionIsUnresolved) {
  // Half-width 1e-4 at 1e20, where one ulp is 16384: the neighbouring double is outside the set
  // but within the resolution (~1.3e5), and the set is far below it.
  const double c = 1e20;
  const Ellipsoid set = Interval(c, 1e-4);
  const double next = std::nextafter(c, kInf);
  const ContainmentCheck check = CheckContainment(set, Vec::Constant(1, next));
  EXPECT_EQ(check.verdict, Containment::kUnresolved);
  EXPECT_GT(check.distance, 1e15);
  // Even exactly the centre: a Kalman filter's 1e-4 set at 1e20 has c = y = x exactly, because
  // the noise is below one ulp there, and proves nothing. Far away: a miss.
  EXPECT_EQ(VerdictAt(set, c), Containment::kUnresolved);
  EXPECT_EQ(VerdictAt(set, c + 0.5e-4), Containment::kUnresolved);
  EXPECT_EQ(VerdictAt(set, 1.001 * c), Containment::kMissed);
  // A set clearly larger than the resolution contains the neighbouring double.
  EXPECT_EQ(VerdictAt(Interval(c, 1e8), next), Containment::kContained);
}

TEST(CheckContainment, NonFiniteInputsAreUnresolved) {
  const Ellipsoid disk(Vec::Zero(2), Mat::Identity(2, 2));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(CheckContainment(disk, Vec2(nan, 0)).verdict, Containment::kUnresolved);
  EXPECT_TRUE(std::isnan(CheckContainment(disk, Vec2(nan, 0)).distance));
  EXPECT_EQ(CheckContainment(disk, Vec2(kInf, 0)).verdict, Containment::kUnresolved);
  const Ellipsoid broken = Ellipsoid::Unchecked(Vec2(nan, 0), Mat::Identity(2, 2));
  EXPECT_EQ(CheckContainment(broken, Vec2(0, 0)).verdict, Containment::kUnresolved);
  EXPECT_THROW(CheckContainment(disk, Vec::Zero(3)), std::invalid_argument);
}

TEST(CheckContainment, PointSets) {
  for (double scale : {0.0, 1e-300, 1e-6, 1.0, 1e6, 1e300}) {
    const Vec c = Vec::Constant(3, 0.7 * scale);
    const Ellipsoid point(c, Mat::Zero(3, 3));
    EXPECT_EQ(CheckContainment(point, c).verdict, Containment::kContained) << scale;
    EXPECT_EQ(CheckContainment(point, c).distance, 0.0);
    Vec x = c;
    x(1) += scale == 0 ? 1e-300 : 1e-6 * scale;
    EXPECT_EQ(CheckContainment(point, x).verdict, Containment::kMissed) << scale;
    EXPECT_EQ(CheckContainment(point, x).distance, kInf);
    if (scale >= 1e-6) {
      // One ulp off: within the resolution, but a point set is never resolvable.
      Vec y = c;
      y(0) = std::nextafter(c(0), kInf);
      EXPECT_EQ(CheckContainment(point, y).verdict, Containment::kUnresolved) << scale;
    }
  }
}

TEST(CheckContainment, SegmentsAndFlatSets) {
  Mat p = Mat::Zero(2, 2);
  p(0, 0) = 4;  // the segment [-2, 2] x {0}
  for (double offset : {0.0, 1e6}) {
    const Ellipsoid segment(Vec2(offset, offset), p);
    EXPECT_EQ(CheckContainment(segment, Vec2(offset + 1.5, offset)).verdict,
              Containment::kContained);
    EXPECT_NEAR(CheckContainment(segment, Vec2(offset + 1.5, offset)).distance, 0.5625, 1e-9);
    EXPECT_EQ(CheckContainment(segment, Vec2(offset + 2.5, offset)).verdict, Containment::kMissed);
    EXPECT_EQ(CheckContainment(segment, Vec2(offset, offset + 1e-3)).verdict, Containment::kMissed);
    EXPECT_EQ(CheckContainment(segment, Vec2(offset, offset + 1e-3)).distance, kInf);
    // Within the rank tolerance of the flat direction (1e-6 sqrt(l_max) = 2e-6): finite. (At
    // 1e6 the offset 1e-6 carries the rounding of 1e6 + 1e-6, ~1e-10.)
    const ContainmentCheck near = CheckContainment(segment, Vec2(offset, offset + 1e-6));
    EXPECT_EQ(near.verdict, Containment::kContained);
    EXPECT_NEAR(near.distance, 0.25, 1e-4);
  }
}

TEST(CheckContainment, ExactDistanceDecidesNearAThinEllipse) {
  // Semi-axes 1 and 1e-3 at (2^26, 2^26), where r = 4 gamma_4 |c| ~ 1.7e-7 and one ulp is 1.5e-8.
  // Points pushed out along the boundary normal by 0.4 r are within r of the set (the radial
  // bound cannot show it near the minor axis's end: the exact distance does), by 2.5 r are not.
  const double c0 = 67108864;
  const Vec c = Vec2(c0, c0);
  Mat p = Mat::Zero(2, 2);
  p(0, 0) = 1;
  p(1, 1) = 1e-6;
  const Ellipsoid set(c, p);
  const double r = PositionResolution(c, c);
  for (int k = 0; k < 40; ++k) {
    const double theta = 0.05 + 1.5 * k / 40.0;
    const Vec on = Vec2(std::cos(theta), 1e-3 * std::sin(theta));
    const Vec normal = Vec2(std::cos(theta), std::sin(theta) / 1e-3).normalized();
    EXPECT_EQ(CheckContainment(set, c + on + 0.4 * r * normal).verdict, Containment::kContained)
        << theta;
    EXPECT_EQ(CheckContainment(set, c + on + 2.5 * r * normal).verdict, Containment::kMissed)
        << theta;
  }
}

TEST(CheckContainment, RandomPointsAgreeWithTheirConstruction) {
  Rng rng = MakeRng(12, {});
  for (int trial = 0; trial < 400; ++trial) {
    const int n = 1 + trial % 10;
    const double scale = RandomScale(rng);
    const ShapeKind kind = trial % 2 ? ShapeKind::kFull : ShapeKind::kIllConditioned;
    FactoredSet s = RandomSet(rng, n, kind, scale);
    // Far from the origin in one trial out of three (the set stays resolvable there).
    if (trial % 3 == 0) s.center *= 1e5;
    const Ellipsoid e = s.set();
    const Vec u = UniformOnSphere(rng, n);
    for (double t : {0.0, 0.5, 0.999, 1.0, 1.001, 2.0, 1e10}) {
      const Vec x = s.center + s.factor * (t * u);
      const ContainmentCheck check = CheckContainment(e, x);
      const Containment expected = t <= 1 ? Containment::kContained : Containment::kMissed;
      EXPECT_EQ(check.verdict, expected) << "n=" << n << " t=" << t << " scale=" << scale;
      if (t > 0) {
        EXPECT_NEAR(check.distance, t * t, 1e-6 * t * t) << "n=" << n << " t=" << t;
      }
    }
  }
}

// The check takes its Cholesky path when LLT's reciprocal condition estimate exceeds 1e-8, and
// skips the estimate for a shape whose diagonal dominance is at least 1e-6 of its largest column
// sum (containment.cc, ContainmentChecker::Factor): that is sound only if the estimate is then
// always above the cut. It is at least dominance / column sum (Varah's bound), here on shapes whose
// dominance sits near the threshold, with off-diagonal entries over six decades.
TEST(CheckContainment, DiagonalDominanceImpliesTheConditionEstimate) {
  Rng rng = MakeRng(97, {});
  int dominant = 0;
  for (int n : {1, 2, 3, 5, 10, 40, 100}) {
    for (int k = 0; k < 200; ++k) {
      Mat a(n, n);
      for (int i = 0; i < n; ++i) {
        for (int j = 0; j < i; ++j) {
          a(i, j) = a(j, i) = Uniform(rng, -1, 1) * std::pow(10.0, Uniform(rng, -3, 3));
        }
      }
      for (int i = 0; i < n; ++i) {
        double off = 0;
        for (int j = 0; j < n; ++j) off += j == i ? 0.0 : std::abs(a(i, j));
        // A margin from 1e-7 to 1e-5 of the row's size (1 for an empty row).
        a(i, i) = off + std::pow(10.0, Uniform(rng, -7, -5)) * std::max(2 * off, 1.0);
      }
      double l1 = 0, dominance = kInf;
      for (int c = 0; c < n; ++c) {
        const double sum = a.col(c).tail(n - c).lpNorm<1>() + a.row(c).head(c).lpNorm<1>();
        l1 = std::max(l1, sum);
        dominance = std::min(dominance, 2 * a(c, c) - sum);
      }
      const Eigen::LLT<Mat> llt(a);
      if (llt.info() != Eigen::Success || !(dominance >= 1e-6 * l1)) continue;
      ++dominant;
      EXPECT_GT(llt.rcond(), 1e-8) << "n = " << n << ", dominance " << dominance / l1;
      EXPECT_GE(llt.rcond(), 0.99 * dominance / l1) << "n = " << n;
    }
  }
  EXPECT_GT(dominant, 100);
}

bool SameBits(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

// A shape with semi-axes over `decades` decades in a random basis: cond(P) = 10^(2 decades).
Mat ShapeWithSpread(Rng& rng, int n, double decades, double scale) {
  Vec axes(n);
  for (int i = 0; i < n; ++i) axes(i) = scale * std::pow(10.0, -decades * Uniform(rng, 0, 1));
  axes(0) = scale;
  if (n > 1) axes(n - 1) = scale * std::pow(10.0, -decades);
  const Mat q = testing::RandomOrthogonal(rng, n);
  return q * axes.cwiseAbs2().asDiagonal() * q.transpose();
}

// ContainmentAlgorithm::kFast (fixed-size Cholesky kernels, the condition bound from the inverse
// factor, the resolution formed only when a decision needs it) must give the verdicts and the
// distances of kReference (Eigen's own factorisation, solves and condition estimate, the checker as
// it was before those changes), bit for bit: the verdicts are the guarantee's, the distances a
// published figure. Every shape kind at tiny and huge scales, near and far from the origin, with
// points at and around the centre, inside, on, just inside and just outside the boundary (at the
// scale of the tolerance and of the resolution), far outside and off a flat set's range; and
// shapes whose condition spreads from well conditioned past the Cholesky cut (10^4 to 10^10), at
// every dimension of the fixed-size kernels and beyond them.
TEST(CheckContainment, FastAndReferenceAlgorithmsAgreeBitForBit) {
  Rng rng = MakeRng(20240501, {StableHash("fast-vs-reference")});
  int cases = 0, verdicts[3] = {0, 0, 0};
  auto compare = [&](const Ellipsoid& set, const Vec& x, const std::string& what) {
    const int n = set.dim();
    ContainmentChecker fast(n, ContainmentAlgorithm::kFast);
    ContainmentChecker reference(n, ContainmentAlgorithm::kReference);
    const ContainmentCheck a = fast.Check(set, x);
    const ContainmentCheck b = reference.Check(set, x);
    ++cases;
    ++verdicts[static_cast<int>(b.verdict)];
    EXPECT_EQ(a.verdict, b.verdict) << what;
    EXPECT_TRUE(SameBits(a.distance, b.distance))
        << what << ": " << a.distance << " against " << b.distance;
    EXPECT_TRUE(SameBits(fast.NormalizedDistance(set, x), reference.NormalizedDistance(set, x)))
        << what;
  };
  const std::vector<double> radii = {0.0,       1e-12,     0.5,      1 - 1e-9, 1.0,
                                     1 + 1e-12, 1 + 5e-10, 1 + 1e-9, 1 + 2e-9, 1 + 1e-6,
                                     1.5,       10.0,      1e6};
  for (int n = 1; n <= 12; ++n) {
    for (int kind = 0; kind < testing::kNumShapeKinds; ++kind) {
      for (int repeat = 0; repeat < 3; ++repeat) {
        const double scale = repeat == 0 ? 1e-150 : (repeat == 1 ? 1e150 : RandomScale(rng));
        for (double far : {0.0, 1e9}) {
          FactoredSet s = RandomSet(rng, n, static_cast<ShapeKind>(kind), scale);
          s.center += Vec::Constant(n, far * scale);
          const Ellipsoid set = s.set();
          const int k = static_cast<int>(s.factor.cols());
          const std::string what = "n = " + std::to_string(n) + ", " +
                                   testing::ShapeKindName(static_cast<ShapeKind>(kind)) +
                                   ", scale " + std::to_string(scale) + (far > 0 ? ", far" : "");
          for (double radius : radii) {
            const Vec z = k > 0 ? Vec(radius * UniformOnSphere(rng, k)) : Vec();
            compare(set, k > 0 ? Vec(s.center + s.factor * z) : s.center,
                    what + ", radius " + std::to_string(radius));
          }
          // Off the range of a flat set (and anywhere for a full one), and a random offset.
          compare(set, Vec(s.center + 1e-3 * scale * testing::RandomGaussian(rng, n, 1)),
                  what + ", off");
          compare(set, Vec(s.center + scale * testing::RandomGaussian(rng, n, 1)),
                  what + ", random");
          // A few ulps from the boundary, where the resolution decides.
          const Vec boundary = BoundaryPoint(rng, s);
          compare(set, Vec(boundary * (1 + 4 * kUnitRoundoff)), what + ", boundary + ulps");
        }
      }
    }
    // Sets far from the origin whose largest semi-axis is near kResolvableRatio times the
    // position resolution, where resolvability decides between contained and unresolved.
    for (double ratio : {0.25, 0.5, 0.9, 0.99, 1.01, 1.1, 2.0, 10.0}) {
      for (double magnitude : {1e6, 1e200}) {
        const Vec center = magnitude * (Vec::Ones(n) + 0.1 * testing::RandomGaussian(rng, n, 1));
        const double r = PositionResolution(center, center);
        const Mat shape = ShapeWithSpread(rng, n, 1.0, ratio * kResolvableRatio * r);
        const Ellipsoid set = Ellipsoid::Unchecked(center, shape);
        const Mat factor = testing::SymmetricSquareRoot(shape);
        const std::string what = "n = " + std::to_string(n) + ", semi-axis " +
                                 std::to_string(ratio) + " x the resolvable size at " +
                                 std::to_string(magnitude);
        for (double radius : {0.0, 0.5, 1.0, 1.5, 3.0}) {
          compare(set, Vec(center + factor * (radius * UniformOnSphere(rng, n))),
                  what + ", radius " + std::to_string(radius));
        }
      }
    }
    // Condition numbers from 10^4 past the cut at 10^8 (the bound decides the first, the estimate
    // the others), at scales 1e-100, 1 and 1e100.
    for (double decades : {2.0, 3.0, 3.5, 4.0, 4.5, 5.0}) {
      for (double scale : {1e-100, 1.0, 1e100}) {
        const Ellipsoid set = Ellipsoid::Unchecked(scale * testing::RandomGaussian(rng, n, 1),
                                                   ShapeWithSpread(rng, n, decades, scale));
        const Mat factor = testing::SymmetricSquareRoot(set.shape());
        const std::string what = "n = " + std::to_string(n) + ", cond 10^" +
                                 std::to_string(2 * decades) + ", scale " + std::to_string(scale);
        for (double radius : radii) {
          compare(set, Vec(set.center() + factor * (radius * UniformOnSphere(rng, n))),
                  what + ", radius " + std::to_string(radius));
        }
      }
    }
  }
  EXPECT_GT(cases, 5000);
  // Every verdict occurs.
  EXPECT_GT(verdicts[static_cast<int>(Containment::kContained)], 1000);
  EXPECT_GT(verdicts[static_cast<int>(Containment::kMissed)], 1000);
  EXPECT_GT(verdicts[static_cast<int>(Containment::kUnresolved)], 10);
}

TEST(CheckContainment, ContainsIsTheVerdict) {
  const Ellipsoid set = Interval(1e20, 1e-4);
  EXPECT_FALSE(set.Contains(Vec::Constant(1, 1e20)));  // unresolved
  EXPECT_TRUE(Interval(1e20, 1e8).Contains(Vec::Constant(1, 1e20)));
  EXPECT_FALSE(set.Contains(Vec::Constant(1, 2e20)));
}

}  // namespace
}  // namespace bb
