// The set operations used in estimator hot paths allocate nothing after construction.
#include <gtest/gtest.h>

#include "bb/core/intersection.h"
#include "bb/core/minkowski.h"
#include "core/set_sampling.h"
#include "support/alloc_counter.h"

namespace bb {
namespace {

TEST(SetsAllocation, HotPathOperationsDoNotAllocate) {
  for (int n : {1, 4, 16, 64}) {
    const int p = n > 1 ? n / 2 : 1;
    Rng rng = MakeRng(61, {static_cast<std::uint64_t>(n)});
    const Mat f = testing::RandomFactor(rng, n, testing::ShapeKind::kFull, 1.0);
    const Mat prior = f * f.transpose() + Mat::Identity(n, n);
    const Mat c_mat = testing::RandomGaussian(rng, p, n);
    const Mat r_mat = 0.01 * Mat::Identity(p, p);
    const Vec a = testing::RandomGaussian(rng, n, 1);
    const Vec y = c_mat * testing::RandomGaussian(rng, n, 1) * 0.1;
    const Vec g = testing::RandomGaussian(rng, n, 1);
    MinkowskiSumBuilder builder(n, 2, n + 1);
    StripIntersector strip(n);
    EllipsoidalIntersector ellipsoidal(n, p);
    Vec center = Vec::Zero(n);
    Mat shape = prior;
    Mat out(n, n);
    Vec pa(n);
    int updated = 0;
    testing::AllocationScope scope;
    for (int step = 0; step < 20; ++step) {
      for (SetCriterion criterion : {SetCriterion::kMinTrace, SetCriterion::kMinDeterminant}) {
        builder.Clear();
        builder.AddShape(shape);
        builder.AddShape(prior);
        builder.AddSegment(g);
        for (int i = 0; i < n; ++i) builder.AddAxisSegment(i, 0.1 * (i + 1));
        builder.Finish(criterion, out);
        shape = out / out.trace();
        center.setZero();
        // A strip through the middle and an offset measurement: both cut the set.
        pa.noalias() = shape * a;  // into preallocated storage: the test must not allocate either
        const double spread = std::sqrt(a.dot(pa));
        updated +=
            strip.Intersect(center, shape, a, 0.3 * spread, 0.2 * spread, criterion).status ==
                    IntersectionStatus::kUpdated
                ? 1
                : 0;
        updated += ellipsoidal.Intersect(center, shape, c_mat, y, r_mat, criterion).status ==
                           IntersectionStatus::kUpdated
                       ? 1
                       : 0;
      }
    }
    EXPECT_EQ(scope.count(), 0) << "n=" << n;
    EXPECT_GT(updated, 0);
  }
}

}  // namespace
}  // namespace bb
