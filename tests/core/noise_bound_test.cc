#include "bb/core/noise_bound.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "core/set_sampling.h"

namespace bb {
namespace {

TEST(NoiseBound, RejectsBadBounds) {
  EXPECT_THROW(NoiseBound::MakeBox((Vec(2) << 1, -1).finished()), std::invalid_argument);
  EXPECT_THROW(NoiseBound::MakeBox((Vec(1) << std::nan("")).finished()), std::invalid_argument);
  Mat indefinite(2, 2);
  indefinite << 1, 2, 2, 1;
  EXPECT_THROW(NoiseBound::MakeEllipsoid(indefinite), std::invalid_argument);
  EXPECT_THROW(NoiseBound::MakeEllipsoid(Mat::Identity(2, 3)), std::invalid_argument);
}

TEST(NoiseBound, BoxGauge) {
  const NoiseBound box = NoiseBound::MakeBox((Vec(3) << 1, 2, 0).finished());
  EXPECT_TRUE(box.is_box());
  EXPECT_EQ(box.kind(), NoiseBound::Kind::kBox);
  EXPECT_EQ(ToString(box.kind()), "box");
  EXPECT_DOUBLE_EQ(box.Gauge((Vec(3) << 0.5, -2, 0).finished()), 1.0);  // 0/0 = 0
  EXPECT_DOUBLE_EQ(box.Gauge((Vec(3) << 0.5, 1, 0).finished()), 0.5);
  EXPECT_EQ(box.Gauge((Vec(3) << 0, 0, 1e-300).finished()),
            std::numeric_limits<double>::infinity());
  EXPECT_FALSE(box.Contains((Vec(3) << std::nan(""), 0, 0).finished()));
  EXPECT_TRUE(box.Contains((Vec(3) << 1, 2, 0).finished()));
  EXPECT_FALSE(box.Contains((Vec(3) << 1.001, 2, 0).finished()));
  EXPECT_EQ(box.half_widths(), (Vec(3) << 1, 2, 0).finished());
}

TEST(NoiseBound, EllipsoidGauge) {
  Mat q(2, 2);
  q << 4, 0, 0, 1;
  const NoiseBound e = NoiseBound::MakeEllipsoid(q);
  EXPECT_FALSE(e.is_box());
  EXPECT_EQ(ToString(e.kind()), "ellipsoid");
  EXPECT_NEAR(e.Gauge((Vec(2) << 2, 0).finished()), 1.0, 1e-15);
  EXPECT_NEAR(e.Gauge((Vec(2) << 0, 0.5).finished()), 0.5, 1e-15);
  EXPECT_NEAR(e.half_widths()(0), 2.0, 1e-15);
  EXPECT_NEAR(e.half_widths()(1), 1.0, 1e-15);
  // Degenerate: a segment along e_1.
  Mat seg = Mat::Zero(2, 2);
  seg(0, 0) = 1;
  const NoiseBound flat = NoiseBound::MakeEllipsoid(seg);
  EXPECT_NEAR(flat.Gauge((Vec(2) << 0.5, 0).finished()), 0.5, 1e-15);
  EXPECT_EQ(flat.Gauge((Vec(2) << 0, 0.1).finished()), std::numeric_limits<double>::infinity());
}

TEST(NoiseBound, MinTraceShapeContainsTheSet) {
  Rng rng = MakeRng(21, {});
  for (int trial = 0; trial < 50; ++trial) {
    const int n = 1 + trial % 8;
    Vec q(n);
    for (int i = 0; i < n; ++i) q(i) = Uniform(rng, 0, 2);
    const NoiseBound box = NoiseBound::MakeBox(q);
    const Ellipsoid enclosing(Vec::Zero(n), box.MinTraceShape());
    for (int i = 0; i < 100; ++i) {
      Vec v(n);
      for (int j = 0; j < n; ++j) v(j) = (Uniform(rng, 0, 1) < 0.5 ? -1 : 1) * q(j);  // vertex
      EXPECT_TRUE(testing::InSet(enclosing, v));
    }
    const Mat shape = testing::RandomFactor(rng, n, testing::ShapeKind::kFull, 1.0);
    const NoiseBound ell = NoiseBound::MakeEllipsoid(shape * shape.transpose());
    EXPECT_TRUE(ell.MinTraceShape().isApprox(shape * shape.transpose()));
  }
}

TEST(NoiseBound, UniformCovarianceMatchesSampling) {
  // Analytic values, then a Monte Carlo check at a fixed seed: with N = 40000 samples the relative
  // standard error of a variance estimate is ~sqrt(2 / N) < 1%; 5% is a > 5 sigma tolerance.
  const NoiseBound box = NoiseBound::MakeBox((Vec(2) << 1, 3).finished());
  EXPECT_NEAR(box.UniformCovariance()(0, 0), 1.0 / 3, 1e-15);
  EXPECT_NEAR(box.UniformCovariance()(1, 1), 3.0, 1e-15);
  Mat q(3, 3);
  q << 4, 1, 0, 1, 2, 0, 0, 0, 1;
  const NoiseBound ell = NoiseBound::MakeEllipsoid(q);
  EXPECT_TRUE(ell.UniformCovariance().isApprox(q / 5));
  Rng rng = MakeRng(22, {});
  const Eigen::LLT<Mat> llt(q);
  Mat sum = Mat::Zero(3, 3);
  const int kSamples = 40000;
  for (int i = 0; i < kSamples; ++i) {
    const Vec w = llt.matrixL() * UniformInBall(rng, 3);
    sum += w * w.transpose();
  }
  const Mat estimate = sum / kSamples;
  const Mat expected = ell.UniformCovariance();
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(estimate(i, i), expected(i, i), 0.05 * expected(i, i));
}

}  // namespace
}  // namespace bb
