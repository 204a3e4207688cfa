#include "bb/envs/noise.h"

#include <gtest/gtest.h>

#include <boost/math/distributions/normal.hpp>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "bb/core/error.h"
#include "bb/core/random.h"

namespace bb {
namespace {

// Gauges of points built from a few flops on the semi-axes: exact up to round-off, far below the
// containment tolerance.
constexpr double kGaugeTol = 1e-9;

// Statistical checks use this many standard errors: a false alarm has probability below 1e-6 per
// entry under the normal approximation, and the seeds are fixed.
constexpr double kSigmas = 5.0;

Mat RandomSpd(int d, int rank, double scale, Rng& rng) {
  Mat g(d, rank);
  for (int j = 0; j < rank; ++j) {
    for (int i = 0; i < d; ++i) g(i, j) = StandardNormal(rng);
  }
  Eigen::HouseholderQR<Mat> qr(g);
  const Mat u = qr.householderQ() * Mat::Identity(d, rank);
  Vec lambda(rank);
  for (int i = 0; i < rank; ++i) lambda(i) = scale * scale * Uniform(rng, 0.1, 1.0);
  Mat q = u * lambda.asDiagonal() * u.transpose();
  return (q + q.transpose()) / 2;
}

struct NamedBound {
  std::string label;
  NoiseBound bound;
};

// Boxes and ellipsoids over dimensions 1..8, degenerate ones (zero half-widths, rank-deficient
// shapes) and scales 1e-6 .. 1e6.
std::vector<NamedBound> TestBounds() {
  Rng rng = MakeRng(2024, {1});
  std::vector<NamedBound> out;
  for (int d : {1, 2, 3, 8}) {
    for (double scale : {1e-6, 1.0, 1e6}) {
      Vec q(d);
      for (int i = 0; i < d; ++i) q(i) = scale * Uniform(rng, 0.1, 1.0);
      out.push_back(
          {"box d=" + std::to_string(d) + " s=" + std::to_string(scale), NoiseBound::MakeBox(q)});
      out.push_back({"ellipsoid d=" + std::to_string(d) + " s=" + std::to_string(scale),
                     NoiseBound::MakeEllipsoid(RandomSpd(d, d, scale, rng))});
    }
  }
  Vec q(4);
  q << 0.5, 0.0, 2.0, 0.0;
  out.push_back({"box with zero widths", NoiseBound::MakeBox(q)});
  out.push_back(
      {"flat ellipsoid d=5 rank=2", NoiseBound::MakeEllipsoid(RandomSpd(5, 2, 1.0, rng))});
  return out;
}

std::vector<std::string> GeneratorNames() {
  std::vector<std::string> names;
  for (const auto& info : NoiseGenerators()) names.push_back(info.name);
  return names;
}

// Sample covariance of `samples` (zero-mean model) compared entrywise with `expected`, within
// kSigmas standard errors estimated from the same samples.
void ExpectCovariance(const std::vector<Vec>& samples, const Mat& expected,
                      const std::string& label) {
  const auto d = expected.rows();
  const auto count = static_cast<double>(samples.size());
  for (Eigen::Index i = 0; i < d; ++i) {
    for (Eigen::Index j = 0; j <= i; ++j) {
      double sum = 0;
      double sum2 = 0;
      for (const Vec& w : samples) {
        const double product = w(i) * w(j);
        sum += product;
        sum2 += product * product;
      }
      const double mean = sum / count;
      const double se = std::sqrt(std::max(sum2 / count - mean * mean, 0.0) / count);
      EXPECT_NEAR(mean, expected(i, j), kSigmas * se + 1e-15)
          << label << " entry (" << i << ", " << j << ")";
    }
  }
}

TEST(NoiseGeneratorsTest, ListsTheSevenGenerators) {
  EXPECT_EQ(GeneratorNames(),
            (std::vector<std::string>{"uniform", "boundary", "vertex", "truncated-gaussian",
                                      "bimodal", "sinusoid", "bias"}));
  for (const auto& info : NoiseGenerators()) {
    EXPECT_FALSE(info.description.empty()) << info.name;
    for (const auto& spec : info.params) EXPECT_FALSE(spec.help.empty()) << spec.name;
  }
}

TEST(NoiseGeneratorsTest, EverySampleOfEveryGeneratorIsInsideItsBound) {
  const std::vector<NamedBound> bounds = TestBounds();
  for (const std::string& name : GeneratorNames()) {
    // Parameters at the edges of their ranges too.
    std::vector<RawParams> settings = {RawParams{}};
    if (name == "truncated-gaussian") {
      settings = {RawParams{{"sigma", "0.001"}}, RawParams{{"sigma", "3"}}, RawParams{}};
    }
    if (name == "bimodal") {
      settings = {RawParams{{"spread", "0"}}, RawParams{{"spread", "1"}}, RawParams{}};
    }
    if (name == "bias") {
      settings = {RawParams{{"fraction", "-1"}}, RawParams{{"fraction", "0.3"}}, RawParams{}};
    }
    if (name == "sinusoid") {
      settings = {RawParams{{"period", "7.3"}, {"phase_step", "0.4"}}, RawParams{}};
    }
    for (const RawParams& raw : settings) {
      const auto generator = MakeNoiseGenerator(name, raw);
      Rng rng = MakeRng(7, {StableHash(name)});
      for (const NamedBound& nb : bounds) {
        double worst = 0;
        for (int t = 0; t < 300; ++t) {
          const Vec w = generator->Sample(nb.bound, t, rng);
          ASSERT_EQ(w.size(), nb.bound.dim());
          ASSERT_TRUE(w.allFinite()) << name << " " << nb.label;
          worst = std::max(worst, nb.bound.Gauge(w));
        }
        EXPECT_LE(worst, 1 + kContainmentTol) << name << " on " << nb.label;
      }
    }
  }
}

TEST(NoiseGeneratorsTest, SamplesAreDeterministicInTheRngState) {
  const NoiseBound bound = NoiseBound::MakeEllipsoid(Mat::Identity(3, 3) * 0.5);
  for (const std::string& name : GeneratorNames()) {
    const auto generator = MakeNoiseGenerator(name, {});
    Rng a = MakeRng(11, {});
    Rng b = MakeRng(11, {});
    for (int t = 0; t < 50; ++t) {
      EXPECT_TRUE(generator->Sample(bound, t, a) == generator->Sample(bound, t, b)) << name;
    }
  }
}

TEST(NoiseGeneratorsTest, WorstCaseGeneratorsStartOnTheBoundary) {
  for (const std::string& name : GeneratorNames()) {
    const bool expected = name == "boundary" || name == "vertex" || name == "bias";
    EXPECT_EQ(MakeNoiseGenerator(name, {})->initial_on_boundary(), expected) << name;
  }
}

TEST(BoundaryNoiseTest, SamplesHaveGaugeOne) {
  const auto generator = MakeNoiseGenerator("boundary", {});
  Rng rng = MakeRng(3, {});
  for (const NamedBound& nb : TestBounds()) {
    for (int t = 0; t < 200; ++t) {
      EXPECT_NEAR(nb.bound.Gauge(generator->Sample(nb.bound, t, rng)), 1.0, kGaugeTol) << nb.label;
    }
  }
}

TEST(BoundaryNoiseTest, BoxFacesAreAllVisited) {
  const NoiseBound box = NoiseBound::MakeBox(Vec::Constant(3, 1.0));
  const auto generator = MakeNoiseGenerator("boundary", {});
  Rng rng = MakeRng(5, {});
  std::vector<int> hits(6, 0);
  for (int t = 0; t < 600; ++t) {
    const Vec w = generator->Sample(box, t, rng);
    for (int i = 0; i < 3; ++i) {
      if (std::abs(w(i)) == 1.0) ++hits[static_cast<std::size_t>(2 * i + (w(i) > 0 ? 1 : 0))];
    }
  }
  // Each of the 6 faces gets 1/6 of the samples: 100 expected, sd ~9.1.
  for (int h : hits) EXPECT_NEAR(h, 100, kSigmas * 9.2);
}

TEST(VertexNoiseTest, BoxSamplesAreCornersAndEllipsoidSamplesAreSemiAxes) {
  const auto generator = MakeNoiseGenerator("vertex", {});
  Rng rng = MakeRng(4, {});
  for (const NamedBound& nb : TestBounds()) {
    for (int t = 0; t < 100; ++t) {
      const Vec w = generator->Sample(nb.bound, t, rng);
      if (nb.bound.is_box()) {
        EXPECT_TRUE(w.cwiseAbs() == nb.bound.half_widths()) << nb.label;
        continue;
      }
      // w = +- sqrt(lambda) v: an eigenvector of Q with eigenvalue |w|^2.
      const Mat& q = nb.bound.ellipsoid_shape();
      const double norm2 = w.squaredNorm();
      EXPECT_LE((q * w - norm2 * w).norm(), kGaugeTol * q.norm() * w.norm()) << nb.label;
      EXPECT_NEAR(nb.bound.Gauge(w), 1.0, kGaugeTol) << nb.label;
    }
  }
}

TEST(BiasNoiseTest, ConstantOffsetAtTheAnchorPoint) {
  const auto generator = MakeNoiseGenerator("bias", {{"fraction", "0.75"}});
  Rng rng = MakeRng(4, {});
  for (const NamedBound& nb : TestBounds()) {
    const Vec first = generator->Sample(nb.bound, 0, rng);
    for (int t = 1; t < 20; ++t) EXPECT_TRUE(generator->Sample(nb.bound, t, rng) == first);
    EXPECT_NEAR(nb.bound.Gauge(first), 0.75, kGaugeTol) << nb.label;
    if (nb.bound.is_box()) {
      EXPECT_TRUE(first == 0.75 * nb.bound.half_widths()) << nb.label;
    } else {
      // The support point in direction (1, ..., 1): sum_i w_i = 0.75 sqrt(1^T Q 1).
      const Mat& q = nb.bound.ellipsoid_shape();
      EXPECT_NEAR(first.sum(), 0.75 * std::sqrt(q.sum()), kGaugeTol * std::sqrt(q.sum()))
          << nb.label;
    }
  }
}

TEST(SinusoidNoiseTest, DeterministicAndAtTheBound) {
  const auto generator = MakeNoiseGenerator(
      "sinusoid", {{"period", "20"}, {"period_step", "4"}, {"phase", "0.3"}, {"phase_step", "1"}});
  const NoiseBound box = NoiseBound::MakeBox((Vec(3) << 1.0, 2.0, 0.5).finished());
  Rng rng = MakeRng(1, {});
  const Rng before = rng;
  double worst = 0;
  for (int t = 0; t < 200; ++t) {
    const Vec w = generator->Sample(box, t, rng);
    for (int i = 0; i < 3; ++i) {
      const double expected =
          box.half_widths()(i) * std::sin(2 * std::numbers::pi * t / (20.0 + 4 * i) + 0.3 + i);
      EXPECT_NEAR(w(i), expected, 1e-12) << "t=" << t << " i=" << i;
    }
    worst = std::max(worst, box.Gauge(w));
  }
  EXPECT_TRUE(rng == before) << "sinusoid must not draw from the rng";
  // Component 0 has period 20: its phases at integer t are pi / 10 apart, so one of them lies
  // within pi / 20 of a peak, where |sin| >= cos(pi / 20).
  EXPECT_GE(worst, std::cos(std::numbers::pi / 20));
}

TEST(SinusoidNoiseTest, EllipsoidGaugeEqualsTheCubeGauge) {
  // The cube-to-ball map keeps the gauge: gauge_ellipsoid(w(t)) = max_i |sin(...)|.
  const auto generator = MakeNoiseGenerator("sinusoid", {{"period", "9"}, {"phase_step", "0.7"}});
  Rng seed_rng = MakeRng(9, {});
  const NoiseBound ellipsoid = NoiseBound::MakeEllipsoid(RandomSpd(4, 4, 1.0, seed_rng));
  const NoiseBound cube = NoiseBound::MakeBox(Vec::Ones(4));
  Rng rng = MakeRng(1, {});
  for (int t = 0; t < 40; ++t) {
    EXPECT_NEAR(ellipsoid.Gauge(generator->Sample(ellipsoid, t, rng)),
                cube.Gauge(generator->Sample(cube, t, rng)), kGaugeTol)
        << t;
  }
}

TEST(BimodalNoiseTest, MassSitsNearTwoOppositeBoundaryPoints) {
  const double spread = 0.2;
  const auto generator = MakeNoiseGenerator("bimodal", {{"spread", "0.2"}});
  Rng rng = MakeRng(8, {});
  for (const NamedBound& nb : TestBounds()) {
    // The anchor is what bias produces at fraction 1.
    Rng unused = MakeRng(0, {});
    const Vec anchor = MakeNoiseGenerator("bias", {})->Sample(nb.bound, 0, unused);
    if (anchor.isZero()) continue;
    int positive = 0;
    const int count = 400;
    for (int t = 0; t < count; ++t) {
      const Vec w = generator->Sample(nb.bound, t, rng);
      const double sign = w.dot(anchor) >= 0 ? 1.0 : -1.0;
      positive += sign > 0 ? 1 : 0;
      // w - s (1 - spread) a = spread u with u in the bound.
      EXPECT_LE(nb.bound.Gauge(w - sign * (1 - spread) * anchor), spread + kGaugeTol) << nb.label;
    }
    // Each sign with probability 1/2: sd = sqrt(count) / 2.
    EXPECT_NEAR(positive, count / 2.0, kSigmas * std::sqrt(count) / 2) << nb.label;
  }
}

TEST(UniformNoiseTest, CovarianceMatchesTheUniformDistribution) {
  const auto generator = MakeNoiseGenerator("uniform", {});
  Rng rng = MakeRng(12, {});
  Rng shape_rng = MakeRng(13, {});
  const std::vector<NoiseBound> bounds = {
      NoiseBound::MakeBox((Vec(3) << 1.0, 0.2, 3.0).finished()),
      NoiseBound::MakeEllipsoid(RandomSpd(3, 3, 1.0, shape_rng))};
  for (const NoiseBound& bound : bounds) {
    std::vector<Vec> samples;
    for (int t = 0; t < 20000; ++t) samples.push_back(generator->Sample(bound, t, rng));
    // Box: diag(q^2 / 3); ellipsoid: Q / (d + 2).
    const Mat expected = bound.is_box()
                             ? Mat((bound.half_widths().array().square() / 3).matrix().asDiagonal())
                             : Mat(bound.ellipsoid_shape() / 5.0);
    ExpectCovariance(samples, expected, bound.is_box() ? "box" : "ellipsoid");
  }
}

// 1-D truncated normal variance, written independently of the chi-square form the library uses:
// sigma^2 (1 - 2 a phi(a) / (2 Phi(a) - 1)), a = 1 / sigma.
double TruncatedNormalVariance(double sigma) {
  const boost::math::normal normal;
  const double a = 1 / sigma;
  return sigma * sigma *
         (1 - 2 * a * boost::math::pdf(normal, a) / (2 * boost::math::cdf(normal, a) - 1));
}

TEST(TruncatedGaussianTest, CovarianceFormula) {
  constexpr double kFormulaTol = 1e-12;  // two special-function evaluations, relative
  const Vec q = (Vec(2) << 1.0, 3.0).finished();
  const NoiseBound box = NoiseBound::MakeBox(q);
  for (double sigma : {0.05, 0.3, 0.5, 1.0, 4.0}) {
    const Mat cov = TruncatedGaussianCovariance(box, sigma);
    const double s2 = TruncatedNormalVariance(sigma);
    EXPECT_NEAR(cov(0, 0), s2, kFormulaTol * s2) << sigma;
    EXPECT_NEAR(cov(1, 1), 9 * s2, kFormulaTol * 9 * s2) << sigma;
    EXPECT_EQ(cov(0, 1), 0.0);
    // Below the uniform covariance, above zero.
    EXPECT_LT(cov(0, 0), 1.0 / 3);
  }
  // Narrow: the truncation removes almost nothing. Wide: the uniform distribution.
  EXPECT_NEAR(TruncatedGaussianCovariance(box, 0.05)(0, 0), 0.0025, 1e-12);
  EXPECT_NEAR(TruncatedGaussianCovariance(box, 1000)(0, 0), 1.0 / 3, 1e-6);
  const NoiseBound ball = NoiseBound::MakeEllipsoid(Mat::Identity(4, 4));
  EXPECT_NEAR(TruncatedGaussianCovariance(ball, 1000)(0, 0), 1.0 / 6, 1e-6);  // Q / (d + 2)
  EXPECT_NEAR(TruncatedGaussianCovariance(ball, 0.05)(0, 0), 0.0025, 1e-12);
  EXPECT_THROW(TruncatedGaussianCovariance(box, 0), std::invalid_argument);
}

TEST(TruncatedGaussianTest, SampleCovarianceMatchesTheFormula) {
  Rng rng = MakeRng(21, {});
  Rng shape_rng = MakeRng(22, {});
  struct Case {
    NoiseBound bound;
    double sigma;
  };
  const std::vector<Case> cases = {
      {NoiseBound::MakeBox((Vec(2) << 1.0, 0.5).finished()), 0.5},
      {NoiseBound::MakeBox((Vec(2) << 1.0, 0.5).finished()), 3.0},
      {NoiseBound::MakeEllipsoid(RandomSpd(3, 3, 2.0, shape_rng)), 0.5},
      {NoiseBound::MakeEllipsoid(RandomSpd(3, 3, 2.0, shape_rng)), 0.1},
  };
  for (const Case& c : cases) {
    const auto generator =
        MakeNoiseGenerator("truncated-gaussian", {{"sigma", std::to_string(c.sigma)}});
    std::vector<Vec> samples;
    for (int t = 0; t < 20000; ++t) samples.push_back(generator->Sample(c.bound, t, rng));
    ExpectCovariance(
        samples, TruncatedGaussianCovariance(c.bound, c.sigma),
        std::string(c.bound.is_box() ? "box" : "ellipsoid") + " sigma=" + std::to_string(c.sigma));
  }
}

TEST(TruncatedGaussianTest, WideGaussianInHighDimensionUsesTheRejectionBranch) {
  // d = 100, sigma = 200: P(chi2_100 <= 1 / sigma^2) ~ 1e-310 underflows, so the radius comes
  // from the rejection branch. Check E|w|^2 = tr Cov.
  const int d = 100;
  const NoiseBound ball = NoiseBound::MakeEllipsoid(Mat::Identity(d, d));
  const auto generator = MakeNoiseGenerator("truncated-gaussian", {{"sigma", "200"}});
  Rng rng = MakeRng(31, {});
  const int count = 2000;
  double sum = 0;
  double sum2 = 0;
  for (int t = 0; t < count; ++t) {
    const double norm2 = generator->Sample(ball, t, rng).squaredNorm();
    ASSERT_LE(norm2, 1 + kContainmentTol);
    sum += norm2;
    sum2 += norm2 * norm2;
  }
  const double mean = sum / count;
  const double se = std::sqrt((sum2 / count - mean * mean) / count);
  EXPECT_NEAR(mean, TruncatedGaussianCovariance(ball, 200).trace(), kSigmas * se);
}

TEST(NoiseGeneratorsTest, UnknownGeneratorListsTheValidOnes) {
  try {
    MakeNoiseGenerator("gaussian", {}, "suite.yaml: scenarios[1].noise");
    FAIL() << "no error";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("suite.yaml: scenarios[1].noise"), std::string::npos) << message;
    EXPECT_NE(message.find("'gaussian'"), std::string::npos) << message;
    EXPECT_NE(
        message.find("uniform, boundary, vertex, truncated-gaussian, bimodal, sinusoid, bias"),
        std::string::npos)
        << message;
  }
}

TEST(NoiseGeneratorsTest, BadParametersNameTheParameter) {
  auto message = [](const std::string& name, const RawParams& raw) -> std::string {
    try {
      MakeNoiseGenerator(name, raw);
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_NE(message("truncated-gaussian", {{"sigma", "0"}}).find("truncated-gaussian: sigma"),
            std::string::npos);
  EXPECT_NE(message("bimodal", {{"spread", "2"}}).find("bimodal: spread"), std::string::npos);
  EXPECT_NE(message("uniform", {{"sigma", "1"}}).find("unknown parameter 'sigma' (valid: none)"),
            std::string::npos);
  EXPECT_NE(message("sinusoid", {{"periods", "3"}}).find("period, period_step, phase, phase_step"),
            std::string::npos);
}

}  // namespace
}  // namespace bb
