// The sbm update kernel (SbmUpdate, derivations.md §3): sound for ANY gain and eta, the optimal
// gain and eta are minimisers, it is never tighter than the intersection of §2, and it does
// not allocate.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "bb/core/intersection.h"
#include "bb/core/random.h"
#include "bb/estimators/set_membership/sbm.h"
#include "core/set_sampling.h"
#include "support/alloc_counter.h"

namespace bb {
namespace {

using testing::BoundaryPoint;
using testing::FactoredSet;
using testing::InSet;
using testing::RandomFactor;
using testing::RandomGaussian;
using testing::RandomKind;
using testing::RandomSet;
using testing::ShapeKind;

// One random measurement step: prior E(c, F F^T), H, the noise bound E(0, G G^T) (possibly
// singular), and a truth x with noise v on the boundaries of their sets (the hardest case for
// soundness), y = H x + v.
struct Step {
  FactoredSet prior;
  Mat h;
  Mat noise_factor;
  Mat r;
  Vec x;
  Vec v;
  Vec y;
};

Step RandomStep(Rng& rng, int n, int p, bool singular_noise) {
  Step s;
  const double scale = std::pow(10.0, Uniform(rng, -3, 3));
  s.prior = RandomSet(rng, n, RandomKind(rng), scale);
  s.h = RandomGaussian(rng, p, n);
  const ShapeKind noise_kind = singular_noise ? ShapeKind::kRankDeficient : ShapeKind::kFull;
  s.noise_factor = RandomFactor(rng, p, noise_kind, scale * std::pow(10.0, Uniform(rng, -2, 2)));
  s.r = s.noise_factor * s.noise_factor.transpose();
  s.x = BoundaryPoint(rng, s.prior);
  s.v = s.noise_factor * UniformOnSphere(rng, static_cast<int>(s.noise_factor.cols()));
  s.y = s.h * s.x + s.v;
  return s;
}

// Gains of every kind: zero, tiny, the pseudo-inverse of H, random of any scale, huge.
Mat RandomGain(Rng& rng, const Step& s, int kind) {
  const int n = static_cast<int>(s.h.cols()), p = static_cast<int>(s.h.rows());
  switch (kind % 5) {
    case 0:
      return Mat::Zero(n, p);
    case 1:
      return 1e-8 * RandomGaussian(rng, n, p);
    case 2:
      return s.h.completeOrthogonalDecomposition().pseudoInverse();
    case 3:
      return std::pow(10.0, Uniform(rng, -3, 3)) * RandomGaussian(rng, n, p);
    default:
      return 1e4 * RandomGaussian(rng, n, p);
  }
}

// The exact error set of the update with gain K is {(I - K H) z_x - K v}; its support in
// direction d is |d^T M F| + |d^T K G| (M = I - K H). A sound P+ has sqrt(d^T P+ d) >= that for
// every d, which is checked on random directions (a worst-case test: no sampling of x or v).
// Relative slack 1e-10: the support of P+ is computed through products of ~n + p terms each with
// relative round-off ~1e-16 cond; 1e-10 is far above that and far below any real violation
// (dropping the 1 / (1 - eta) factor alone is a relative error of eta).
void ExpectSupportsDominate(Rng& rng, const Step& s, const Mat& k, const Mat& shape) {
  const int n = static_cast<int>(s.h.cols());
  const Mat m = Mat::Identity(n, n) - k * s.h;
  for (int trial = 0; trial < 10; ++trial) {
    const Vec d = UniformOnSphere(rng, n);
    const double exact =
        (d.transpose() * m * s.prior.factor).norm() + (d.transpose() * k * s.noise_factor).norm();
    const double bound = std::sqrt(std::max(0.0, d.dot(shape * d)));
    ASSERT_GE(bound, exact * (1 - 1e-10)) << "direction " << d.transpose();
  }
}

class SbmUpdateSoundness : public ::testing::TestWithParam<std::tuple<int, int>> {};

// For ANY gain and ANY eta in (0, 1) (and the optimal ones), the truth stays in the updated set.
TEST_P(SbmUpdateSoundness, ContainsTheTruthForAnyGainAndEta) {
  const auto [n, p] = GetParam();
  Rng rng = MakeRng(31, {static_cast<std::uint64_t>(n), static_cast<std::uint64_t>(p)});
  SbmUpdate update(n, p);
  int checked = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const Step s = RandomStep(rng, n, p, trial % 3 == 0);
    const Mat gain = RandomGain(rng, s, trial);
    const bool optimal_gain = trial % 4 == 0;
    const double eta = trial % 2 == 0 ? kSbmOptimalEta : Uniform(rng, 0.01, 0.99);
    Vec c = s.prior.center;
    Mat shape = s.prior.shape();
    if (!update.Apply(c, shape, s.h, s.y, s.r, optimal_gain ? nullptr : &gain, eta)) {
      // Only an overflow may refuse, and then nothing changed.
      EXPECT_EQ(c, s.prior.center);
      continue;
    }
    ++checked;
    EXPECT_TRUE(IsSymmetricPsd(shape)) << "trial " << trial;
    EXPECT_TRUE(InSet(Ellipsoid::Unchecked(c, shape), s.x)) << "trial " << trial;
    ExpectSupportsDominate(rng, s, update.gain(), shape);
    // The centre follows the documented formula c + K (y - H c).
    const Vec expected = s.prior.center + update.gain() * (s.y - s.h * s.prior.center);
    EXPECT_LE((c - expected).norm(), 1e-12 * (1 + expected.norm() + s.y.norm()))
        << "trial " << trial;
    if (eta != kSbmOptimalEta) {
      EXPECT_EQ(update.eta(), eta);
    }
  }
  EXPECT_GE(checked, 150);  // the huge gains may overflow only rarely
}

INSTANTIATE_TEST_SUITE_P(Sizes, SbmUpdateSoundness,
                         ::testing::Values(std::tuple{1, 1}, std::tuple{2, 1}, std::tuple{3, 2},
                                           std::tuple{4, 4}, std::tuple{6, 3}, std::tuple{5, 7}),
                         [](const auto& param_info) {
                           return "n" + std::to_string(std::get<0>(param_info.param)) + "_p" +
                                  std::to_string(std::get<1>(param_info.param));
                         });

// The trace after the update with the given gain and eta.
double TraceWith(SbmUpdate& update, const Step& s, const Mat* gain, double eta) {
  Vec c = s.prior.center;
  Mat shape = s.prior.shape();
  EXPECT_TRUE(update.Apply(c, shape, s.h, s.y, s.r, gain, eta));
  return shape.trace();
}

// Relative tolerance of the minimiser checks: the optimum is found to ~1e-12 relative (the gain is
// a linear solve, eta a Brent search whose error enters the trace to second order); 1e-9 leaves a
// wide margin, and the perturbations below change the trace by far more (~1e-6 and up).
constexpr double kOptimumTol = 1e-9;

// The optimal gain for a fixed eta minimises tr P+ over K (a strictly convex quadratic), and the
// jointly optimal (K, eta) minimises it over both.
TEST(SbmUpdate, OptimalGainAndEtaAreMinimisers) {
  Rng rng = MakeRng(32, {});
  for (int trial = 0; trial < 60; ++trial) {
    const int n = 1 + trial % 5, p = 1 + trial % 3;
    SbmUpdate update(n, p);
    Step s = RandomStep(rng, n, p, false);
    // A full-rank prior, so that every gain direction changes the trace.
    s.prior.factor = RandomFactor(rng, n, ShapeKind::kFull, 1.0);
    for (const double eta : {kSbmOptimalEta, 0.2, 0.7}) {
      const double best = TraceWith(update, s, nullptr, eta);
      const Mat k = update.gain();
      const double best_eta = update.eta();
      for (int i = 0; i < n; ++i) {
        for (int j = 0; j < p; ++j) {
          for (const double delta : {1e-3, -1e-3, 0.1}) {
            Mat perturbed = k;
            perturbed(i, j) += delta * (1 + std::abs(k(i, j)));
            EXPECT_LE(best, TraceWith(update, s, &perturbed, eta) * (1 + kOptimumTol))
                << "trial " << trial << " eta " << eta << " entry " << i << "," << j;
          }
        }
      }
      if (eta == kSbmOptimalEta) {
        // Every fixed eta with its own optimal gain does no better.
        for (double e = 0.05; e < 1; e += 0.05) {
          EXPECT_LE(best, TraceWith(update, s, nullptr, e) * (1 + kOptimumTol))
              << "trial " << trial << " eta " << e;
        }
        // With the optimal gain fixed, the closed-form eta is its best eta.
        for (double e = 0.05; e < 1; e += 0.05) {
          EXPECT_LE(best, TraceWith(update, s, &k, e) * (1 + kOptimumTol));
        }
        EXPECT_GT(best_eta, 0);
        EXPECT_LT(best_eta, 1);
      }
    }
  }
}

// For a fixed gain the closed-form eta gives tr P+ = (sqrt(tr A1) + sqrt(tr A2))^2 (derivations.md
// §1), the minimum over eta.
TEST(SbmUpdate, ClosedFormEtaForAFixedGain) {
  Rng rng = MakeRng(33, {});
  for (int trial = 0; trial < 40; ++trial) {
    const int n = 1 + trial % 4, p = 1 + trial % 2;
    SbmUpdate update(n, p);
    const Step s = RandomStep(rng, n, p, trial % 2 == 0);
    const Mat k = RandomGaussian(rng, n, p);
    const Mat m = Mat::Identity(n, n) - k * s.h;
    const double t1 = (m * s.prior.shape() * m.transpose()).trace();
    const double t2 = (k * s.r * k.transpose()).trace();
    const double expected = std::pow(std::sqrt(t1) + std::sqrt(t2), 2);
    const double got = TraceWith(update, s, &k, kSbmOptimalEta);
    // Tolerance: the round-off cover (SbmUpdate::kShapeRoundoff, relative ~1e-13 n per term) is
    // part of both traces the closed form weighs.
    EXPECT_NEAR(got, expected, 1e-10 * expected) << "trial " << trial;
    EXPECT_NEAR(update.eta(), std::sqrt(t2) / (std::sqrt(t1) + std::sqrt(t2)), 1e-10);
    for (double e = 0.1; e < 1; e += 0.1) {
      EXPECT_LE(got, TraceWith(update, s, &k, e) * (1 + 1e-12)) << "trial " << trial;
    }
  }
}

// derivations.md §3: sbm is §2 with sigma2 = 1. For every lambda, the optimal-gain sbm set at
// eta = lambda is §2's set at lambda divided by sigma2(lambda) <= 1, and so at its own optimum
// sbm is never tighter than the optimal ellipsoidal intersection (what sm-ellipsoid's ellipsoidal
// update computes). Tolerance: the intersector adds its round-off cover and slack (relative
// ~1e-13) and finds its lambda to ~1e-12; 1e-9 relative is far above both. The optima are
// compared for p < n, where both are interior (as lambda -> 1 the unobserved directions grow
// like 1 / (1 - lambda)); for p >= n the optimum can be the limit lambda -> 1, which the
// intersector's search range (q mu_max <= 1e12) approaches only to ~1e-5, so there the check is
// pointwise in lambda.
TEST(SbmUpdate, NeverTighterThanTheIntersection) {
  Rng rng = MakeRng(34, {});
  int strictly_looser = 0, optima = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const int n = 2 + trial % 4, p = 1 + (trial / 4) % (n + 1);
    SbmUpdate update(n, p);
    Step s = RandomStep(rng, n, p, false);
    s.prior.factor = RandomFactor(rng, n, ShapeKind::kFull, 1.0);
    s.prior.center.setZero();
    s.x = BoundaryPoint(rng, s.prior);
    s.y = s.h * s.x + s.v;
    EllipsoidalIntersector intersector(n, p);
    ASSERT_TRUE(intersector.Prepare(s.prior.center, s.prior.shape(), s.h, s.y, s.r));
    for (const double lambda : {0.05, 0.2, 0.5, 0.8, 0.95, 0.999}) {
      EXPECT_GE(TraceWith(update, s, nullptr, lambda), intersector.TraceAt(lambda) * (1 - 1e-9))
          << "trial " << trial << " lambda " << lambda;
    }
    if (p >= n) continue;
    ++optima;
    const double sbm = TraceWith(update, s, nullptr, kSbmOptimalEta);
    const IntersectionResult item2 =
        IntersectEllipsoidalMeasurement(s.prior.set(), s.h, s.y, s.r, SetCriterion::kMinTrace);
    ASSERT_FALSE(item2.empty);
    EXPECT_GE(sbm, item2.set.Trace() * (1 - 1e-9)) << "trial " << trial;
    strictly_looser += sbm > item2.set.Trace() * (1 + 1e-6) ? 1 : 0;
  }
  // Not vacuous: the intersection usually helps (sigma2 < 1 whenever the innovation is not 0).
  EXPECT_GT(optima, 100);
  EXPECT_GT(strictly_looser, optima / 2);
}

