// The no-allocation contract of ContainmentChecker (core/containment.h): after construction, its
// checks allocate nothing on any path (the Cholesky fast path and its bounds, the exact distance,
// ill-conditioned, degenerate and zero shapes, unresolved sets far from the origin), and a reused
// workspace gives what a fresh one gives, bit for bit, whatever it checked before.
#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <vector>

#include "bb/core/containment.h"
#include "core/set_sampling.h"
#include "support/alloc_counter.h"

namespace bb {
namespace {

bool SameBits(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

struct Case {
  Ellipsoid set;
  Vec point;
};

// Every shape kind at a random scale, near the origin and far from it, with points inside, on,
// just outside and far outside the set, and off its range; and a speck far from the origin.
std::vector<Case> Cases(int n, Rng& rng) {
  std::vector<Case> cases;
  for (int kind = 0; kind < testing::kNumShapeKinds; ++kind) {
    for (int far = 0; far < 2; ++far) {
      const double scale = testing::RandomScale(rng);
      testing::FactoredSet s =
          testing::RandomSet(rng, n, static_cast<testing::ShapeKind>(kind), scale);
      if (far == 1) s.center += Vec::Constant(n, 1e9 * scale);
      const Ellipsoid set = s.set();
      const int k = static_cast<int>(s.factor.cols());
      for (double radius : {0.0, 0.5, 1.0, 1 + 1e-10, 1 + 1e-6, 1.5, 10.0}) {
        const Vec z = k > 0 ? Vec(radius * UniformOnSphere(rng, k)) : Vec();
        const Vec along = k > 0 ? Vec(s.factor * z) : Vec(radius * scale * Vec::Ones(n));
        cases.push_back({set, s.center + along});
      }
      cases.push_back({set, testing::BoundaryPoint(rng, s) +
                                1e-3 * scale * testing::RandomGaussian(rng, n, 1)});
    }
  }
  // A set far thinner than the rounding of where it is: not resolvable.
  const Vec far_centre = Vec::Constant(n, 1e6);
  const Ellipsoid speck = Ellipsoid::Ball(far_centre, 1e-14);
  cases.push_back({speck, far_centre});
  cases.push_back({speck, far_centre + Vec::Constant(n, 1e-15)});
  return cases;
}

TEST(ContainmentAllocation, CheckerAllocatesNothingOnAnyPath) {
  for (int n : {2, 4, 40}) {
    Rng rng = MakeRng(83, {static_cast<std::uint64_t>(n)});
    const std::vector<Case> cases = Cases(n, rng);
    // What fresh workspaces give.
    std::vector<ContainmentCheck> expected;
    std::vector<double> expected_distance;
    for (const Case& c : cases) {
      expected.push_back(ContainmentChecker(n).Check(c.set, c.point));
      expected_distance.push_back(ContainmentChecker(n).NormalizedDistance(c.set, c.point));
    }
    std::vector<ContainmentCheck> got(cases.size());
    std::vector<double> got_distance(cases.size());
    ContainmentChecker checker(n);
    {
      testing::AllocationScope scope;
      for (std::size_t i = 0; i < cases.size(); ++i) {
        got[i] = checker.Check(cases[i].set, cases[i].point);
        got_distance[i] = checker.NormalizedDistance(cases[i].set, cases[i].point);
      }
      EXPECT_EQ(scope.count(), 0) << "n = " << n;
    }
    int verdicts[3] = {0, 0, 0};
    for (std::size_t i = 0; i < cases.size(); ++i) {
      EXPECT_EQ(got[i].verdict, expected[i].verdict) << "n = " << n << ", case " << i;
      EXPECT_TRUE(SameBits(got[i].distance, expected[i].distance)) << "n = " << n << ", " << i;
      EXPECT_TRUE(SameBits(got_distance[i], expected_distance[i])) << "n = " << n << ", " << i;
      ++verdicts[static_cast<int>(got[i].verdict)];
    }
    // The sweep reaches every verdict.
    EXPECT_GT(verdicts[static_cast<int>(Containment::kContained)], 0) << n;
    EXPECT_GT(verdicts[static_cast<int>(Containment::kMissed)], 0) << n;
    EXPECT_GT(verdicts[static_cast<int>(Containment::kUnresolved)], 0) << n;
  }
}

// A checker used on sets of other dimensions resizes itself and still gives the fresh results; so
// do the free functions, which share the thread's checker.
TEST(ContainmentAllocation, CheckerFollowsTheDimension) {
  ContainmentChecker checker(3);
  Rng rng = MakeRng(89, {});
  for (int n : {3, 1, 5, 3, 2}) {
    for (const Case& c : Cases(n, rng)) {
      const ContainmentCheck got = checker.Check(c.set, c.point);
      const ContainmentCheck expected = ContainmentChecker(n).Check(c.set, c.point);
      const ContainmentCheck shared = CheckContainment(c.set, c.point);
      EXPECT_EQ(got.verdict, expected.verdict) << n;
      EXPECT_TRUE(SameBits(got.distance, expected.distance)) << n;
      EXPECT_EQ(shared.verdict, expected.verdict) << n;
      EXPECT_TRUE(SameBits(shared.distance, expected.distance)) << n;
      EXPECT_TRUE(SameBits(c.set.NormalizedDistance(c.point),
                           ContainmentChecker(n).NormalizedDistance(c.set, c.point)))
          << n;
      EXPECT_EQ(checker.dim(), n);
    }
  }
  EXPECT_THROW(ContainmentChecker(-1), std::invalid_argument);
  const Ellipsoid set = Ellipsoid::Ball(Vec::Zero(2), 1);
  EXPECT_THROW(checker.Check(set, Vec::Zero(3)), std::invalid_argument);
}

}  // namespace
}  // namespace bb
