#include "bb/core/box.h"

#include <gtest/gtest.h>

#include <cmath>

#include "bb/core/ellipsoid.h"
#include "core/set_sampling.h"

namespace bb {
namespace {

using testing::InSet;

// Every vertex c + sum_i s_i q_i e_i, s_i = +-1.
std::vector<Vec> Vertices(const Box& box) {
  const int n = box.dim();
  std::vector<Vec> out;
  for (long mask = 0; mask < (1L << n); ++mask) {
    Vec v = box.Center();
    for (int i = 0; i < n; ++i) v(i) += ((mask >> i) & 1 ? 1 : -1) * box.HalfWidths()(i);
    out.push_back(v);
  }
  return out;
}

TEST(Box, ConstructorChecksItsInvariants) {
  EXPECT_THROW(Box(Vec::Zero(2), Vec::Zero(3)), std::invalid_argument);
  EXPECT_THROW(Box(Vec::Ones(2), Vec::Zero(2)), std::invalid_argument);
  Vec nan = Vec::Zero(2);
  nan(0) = std::nan("");
  EXPECT_THROW(Box(nan, Vec::Ones(2)), std::invalid_argument);
  EXPECT_THROW(Box::Centered(Vec::Zero(2), -Vec::Ones(2)), std::invalid_argument);
  const Box box = Box::Centered(Vec::Ones(2), Vec::Constant(2, 0.5));
  EXPECT_EQ(box.lower(), Vec::Constant(2, 0.5));
  EXPECT_EQ(box.upper(), Vec::Constant(2, 1.5));
}

TEST(Box, ContainsUsesARelativeSlack) {
  const Box box(Vec::Constant(1, 1e6), Vec::Constant(1, 2e6));
  EXPECT_TRUE(box.Contains(Vec::Constant(1, 2e6 * (1 + 1e-10))));
  EXPECT_FALSE(box.Contains(Vec::Constant(1, 2e6 * (1 + 1e-8))));
  EXPECT_FALSE(box.Contains(Vec::Constant(1, std::nan(""))));
}

TEST(Box, EnclosingEllipsoidsContainEveryVertex) {
  Rng rng = MakeRng(11, {});
  for (int trial = 0; trial < 200; ++trial) {
    const int n = 1 + trial % 10;
    const double scale = testing::RandomScale(rng);
    Vec q(n);
    for (int i = 0; i < n; ++i)
      q(i) = Uniform(rng, 0, 1) < 0.2 ? 0.0 : scale * Uniform(rng, 0.01, 1);
    const Box box = Box::Centered(scale * testing::RandomGaussian(rng, n, 1), q);
    const Ellipsoid min_trace = box.MinTraceEnclosingEllipsoid();
    const Ellipsoid min_volume = box.MinVolumeEnclosingEllipsoid();
    for (const Vec& v : Vertices(box)) {
      EXPECT_TRUE(InSet(min_trace, v)) << "n=" << n;
      EXPECT_TRUE(InSet(min_volume, v)) << "n=" << n;
      // The minimum-volume ellipsoid passes through the vertices (when full-dimensional).
      if (q.minCoeff() > 0) {
        EXPECT_NEAR(min_volume.NormalizedDistance(v), 1.0, 1e-9);
      }
    }
    for (int i = 0; i < 50; ++i) {
      Vec x = box.Center();
      for (int j = 0; j < n; ++j) x(j) += Uniform(rng, -1, 1) * q(j);
      EXPECT_TRUE(InSet(min_trace, x));
      EXPECT_TRUE(InSet(min_volume, x));
    }
    // Known closed forms, and min-trace really has the smaller trace (Cauchy-Schwarz).
    EXPECT_NEAR(min_trace.Trace(), q.sum() * q.sum(), 1e-12 * q.sum() * q.sum());
    EXPECT_NEAR(min_volume.Trace(), n * q.squaredNorm(), 1e-12 * n * q.squaredNorm());
    EXPECT_LE(min_trace.Trace(), min_volume.Trace() * (1 + 1e-12));
  }
}

TEST(Box, MinTraceEllipsoidIsTightAlongEveryAxis) {
  // 2-D: q = (1, 2): P = 3 diag(1, 2); the ellipse's semi-axes are sqrt(3) and sqrt(6).
  const Box box = Box::Centered(Vec::Zero(2), (Vec(2) << 1, 2).finished());
  const Ellipsoid e = box.MinTraceEnclosingEllipsoid();
  EXPECT_NEAR(e.shape()(0, 0), 3.0, 1e-15);
  EXPECT_NEAR(e.shape()(1, 1), 6.0, 1e-15);
  EXPECT_EQ(e.shape()(0, 1), 0.0);
}

}  // namespace
}  // namespace bb