// 1-D with H = 1: the family with the optimal gain reaches min(P, R) (the better of the prior and
// the measurement alone; no intersection), in the limits eta -> 0 and eta -> 1.
TEST(SbmUpdate, ScalarCaseIsTheBetterOfPriorAndMeasurement) {
  SbmUpdate update(1, 1);
  for (const auto& [prior, noise] :
       {std::pair{4.0, 1.0}, std::pair{1.0, 4.0}, std::pair{2.0, 2.0}}) {
    Vec c = Vec::Zero(1);
    Mat shape = Mat::Constant(1, 1, prior);
    ASSERT_TRUE(update.Apply(c, shape, Mat::Ones(1, 1), Vec::Constant(1, 0.5),
                             Mat::Constant(1, 1, noise), nullptr, kSbmOptimalEta));
    // Brent stops at logit(eta) = +-kLogitRange at most: eta within ~1e-11 of its limit.
    EXPECT_NEAR(shape(0, 0), std::min(prior, noise), 1e-9) << prior << " " << noise;
  }
}

// Exact measurements (R = 0) of the whole state: the truth is recovered as a point, and any gain
// stays sound.
TEST(SbmUpdate, ExactMeasurementsAndDegenerateInputs) {
  Rng rng = MakeRng(35, {});
  const int n = 3;
  SbmUpdate update(n, n);
  const Step s = RandomStep(rng, n, n, false);
  const Vec y = s.h * s.x;  // v = 0, R = 0
  Vec c = s.prior.center;
  Mat shape = s.prior.shape();
  ASSERT_TRUE(update.Apply(c, shape, s.h, y, Mat::Zero(n, n), nullptr, kSbmOptimalEta));
  EXPECT_TRUE(InSet(Ellipsoid::Unchecked(c, shape), s.x));
  EXPECT_LT(shape.trace(), 1e-6 * s.prior.shape().trace());
  // A point prior stays a point at the truth whatever the gain.
  c = s.x;
  shape.setZero();
  const Mat k = RandomGaussian(rng, n, n);
  ASSERT_TRUE(update.Apply(c, shape, s.h, s.y, s.r, &k, 0.5));
  EXPECT_TRUE(InSet(Ellipsoid::Unchecked(c, shape), s.x));
}

