// The strip intersector's root finder (core/src/polynomial_roots.h, internal to bb_core): the
// closed-form start for the trace cubic against the trigonometric formula, and the root found from
// that start against the one found from the generic bound on every root.
#include "polynomial_roots.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "bb/core/random.h"

namespace bb::intersection_internal {
namespace {

// The largest root of u^3 + p u + q with three real roots, by the trigonometric formula in full
// double precision (std::acos, std::cos).
double TrigonometricLargestRoot(double p, double q) {
  const double w = std::sqrt(-p / 3);
  const double x = std::clamp(-q / (2 * w * w * w), -1.0, 1.0);
  return 2 * w * std::cos(std::acos(x) / 3);
}

TEST(PolynomialRoots, DepressedCubicEstimateIsWithinItsStatedError) {
  Rng rng = MakeRng(41, {});
  double worst = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    // Three real roots: p < 0 and |q| <= 2 (-p / 3)^{3/2}; scales from 1e-6 to 1e6.
    const double scale = std::pow(10.0, Uniform(rng, -6, 6));
    const double p = -scale * Uniform(rng, 1e-3, 1);
    const double q_max = 2 * std::pow(-p / 3, 1.5);
    const double q = q_max * Uniform(rng, -1, 1);
    const double estimate = DepressedCubicLargestRoot(p, q);
    const double exact = TrigonometricLargestRoot(p, q);
    worst = std::max(worst, std::abs(estimate - exact) / exact);
  }
  // The fit's maximum relative error is 1.4e-7; rounding adds a few ulps.
  EXPECT_LT(worst, 1.5e-7);
  // One real root (|x| > 1), or p >= 0: no estimate.
  EXPECT_EQ(DepressedCubicLargestRoot(-3, 2.5), 0.0);
  EXPECT_EQ(DepressedCubicLargestRoot(1, 0.5), 0.0);
  EXPECT_EQ(DepressedCubicLargestRoot(0, 0.5), 0.0);
}

// Random cubics of the strip's trace form (c3 = rho m, c2 = 3 c3; strip_intersector.cc): from
// the closed-form start and from the generic bound, Newton must end at the same last sign change.
TEST(PolynomialRoots, ShiftedDepressedStartFindsTheSameRoot) {
  Rng rng = MakeRng(42, {});
  int with_root = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    const double rho = std::pow(10.0, Uniform(rng, -4, 2));
    const double m = Uniform(rng, 1e-6, 1);
    const double delta = Uniform(rng, -1, 1);
    const double c3 = rho * m;
    const double c2 = 3 * rho * m;
    const double c1 = 2 * rho + (1 - delta) * (2 * m - 1) - m;
    const double c0 = -(1 - m + delta);
    const double generic = LastSignChange(c3, c2, c1, c0, false);
    const double shifted = LastSignChange(c3, c2, c1, c0, true);
    if (generic == 0) {
      EXPECT_EQ(shifted, 0.0) << "trial " << trial;
      continue;
    }
    ++with_root;
    // Each is within ~1e-12 relative of the root (the stopping rule, polynomial_roots.cc).
    EXPECT_NEAR(shifted, generic, 1e-10 * generic) << "trial " << trial;
    // And it is the last sign change: negative just left of it, positive just right.
    auto value = [&](double t) { return ((c3 * t + c2) * t + c1) * t + c0; };
    EXPECT_LE(value(shifted * (1 - 1e-8)), 0) << "trial " << trial;
    EXPECT_GE(value(shifted * (1 + 1e-8)), 0) << "trial " << trial;
  }
  EXPECT_GT(with_root, 10000);
}

}  // namespace
}  // namespace bb::intersection_internal
