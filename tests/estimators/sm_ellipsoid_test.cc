// sm-ellipsoid against its own contract, with models and noise simulated inline (no envs/): the
// guarantee under boundary and vertex noise on random stable models of every bound kind and scale,
// exact interval arithmetic in 1-D, the documented recovery from inconsistent data, missing
// observations, degenerate sets, parameter errors, and no allocation per step.
#include "bb/estimators/set_membership/sm_ellipsoid.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

#include "bb/core/containment.h"
#include "bb/core/error.h"
#include "bb/core/minkowski.h"
#include "bb/core/random.h"
#include "bb/estimators/registry.h"
#include "registry_of.h"
#include "support/alloc_counter.h"
#include "support/random_matrices.h"

namespace bb {
namespace {

const Registry& SmRegistry() { return testing::RegistryOf<&RegisterSmEllipsoid>(); }

using ::bb::testing::RandomGaussian;
using ::bb::testing::SymmetricSquareRoot;

// A random PSD shape; rank-deficient with probability 1/4.
Mat RandomShape(Rng& rng, int n, double scale) {
  const int rank = n > 1 && Uniform(rng, 0, 1) < 0.25 ? n - 1 : n;
  const Mat f = scale * RandomGaussian(rng, n, rank) / std::sqrt(double(rank));
  return f * f.transpose();
}

// Worst-case noise in a bound: a vertex (box) or a boundary point (ellipsoid), or for a box a point
// on one face with the other coordinates uniform.
Vec WorstCaseNoise(Rng& rng, const NoiseBound& bound, const Mat& factor) {
  const int d = bound.dim();
  if (bound.is_box()) {
    Vec w(d);
    const bool vertex = Uniform(rng, 0, 1) < 0.7;
    for (int i = 0; i < d; ++i) {
      const double sign = Uniform(rng, 0, 1) < 0.5 ? -1.0 : 1.0;
      w(i) = (vertex ? sign : Uniform(rng, -1, 1)) * bound.half_widths()(i);
    }
    if (!vertex) {
      const int face = static_cast<int>(Uniform(rng, 0, d));
      w(face) = (Uniform(rng, 0, 1) < 0.5 ? -1.0 : 1.0) * bound.half_widths()(face);
    }
    return w;
  }
  return factor * UniformOnSphere(rng, d);
}

struct ModelCase {
  LinearModel model;
  Mat process_factor;
  Mat observation_factor;
  Mat initial_factor;
};

// x+ = A x + B u + w, y = C x + v with spectral radius of A in [0.5, 0.98]; bounds of the given
// kinds with sizes at `scale` (1e-6 .. 1e6 across the tests).
ModelCase RandomModel(Rng& rng, int n, int m, int p, bool box_process, bool box_observation,
                      double scale) {
  ModelCase mc;
  LinearModel& model = mc.model;
  Mat a = RandomGaussian(rng, n, n);
  const double radius = a.eigenvalues().cwiseAbs().maxCoeff();
  model.A = a * (Uniform(rng, 0.5, 0.98) / std::max(radius, 1e-12));
  model.B = RandomGaussian(rng, n, m);
  model.C = RandomGaussian(rng, p, n);
  if (box_process) {
    Vec q(n);
    for (int i = 0; i < n; ++i) {
      q(i) = Uniform(rng, 0, 1) < 0.15 ? 0.0 : scale * Uniform(rng, 0.01, 1);
    }
    model.process_noise = NoiseBound::MakeBox(q);
  } else {
    model.process_noise = NoiseBound::MakeEllipsoid(RandomShape(rng, n, scale));
  }
  if (box_observation) {
    Vec r(p);
    for (int i = 0; i < p; ++i) r(i) = scale * Uniform(rng, 0.01, 1);
    model.observation_noise = NoiseBound::MakeBox(r);
  } else {
    Mat r = RandomShape(rng, p, scale);
    r.diagonal().array() += 1e-3 * scale * scale;  // definite, or regularised anyway
    model.observation_noise = NoiseBound::MakeEllipsoid(r);
  }
  const Mat p0 = RandomShape(rng, n, 10 * scale) + 1e-2 * scale * scale * Mat::Identity(n, n);
  model.initial_set = Ellipsoid(scale * RandomGaussian(rng, n, 1), p0);
  mc.process_factor = SymmetricSquareRoot(model.process_noise.ellipsoid_shape());
  mc.observation_factor = SymmetricSquareRoot(model.observation_noise.ellipsoid_shape());
  mc.initial_factor = SymmetricSquareRoot(p0);
  return mc;
}

struct RunStats {
  int steps = 0;
  int misses = 0;
  int not_ok = 0;
  double max_distance = 0;
};

// Simulates one trajectory inline and checks the belief against the truth after every update.
void RunTrajectory(Rng& rng, const ModelCase& mc, Estimator& estimator, int steps, double missing,
                   RunStats& stats) {
  const LinearModel& model = mc.model;
  const int n = model.state_dim();
  Vec x = model.initial_set.center() + mc.initial_factor * UniformOnSphere(rng, n);
  estimator.Reset(model.initial_set);
  for (int t = 0; t < steps; ++t) {
    const bool observed = Uniform(rng, 0, 1) >= missing;
    StepStatus status = StepStatus::kOk;
    if (observed) {
      const Vec y =
          model.C * x + WorstCaseNoise(rng, model.observation_noise, mc.observation_factor);
      status = estimator.Update(y);
    } else {
      status = estimator.UpdateMissing();
    }
    stats.not_ok += status == StepStatus::kOk ? 0 : 1;
    const double distance = estimator.belief().set.NormalizedDistance(x);
    stats.max_distance = std::max(stats.max_distance, distance);
    // The containment verdict (containment.h): thin sets need its position resolution.
    stats.misses += estimator.belief().set.Contains(x) ? 0 : 1;
    ++stats.steps;
    const Vec u = RandomGaussian(rng, model.input_dim(), 1);
    status = estimator.Predict(u);
    stats.not_ok += status == StepStatus::kOk ? 0 : 1;
    x = model.A * x + model.B * u + WorstCaseNoise(rng, model.process_noise, mc.process_factor);
  }
}

TEST(SmEllipsoid, IsRegisteredWithItsParameters) {
  const EstimatorInfo& info = SmRegistry().Info("sm-ellipsoid");
  EXPECT_EQ(info.guarantee, Guarantee::kGuaranteed);
  ASSERT_EQ(info.params.size(), 3u);
  EXPECT_EQ(info.params[0].name, "criterion");
  EXPECT_EQ(info.params[0].default_value, "trace");
  EXPECT_EQ(info.params[1].name, "det_iterations");
  EXPECT_EQ(info.params[2].name, "impl");
  EXPECT_EQ(info.params[2].default_value, "auto");
  for (const ParamSpec& spec : info.params) EXPECT_FALSE(spec.help.empty());
  Rng rng = MakeRng(70, {});
  const ModelCase mc = RandomModel(rng, 2, 1, 1, true, true, 1.0);
  const auto estimator = SmRegistry().Create("sm-ellipsoid", mc.model);
  EXPECT_EQ(estimator->belief().guarantee, Guarantee::kGuaranteed);
  EXPECT_EQ(estimator->belief().level, 1.0);
  EXPECT_TRUE(estimator->allocation_free());
}

TEST(SmEllipsoid, BadParametersAreInputErrors) {
  Rng rng = MakeRng(71, {});
  const ModelCase mc = RandomModel(rng, 2, 1, 1, true, true, 1.0);
  EXPECT_THROW(SmRegistry().Create("sm-ellipsoid", mc.model, {{"criterion", "volume"}}),
               InputError);
  EXPECT_THROW(SmRegistry().Create("sm-ellipsoid", mc.model, {{"det_iterations", "0"}}),
               InputError);
  EXPECT_THROW(SmRegistry().Create("sm-ellipsoid", mc.model, {{"det_iteration", "5"}}), InputError);
  try {
    SmRegistry().Create("sm-ellipsoid", mc.model, {{"criterion", "volume"}});
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("criterion"), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW(SmRegistry().Create("sm-ellipsoid", mc.model, {{"criterion", "determinant"}}));
}

// The guarantee: over random stable models, both bound kinds (including rank-deficient
// ellipsoids and zero-width box axes), both criteria, scales 1e-6 .. 1e6 and worst-case noise,
// the truth is inside the belief after every update and every prediction step.
TEST(SmEllipsoid, ContainsTheTruthUnderWorstCaseNoise) {
  Rng rng = MakeRng(72, {});
  RunStats total;
  for (int trial = 0; trial < 400; ++trial) {
    const int n = 1 + trial % 6;
    const int m = trial % 3;
    const int p = 1 + (trial / 6) % 4;
    const bool box_process = trial % 2 == 0;
    const bool box_observation = (trial / 2) % 2 == 0;
    const double scale = std::pow(10.0, Uniform(rng, -6, 6));
    const ModelCase mc = RandomModel(rng, n, m, p, box_process, box_observation, scale);
    for (const char* criterion : {"trace", "determinant"}) {
      auto estimator = SmRegistry().Create("sm-ellipsoid", mc.model, {{"criterion", criterion}});
      RunStats stats;
      RunTrajectory(rng, mc, *estimator, 80, 0.2, stats);
      EXPECT_EQ(stats.misses, 0) << "trial " << trial << " n=" << n << " p=" << p << " box process "
                                 << box_process << " box observation " << box_observation
                                 << " scale " << scale << " " << criterion << " max distance "
                                 << stats.max_distance;
      EXPECT_EQ(stats.not_ok, 0) << "trial " << trial;
      total.steps += stats.steps;
      total.max_distance = std::max(total.max_distance, stats.max_distance);
    }
  }
  EXPECT_GT(total.steps, 60000);
  // Not vacuous: worst-case noise keeps the truth near the boundary of the sets.
  EXPECT_GT(total.max_distance, 0.9);
}

// In 1-D both operations are exact interval arithmetic, for box and ellipsoidal bounds alike:
// predict [lo, hi] -> a [lo, hi] + b u + [-q, q]; update [lo, hi] ∩ {x : |y - c x| <= r}.
TEST(SmEllipsoid, ScalarCaseIsExactIntervalArithmetic) {
  for (bool box : {true, false}) {
    for (double c : {1.0, -2.5, 0.3}) {
      const double a = -0.9, b = 0.5, q = 0.2, r = 0.4;
      LinearModel model;
      model.A = Mat::Constant(1, 1, a);
      model.B = Mat::Constant(1, 1, b);
      model.C = Mat::Constant(1, 1, c);
      model.process_noise = box ? NoiseBound::MakeBox(Vec::Constant(1, q))
                                : NoiseBound::MakeEllipsoid(Mat::Constant(1, 1, q * q));
      model.observation_noise = box ? NoiseBound::MakeBox(Vec::Constant(1, r))
                                    : NoiseBound::MakeEllipsoid(Mat::Constant(1, 1, r * r));
      model.initial_set = Ellipsoid(Vec::Constant(1, 0.5), Mat::Constant(1, 1, 4.0));
      auto estimator = SmRegistry().Create("sm-ellipsoid", model);
      estimator->Reset(model.initial_set);
      double lo = -1.5, hi = 2.5;
      Rng rng = MakeRng(73, {});
      for (int t = 0; t < 60; ++t) {
        // Any observation consistent with the interval: c x in [c lo, c hi] plus noise.
        const double x = Uniform(rng, lo, hi);
        const double y =
            c * x + r * (Uniform(rng, 0, 1) < 0.5 ? Uniform(rng, -1, 1)
                                                  : (Uniform(rng, 0, 1) < 0.5 ? -1 : 1));
        ASSERT_EQ(estimator->Update(Vec::Constant(1, y)), StepStatus::kOk) << "t=" << t;
        const double m_lo = std::min((y - r) / c, (y + r) / c);
        const double m_hi = std::max((y - r) / c, (y + r) / c);
        lo = std::max(lo, m_lo);
        hi = std::min(hi, m_hi);
        // Round-off of the interval end points: far below 1e-9 of the data's scale.
        const double tol = 1e-9 * (1 + std::abs(lo) + std::abs(hi));
        const Ellipsoid& set = estimator->belief().set;
        EXPECT_NEAR(set.center()(0), (lo + hi) / 2, tol)
            << "box " << box << " c " << c << " t=" << t;
        EXPECT_NEAR(std::sqrt(set.shape()(0, 0)), (hi - lo) / 2, tol) << "t=" << t;
        const double u = std::sin(0.3 * t);
        ASSERT_EQ(estimator->Predict(Vec::Constant(1, u)), StepStatus::kOk);
        const double center = a * (lo + hi) / 2 + b * u;
        const double half = std::abs(a) * (hi - lo) / 2 + q;
        lo = center - half;
        hi = center + half;
        EXPECT_NEAR(estimator->belief().set.center()(0), center, tol) << "t=" << t;
        EXPECT_NEAR(std::sqrt(estimator->belief().set.shape()(0, 0)), half, tol) << "t=" << t;
      }
    }
  }
}

// Data that contradict the bounds: status inconsistent, the predicted set is kept exactly, and
// the next consistent observation is an ordinary step.
TEST(SmEllipsoid, InconsistentDataAreFlaggedAndThePredictedSetIsKept) {
  Rng rng = MakeRng(74, {});
  for (bool box : {true, false}) {
    for (int p : {1, 3}) {
      const ModelCase mc = RandomModel(rng, 3, 1, p, true, box, 1.0);
      auto estimator = SmRegistry().Create("sm-ellipsoid", mc.model);
      estimator->Reset(mc.model.initial_set);
      ASSERT_EQ(estimator->Predict(Vec::Zero(1)), StepStatus::kOk);
      const Ellipsoid predicted = estimator->belief().set;
      // Far outside C E + V in the first output only: for strips the later rows are fine.
      Vec y = mc.model.C * predicted.center();
      y(0) += 1e4;
      EXPECT_EQ(estimator->Update(y), StepStatus::kInconsistent) << "box " << box << " p " << p;
      EXPECT_EQ(estimator->status(), StepStatus::kInconsistent);
      EXPECT_EQ(estimator->belief().set.center(), predicted.center());
      EXPECT_EQ(estimator->belief().set.shape(), predicted.shape());
      EXPECT_EQ(estimator->Update(mc.model.C * predicted.center()), StepStatus::kOk);
      EXPECT_LE(estimator->belief().set.Trace(), predicted.Trace() * (1 + 1e-12));
    }
  }
}

// The prediction is the Minkowski-sum bound of core/minkowski.h for A E A^T (+) W (the trace
// criterion takes a fused closed form; the determinant goes through MinkowskiSumBuilder).
TEST(SmEllipsoid, PredictionIsTheMinkowskiBoundOfTheImage) {
  Rng rng = MakeRng(78, {});
  for (int trial = 0; trial < 40; ++trial) {
    const int n = 1 + trial % 6;
    const bool box = trial % 2 == 0;
    const ModelCase mc = RandomModel(rng, n, 1, 1, box, true, 1.0);
    for (SetCriterion criterion : {SetCriterion::kMinTrace, SetCriterion::kMinDeterminant}) {
      auto estimator = SmRegistry().Create("sm-ellipsoid", mc.model,
                                           {{"criterion", std::string(ToString(criterion))}});
      estimator->Reset(mc.model.initial_set);
      const Vec u = RandomGaussian(rng, 1, 1);
      const Ellipsoid before = estimator->belief().set;
      estimator->Predict(u);
      MinkowskiSumBuilder builder(n, 2, n);
      const Mat image = mc.model.A * before.shape() * mc.model.A.transpose();
      builder.AddShape(image);
      if (box) {
        for (int i = 0; i < n; ++i) {
          builder.AddAxisSegment(i, mc.model.process_noise.half_widths()(i));
        }
      } else {
        builder.AddShape(mc.model.process_noise.ellipsoid_shape());
      }
      Mat expected(n, n);
      builder.Finish(criterion, expected);
      const Ellipsoid& after = estimator->belief().set;
      EXPECT_TRUE(after.center().isApprox(mc.model.A * before.center() + mc.model.B * u, 1e-12));
      // The min-trace sum is a closed form: the same to round-off.
      if (criterion == SetCriterion::kMinTrace) {
        EXPECT_TRUE(after.shape().isApprox(expected, 1e-12)) << "n=" << n << " box " << box;
        continue;
      }
      // The min-determinant bound is the end of a fixed-point iteration that stops once no weight
      // changes by more than 1e-10 (relative) and converges linearly, sometimes slowly: the
      // estimator's fixed-size instances (n = 2, 3, 4, 6) form A P A^T with another summation
      // order than the dynamic product above, so the two iterations start a few ulps apart and
      // may stop an iteration apart, with shapes up to ~1e-8 apart (measured: 3.4e-8). The
      // objective is flat at its optimum, so their log-determinants agree far closer.
      const double log_det_after =
          2 * after.shape().llt().matrixLLT().diagonal().array().log().sum();
      const double log_det_expected =
          2 * Mat(expected).llt().matrixLLT().diagonal().array().log().sum();
      EXPECT_NEAR(log_det_after, log_det_expected,
                  1e-12 * std::max(1.0, std::abs(log_det_expected)))
          << "n=" << n << " box " << box;
      EXPECT_TRUE(after.shape().isApprox(expected, 1e-6))
          << "n=" << n << " box " << box << " determinant: relative difference "
          << (after.shape() - expected).norm() / expected.norm();
    }
  }
}

TEST(SmEllipsoid, MissingObservationsLeaveThePrediction) {
  Rng rng = MakeRng(75, {});
  const ModelCase mc = RandomModel(rng, 4, 2, 2, true, false, 1.0);
  auto estimator = SmRegistry().Create("sm-ellipsoid", mc.model);
  estimator->Reset(mc.model.initial_set);
  for (int t = 0; t < 5; ++t) {
    estimator->Predict(Vec::Ones(2));
    const Ellipsoid before = estimator->belief().set;
    EXPECT_EQ(estimator->UpdateMissing(), StepStatus::kOk);
    EXPECT_EQ(estimator->belief().set.center(), before.center());
    EXPECT_EQ(estimator->belief().set.shape(), before.shape());
  }
}

// A point set (zero initial shape, zero process noise) is reported as degenerate until the first
// prediction; from then on it is the rounding cover around the truth (set_predictor.h): a few
// ulps of |x| wide, kOk, never a miss (its first steps too thin to be resolved: containment.h).
TEST(SmEllipsoid, PointSetsGrowByTheRoundingCoverOnlyAndStaySound) {
  LinearModel model;
  model.A = (Mat(2, 2) << 0.9, 0.1, 0.0, 0.8).finished();
  model.B = Mat::Zero(2, 0);
  model.C = Mat::Identity(1, 2);
  model.process_noise = NoiseBound::MakeBox(Vec::Zero(2));
  model.observation_noise = NoiseBound::MakeBox(Vec::Constant(1, 0.1));
  Vec x = (Vec(2) << 0.6, -0.8).finished();
  model.initial_set = Ellipsoid(x, Mat::Zero(2, 2));
  auto estimator = SmRegistry().Create("sm-ellipsoid", model);
  estimator->Reset(model.initial_set);
  EXPECT_EQ(estimator->Update(model.C * x + Vec::Constant(1, 0.1)), StepStatus::kDegenerate);
  EXPECT_TRUE(estimator->belief().set.Contains(x));
  for (int t = 0; t < 10; ++t) {
    EXPECT_EQ(estimator->Predict(Vec::Zero(0)), StepStatus::kOk);
    x = model.A * x;
    EXPECT_NE(CheckContainment(estimator->belief().set, x).verdict, Containment::kMissed)
        << "t=" << t;
    EXPECT_EQ(estimator->Update(model.C * x + Vec::Constant(1, 0.1)), StepStatus::kOk);
    EXPECT_NE(CheckContainment(estimator->belief().set, x).verdict, Containment::kMissed)
        << "t=" << t;
    // |x| < 1 and each step adds ~16 u |x| per axis: after 10 steps well under 1e-13.
    EXPECT_LT(std::sqrt(estimator->belief().set.Trace()), 1e-13) << "t=" << t;
  }
  // Inconsistent data still outrank it.
  EXPECT_EQ(estimator->Update(model.C * x + Vec::Constant(1, 0.5)), StepStatus::kInconsistent);
}

// Noise-free dynamics, no input, no observations, and the truth on the boundary of a set far
// thinner than its distance from the origin (width 1e-13 at |c| = 1): only rounding moves the
// truth relative to the set, by ~1e-3 of its width per step. Without the rounding cover that gap
// random-walks out of the set (measured: misses at n = 1 within 20000 steps); with it the set
// grows by just as much and never loses the truth.
TEST(SmEllipsoid, RoundingDoesNotWalkTheTruthOutOfAThinSetFarFromTheOrigin) {
  for (const int n : {1, 2}) {
    for (const char* criterion : {"trace", "determinant"}) {
      LinearModel model;
      const double angle = 0.3;
      model.A = n == 1 ? Mat::Constant(1, 1, 0.999)
                       : Mat((Mat(2, 2) << std::cos(angle), -std::sin(angle), std::sin(angle),
                              std::cos(angle))
                                 .finished() *
                             0.999);
      model.B = Mat::Zero(n, 0);
      model.C = Mat::Identity(1, n);
      model.process_noise = NoiseBound::MakeBox(Vec::Zero(n));
      model.observation_noise = NoiseBound::MakeBox(Vec::Constant(1, 0.1));
      const double width = 1e-13;
      model.initial_set = Ellipsoid(Vec::Unit(n, 0), width * width * Mat::Identity(n, n));
      Vec x = (1 + width) * Vec::Unit(n, 0);
      auto estimator = SmRegistry().Create("sm-ellipsoid", model, {{"criterion", criterion}});
      estimator->Reset(model.initial_set);
      int misses = 0;
      double max_distance = 0;
      for (int t = 0; t < 20000; ++t) {
        ASSERT_EQ(estimator->Predict(Vec::Zero(0)), StepStatus::kOk);
        x = model.A * x;
        const ContainmentCheck check = CheckContainment(estimator->belief().set, x);
        misses += check.verdict == Containment::kMissed ? 1 : 0;
        max_distance = std::max(max_distance, check.distance);
      }
      std::printf("[ rounding ] n = %d %s: max distance %.6f\n", n, criterion, max_distance);
      EXPECT_EQ(misses, 0) << "n = " << n << " " << criterion;
      // The cover is a few ulps of |c| per step: the set stays thin (|c| is 2e-9 by now).
      EXPECT_LT(std::sqrt(estimator->belief().set.Trace()), 1e-12) << criterion;
    }
  }
}

// Exact measurements (zero-width bounds, box or ellipsoidal) of every state with zero process
// noise: the set shrinks to (almost) a point around the truth and never loses it.
TEST(SmEllipsoid, ExactMeasurementsStaySound) {
  for (bool box : {true, false}) {
    LinearModel model;
    model.A = (Mat(2, 2) << 0.9, 0.1, 0.0, 0.8).finished();
    model.B = Mat::Zero(2, 0);
    model.C = Mat::Identity(2, 2);
    model.process_noise = NoiseBound::MakeBox(Vec::Zero(2));
    model.observation_noise =
        box ? NoiseBound::MakeBox(Vec::Zero(2)) : NoiseBound::MakeEllipsoid(Mat::Zero(2, 2));
    model.initial_set = Ellipsoid(Vec::Zero(2), Mat::Identity(2, 2));
    auto estimator = SmRegistry().Create("sm-ellipsoid", model);
    estimator->Reset(model.initial_set);
    Vec x = (Vec(2) << 0.6, -0.8).finished();  // on the boundary of the initial set
    for (int t = 0; t < 10; ++t) {
      const StepStatus status = estimator->Update(model.C * x);
      EXPECT_NE(status, StepStatus::kInconsistent) << "box " << box << " t=" << t;
      EXPECT_TRUE(estimator->belief().set.Contains(x)) << "box " << box << " t=" << t;
      EXPECT_LT(estimator->belief().set.Trace(), 1e-6) << "box " << box << " t=" << t;
      estimator->Predict(Vec::Zero(0));
      x = model.A * x;
      EXPECT_TRUE(estimator->belief().set.Contains(x)) << "box " << box << " t=" << t;
    }
  }
}

// A rank-deficient ellipsoidal observation bound is enlarged by a relative 1e-9 (a superset), so
// the update stays sound; the truth is never missed.
TEST(SmEllipsoid, SingularEllipsoidalObservationBoundIsHandled) {
  Rng rng = MakeRng(76, {});
  LinearModel model;
  model.A = 0.9 * Mat::Identity(3, 3);
  model.B = Mat::Zero(3, 0);
  model.C = RandomGaussian(rng, 2, 3);
  model.process_noise = NoiseBound::MakeBox(Vec::Constant(3, 0.1));
  const Vec g = (Vec(2) << 0.3, 0.1).finished();
  model.observation_noise = NoiseBound::MakeEllipsoid(g * g.transpose());  // a segment
  model.initial_set = Ellipsoid(Vec::Zero(3), Mat::Identity(3, 3));
  ModelCase mc;
  mc.model = model;
  mc.process_factor = SymmetricSquareRoot(model.process_noise.ellipsoid_shape());
  mc.observation_factor = SymmetricSquareRoot(model.observation_noise.ellipsoid_shape());
  mc.initial_factor = Mat::Identity(3, 3);
  auto estimator = SmRegistry().Create("sm-ellipsoid", model);
  RunStats stats;
  for (int trial = 0; trial < 20; ++trial) RunTrajectory(rng, mc, *estimator, 50, 0.0, stats);
  EXPECT_EQ(stats.misses, 0) << "max distance " << stats.max_distance;
  EXPECT_EQ(stats.not_ok, 0);
}

// No heap allocation in Predict / Update / UpdateMissing after Reset (4-D model, both bound kinds,
// both criteria, inconsistent data included).
TEST(SmEllipsoid, StepsDoNotAllocate) {
  Rng rng = MakeRng(77, {});
  for (bool box : {true, false}) {
    for (const char* criterion : {"trace", "determinant"}) {
      const ModelCase mc = RandomModel(rng, 4, 2, 3, box, box, 1.0);
      auto estimator = SmRegistry().Create("sm-ellipsoid", mc.model, {{"criterion", criterion}});
      const int steps = 200;
      Mat ys(3, steps), us(2, steps);
      Vec x = mc.model.initial_set.center();
      for (int t = 0; t < steps; ++t) {
        ys.col(t) =
            mc.model.C * x + WorstCaseNoise(rng, mc.model.observation_noise, mc.observation_factor);
        if (t % 50 == 17) ys(0, t) += 1e6;  // an inconsistent observation now and then
        us.col(t) = RandomGaussian(rng, 2, 1);
        x = mc.model.A * x + mc.model.B * us.col(t) +
            WorstCaseNoise(rng, mc.model.process_noise, mc.process_factor);
      }
      estimator->Reset(mc.model.initial_set);
      int inconsistent = 0;
      testing::AllocationScope scope;
      for (int t = 0; t < steps; ++t) {
        const StepStatus status =
            t % 7 == 3 ? estimator->UpdateMissing() : estimator->Update(ys.col(t));
        inconsistent += status == StepStatus::kInconsistent ? 1 : 0;
        estimator->Predict(us.col(t));
      }
      EXPECT_EQ(scope.count(), 0) << "box " << box << " " << criterion;
      EXPECT_GT(inconsistent, 0);
    }
  }
}

}  // namespace
}  // namespace bb
