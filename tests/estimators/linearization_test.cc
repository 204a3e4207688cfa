// SetPredictor and ObservationLinearizer: the linear fast path and the nonlinear path agree on a
// linear map, the fused min-trace sum equals MinkowskiSumBuilder on the same terms, the linearised
// measurement matches its formula, non-finite Hessian bounds give a degenerate step and a set
// that contains nothing, and no step allocates.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "bb/core/random.h"
#include "bb/core/smooth_map.h"
#include "bb/envs/noise.h"
#include "bb/envs/scenario.h"
#include "bb/envs/simulate.h"
#include "bb/estimators/registry.h"
#include "bb/estimators/set_membership/observation_linearizer.h"
#include "bb/estimators/set_membership/set_predictor.h"
#include "gaussian_test_support.h"
#include "support/alloc_counter.h"
#include "support/random_matrices.h"

namespace bb {
namespace {

// Both sides of each comparison run the same O(n^2) formulas in a different order: they agree to
// a few hundred ulps of the largest entry; 1e-12 relative is far above that and far below any
// real difference.
constexpr double kSameFormulaTol = 1e-12;

using ::bb::testing::RandomGaussian;

// x -> A x + B u (or C x) as a SmoothMap with a zero Hessian.
using AffineMap = ::bb::testing::LinearSmoothMap;

// A map whose Hessian has no finite bound (as a map with a pole in the box would report).
class UnboundedCurvature final : public SmoothMap {
 public:
  UnboundedCurvature(int n, int m, int k) : SmoothMap(n, m, k) {}
  void Evaluate(const VecRef& x, const VecRef& /*u*/, Eigen::Ref<Vec> out) const override {
    out = x.head(out_dim());
  }
  void Jacobian(const VecRef& /*x*/, const VecRef& /*u*/, Eigen::Ref<Mat> jac) const override {
    jac.setIdentity();
  }
  void HessianBound(const VecRef& /*center*/, const VecRef& /*delta*/, const VecRef& /*u*/,
                    Eigen::Ref<Mat> bound) const override {
    bound.setConstant(std::numeric_limits<double>::infinity());
  }
};

LinearModel RandomLinearModel(Rng& rng, int n, int p, bool box) {
  LinearModel model;
  model.A = 0.3 * RandomGaussian(rng, n, n);
  model.B = RandomGaussian(rng, n, 1);
  model.C = RandomGaussian(rng, p, n);
  if (box) {
    model.process_noise = NoiseBound::MakeBox(Vec::Constant(n, 0.1));
    model.observation_noise = NoiseBound::MakeBox(Vec::Constant(p, 0.2));
  } else {
    const Mat f = 0.1 * RandomGaussian(rng, n, n);
    model.process_noise = NoiseBound::MakeEllipsoid(f * f.transpose());
    model.observation_noise = NoiseBound::MakeEllipsoid(0.04 * Mat::Identity(p, p));
  }
  model.initial_set = Ellipsoid(Vec::Zero(n), Mat::Identity(n, n));
  return model;
}

// The min-determinant sum is a fixed-point iteration that stops once no weight changes by more
// than 1e-10 (relative): inputs a few ulps apart may stop it an iteration apart, with shapes up to
// ~1e-7 apart (measured: 4.8e-8). 1e-6 still catches an algebraic difference (1e-3 or more).
constexpr double kDeterminantSameFormulaTol = 1e-6;

void ExpectSameSet(const Ellipsoid& a, const Ellipsoid& b, const std::string& what,
                   double shape_tol = kSameFormulaTol) {
  const double scale = std::max(1.0, a.shape().cwiseAbs().maxCoeff());
  EXPECT_LE((a.center() - b.center()).cwiseAbs().maxCoeff(),
            kSameFormulaTol * std::max(1.0, a.center().cwiseAbs().maxCoeff()))
      << what;
  EXPECT_LE((a.shape() - b.shape()).cwiseAbs().maxCoeff(), shape_tol * scale) << what;
}

// A linear f handed over as a SmoothMap goes through the nonlinear path with a zero remainder and
// must give the fast path's set. The two rounding covers differ by design (|f(c, u)| stands in for
// |B| |u|, set_predictor.h), by a few ulps of the magnitudes: the min-trace sets agree to
// kSameFormulaTol, the min-determinant ones to the iteration's stopping tolerance.
TEST(SetPredictor, NonlinearPathOnALinearMapEqualsTheFastPath) {
  Rng rng = MakeRng(31, {});
  for (const bool box : {true, false}) {
    for (const SetCriterion criterion : {SetCriterion::kMinTrace, SetCriterion::kMinDeterminant}) {
      const LinearModel linear = RandomLinearModel(rng, 4, 2, box);
      SystemModel wrapped(linear);
      wrapped.dynamics = std::make_shared<AffineMap>(linear.A, linear.B);
      SetPredictor fast(linear, criterion, 50);
      SetPredictor general(wrapped, criterion, 50);
      const Mat f = RandomGaussian(rng, 4, 4);
      Ellipsoid a(RandomGaussian(rng, 4, 1).col(0), f * f.transpose());
      Ellipsoid b = a;
      const Vec u = Vec::Constant(1, 0.7);
      for (int step = 0; step < 5; ++step) {
        ASSERT_EQ(fast.Predict(a, u), StepStatus::kOk);
        ASSERT_EQ(general.Predict(b, u), StepStatus::kOk);
        EXPECT_EQ(general.remainder(), Vec::Zero(4));
        ExpectSameSet(
            a, b,
            std::string(box ? "box " : "ellipsoid ") + std::string(ToString(criterion)) + " step " +
                std::to_string(step),
            criterion == SetCriterion::kMinTrace ? kSameFormulaTol : kDeterminantSameFormulaTol);
      }
    }
  }
}

// The fused min-trace closed form on the nonlinear path equals MinkowskiSumBuilder on the terms
// J P J^T, the remainder axis segments (plus the rounding cover) and W (derivations.md §1 and §5).
TEST(SetPredictor, NonlinearMinTraceEqualsTheBuilderOnTheSameTerms) {
  for (const char* shape : {"box", "ellipsoid"}) {
    const auto scenario = MakeScenario("pendulum", {{"noise_shape", shape}});
    const SystemModel& model = scenario->model();
    SetPredictor predictor(model, SetCriterion::kMinTrace, 50);
    Ellipsoid set = model.initial_set();
    const Vec u = Vec::Constant(1, 0.4);
    for (int step = 0; step < 10; ++step) {
      const Ellipsoid prior = set;
      ASSERT_EQ(predictor.Predict(set, u), StepStatus::kOk);
      // The same terms, built here from the model's calls.
      Mat jac(2, 2), hessian(4, 2);
      model.DynamicsJacobian(prior.center(), u, jac);
      Vec center(2), remainder(2);
      model.Propagate(prior.center(), u, center);
      const Vec delta = prior.shape().diagonal().cwiseMax(0).cwiseSqrt();
      LinearizationRemainder(*model.dynamics, prior.center(), delta, u, hessian, remainder);
      EXPECT_GT(remainder(1), 0);
      EXPECT_EQ(predictor.remainder(), remainder);
      MinkowskiSumBuilder builder(2, 2, 4);
      builder.AddShape(jac * prior.shape() * jac.transpose());
      for (int i = 0; i < 2; ++i) {
        builder.AddAxisSegment(i, remainder(i) + predictor.rounding_cover()(i));
      }
      if (model.process_noise().is_box()) {
        for (int i = 0; i < 2; ++i) {
          builder.AddAxisSegment(i, model.process_noise().half_widths()(i));
        }
      } else {
        builder.AddShape(model.process_noise().ellipsoid_shape());
      }
      Mat expected(2, 2);
      builder.Finish(SetCriterion::kMinTrace, expected);
      ExpectSameSet(set, Ellipsoid::Unchecked(center, expected),
                    std::string(shape) + " step " + std::to_string(step));
    }
  }
}

TEST(SetPredictor, UnboundedHessianGivesADegenerateSetThatContainsNothing) {
  Rng rng = MakeRng(32, {});
  SystemModel model(RandomLinearModel(rng, 3, 1, true));
  model.dynamics = std::make_shared<UnboundedCurvature>(3, 1, 3);
  for (const SetCriterion criterion : {SetCriterion::kMinTrace, SetCriterion::kMinDeterminant}) {
    SetPredictor predictor(model, criterion, 50);
    Ellipsoid set = model.initial_set();
    EXPECT_EQ(predictor.Predict(set, Vec::Zero(1)), StepStatus::kDegenerate);
    EXPECT_FALSE(set.shape().allFinite());
    EXPECT_FALSE(set.Contains(set.center()));
    EXPECT_FALSE(set.Contains(Vec::Zero(3)));
  }
}

TEST(ObservationLinearizer, LinearObservationIsACopy) {
  Rng rng = MakeRng(33, {});
  const LinearModel linear = RandomLinearModel(rng, 3, 2, true);
  ObservationLinearizer linearizer(linear);
  EXPECT_TRUE(linearizer.is_linear());
  const Vec y = RandomGaussian(rng, 2, 1).col(0);
  ASSERT_TRUE(linearizer.Linearize(linear.initial_set, y));
  EXPECT_EQ(linearizer.jacobian(), linear.C);
  EXPECT_EQ(linearizer.jacobian_transpose(), Mat(linear.C.transpose()));
  EXPECT_EQ(linearizer.linear_observation(), y);
  EXPECT_EQ(linearizer.remainder(), Vec::Zero(2));
}

// h(x) = l sin(x0), by hand: H = [l cos c0, 0], y_lin = y - l sin c0 + l cos(c0) c0, remainder
// 1/2 l max|sin| delta0^2 over [c0 - delta0, c0 + delta0] plus the rounding cover.
TEST(ObservationLinearizer, HorizontalPendulumMatchesTheFormula) {
  const double l = 1.3;
  const auto scenario =
      MakeScenario("pendulum", {{"measurement", "horizontal"}, {"length", "1.3"}});
  const SystemModel& model = scenario->model();
  ObservationLinearizer linearizer(model);
  EXPECT_FALSE(linearizer.is_linear());
  Vec c(2);
  c << 0.6, -0.2;
  Mat p(2, 2);
  p << 0.09, 0.01, 0.01, 0.25;
  const Ellipsoid set(c, p);
  const Vec y = Vec::Constant(1, 0.8);
  ASSERT_TRUE(linearizer.Linearize(set, y));
  // A few flops and one sin/cos from the same libm: a few ulps.
  constexpr double kTol = 1e-14;
  EXPECT_NEAR(linearizer.jacobian()(0, 0), l * std::cos(0.6), kTol);
  EXPECT_EQ(linearizer.jacobian()(0, 1), 0);
  EXPECT_NEAR(linearizer.jacobian_transpose()(0, 0), l * std::cos(0.6), kTol);
  EXPECT_NEAR(linearizer.linear_observation()(0), 0.8 - l * std::sin(0.6) + l * std::cos(0.6) * 0.6,
              kTol);
  // max |sin| over [0.3, 0.9] is sin(0.9); delta0 = 0.3.
  const double expected = 0.5 * l * std::sin(0.9) * 0.09;
  EXPECT_GE(linearizer.remainder()(0), expected);
  EXPECT_LE(linearizer.remainder()(0), expected + 1e-12);
}

TEST(ObservationLinearizer, UnboundedHessianIsReported) {
  Rng rng = MakeRng(34, {});
  SystemModel model(RandomLinearModel(rng, 3, 2, true));
  model.observation = std::make_shared<UnboundedCurvature>(3, 0, 2);
  ObservationLinearizer linearizer(model);
  EXPECT_FALSE(linearizer.Linearize(model.initial_set(), Vec::Zero(2)));
  // sm-ellipsoid skips such an update: degenerate, the predicted set kept.
  auto estimator = BuiltinRegistry().Create("sm-ellipsoid", model);
  estimator->Reset(model.initial_set());
  EXPECT_EQ(estimator->Update(Vec::Zero(2)), StepStatus::kDegenerate);
  EXPECT_EQ(estimator->belief().set.shape(), model.initial_set().shape());
}

// No heap allocation per step on every nonlinear configuration (both criteria; the ellipsoidal
// position measurement exercises the per-step effective R).
TEST(SmEllipsoidNonlinear, NoAllocationPerStep) {
  std::vector<std::pair<std::string, RawParams>> configs;
  for (const char* shape : {"box", "ellipsoid"}) {
    for (const char* measurement : {"angle", "horizontal", "position"}) {
      configs.push_back({"pendulum", {{"measurement", measurement}, {"noise_shape", shape}}});
    }
    configs.push_back({"van-der-pol", {{"noise_shape", shape}}});
  }
  const auto noise = MakeNoiseGenerator("boundary", {});
  for (const auto& [name, raw] : configs) {
    const auto scenario = MakeScenario(name, raw);
    Rng rng = MakeRng(35, {});
    const Trajectory traj = Simulate(*scenario, *noise, {.steps = 60}, rng);
    for (const char* criterion : {"trace", "determinant"}) {
      auto estimator =
          BuiltinRegistry().Create("sm-ellipsoid", scenario->model(), {{"criterion", criterion}});
      estimator->Reset(scenario->model().initial_set());
      testing::AllocationScope scope;
      for (int t = 0; t < traj.steps(); ++t) {
        if (t % 5 == 2) {
          estimator->UpdateMissing();
        } else {
          estimator->Update(traj.observations.col(t));
        }
        estimator->Predict(traj.inputs.col(t));
      }
      EXPECT_EQ(scope.count(), 0) << name << " " << raw.at("noise_shape") << " " << criterion;
    }
  }
}

}  // namespace
}  // namespace bb