TEST(SbmUpdate, ZeroGainKeepsThePriorSet) {
  Rng rng = MakeRng(36, {});
  const Step s = RandomStep(rng, 4, 2, false);
  SbmUpdate update(4, 2);
  const Mat zero = Mat::Zero(4, 2);
  Vec c = s.prior.center;
  Mat shape = s.prior.shape();
  ASSERT_TRUE(update.Apply(c, shape, s.h, s.y, s.r, &zero, kSbmOptimalEta));
  EXPECT_EQ(c, s.prior.center);
  // Only the round-off cover (SbmUpdate::kShapeRoundoff) is added.
  EXPECT_LE((shape - s.prior.shape()).norm(), 1e-12 * s.prior.shape().norm() + 1e-300);
  EXPECT_EQ(update.eta(), 0.0);
}

TEST(SbmUpdate, OverflowLeavesTheSetUntouchedAndMisuseThrows) {
  Rng rng = MakeRng(37, {});
  const Step s = RandomStep(rng, 2, 1, false);
  SbmUpdate update(2, 1);
  Vec c = s.prior.center;
  Mat shape = s.prior.shape();
  const Mat huge = Mat::Constant(2, 1, 1e300);
  EXPECT_FALSE(update.Apply(c, shape, s.h, s.y, s.r, &huge, 0.5));
  EXPECT_EQ(c, s.prior.center);
  EXPECT_EQ(shape, s.prior.shape());
  EXPECT_THROW(update.Apply(c, shape, s.h, s.y, s.r, nullptr, 1.0), std::invalid_argument);
  EXPECT_THROW(update.Apply(c, shape, s.h, s.y, s.r, nullptr, -0.1), std::invalid_argument);
  const Mat wrong = Mat::Zero(1, 2);
  EXPECT_THROW(update.Apply(c, shape, s.h, s.y, s.r, &wrong, 0.5), std::invalid_argument);
  EXPECT_THROW(update.Apply(c, shape, Mat::Zero(2, 2), s.y, s.r, nullptr, 0.5),
               std::invalid_argument);
  EXPECT_THROW(SbmUpdate(0, 1), std::invalid_argument);
}

TEST(SbmUpdate, ApplyDoesNotAllocate) {
  Rng rng = MakeRng(38, {});
  for (const auto& [n, p] :
       {std::pair{1, 1}, std::pair{4, 2}, std::pair{8, 5}, std::pair{20, 12}}) {
    const Step s = RandomStep(rng, n, p, false);
    const Mat k = RandomGaussian(rng, n, p);
    SbmUpdate update(n, p);
    Vec c = s.prior.center;
    Mat shape = s.prior.shape();
    testing::AllocationScope scope;
    for (int t = 0; t < 20; ++t) {
      update.Apply(c, shape, s.h, s.y, s.r, nullptr, kSbmOptimalEta);
      update.Apply(c, shape, s.h, s.y, s.r, nullptr, 0.4);
      update.Apply(c, shape, s.h, s.y, s.r, &k, kSbmOptimalEta);
      update.Apply(c, shape, s.h, s.y, s.r, &k, 0.4);
    }
    EXPECT_EQ(scope.count(), 0) << "n " << n << " p " << p;
  }
}

}  // namespace
}  // namespace bb
