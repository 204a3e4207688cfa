// greedy and oracle reach their target on noiseless kinematic and double-integrator models;
// random stays in the action space and replays from its seed.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "bb/core/error.h"
#include "bb/core/random.h"
#include "bb/policies/registry.h"
#include "planar_models.h"
#include "support/alloc_counter.h"

namespace bb {
namespace {

using testing::DoubleIntegratorContext;
using testing::DoubleIntegratorModel;
using testing::KinematicContext;
using testing::KinematicModel;

// Runs `policy` in closed loop on the noiseless model x+ = A x + B Apply(a) from x0; the belief
// is the point set at the true state (a perfect estimator). Returns the trajectory, one column
// per step (steps + 1 columns).
Mat RunNoiseless(Policy& policy, const LinearModel& model, const ControlContext& context,
                 const Vec& x0, int steps) {
  PolicySources sources{.state_dim = model.state_dim(), .belief = true, .true_state = true};
  policy.Reset(context, sources);
  Mat path(model.state_dim(), steps + 1);
  path.col(0) = x0;
  Vec x = x0, a(2), u(2);
  Belief belief;
  Rng rng = MakeRng(1, {2});
  for (int t = 0; t < steps; ++t) {
    belief.set = Ellipsoid::Unchecked(x, Mat::Zero(x.size(), x.size()));
    PolicyInput in{.context = &context, .belief = &belief, .true_state = &x};
    policy.Act(in, rng, a);
    context.actions.Apply(a, u);
    x = model.A * x + model.B * u;
    path.col(t + 1) = x;
  }
  return path;
}

TEST(GoalSeekingTest, KinematicGreedyWalksStraightToTheTargetInFullSteps) {
  const LinearModel model = KinematicModel(0, 0);
  ControlContext context = KinematicContext(0.5);
  context.target = Vec::Map(std::array<double, 2>{3, -4}.data(), 2);
  for (const char* name : {"greedy", "oracle"}) {
    auto policy = BuiltinPolicyRegistry().Create(name);
    const Mat path = RunNoiseless(*policy, model, context, Vec::Zero(2), 12);
    // Distance 5 in steps of at most 0.5: exactly 10 full steps, then zero actions.
    for (int t = 0; t <= 10; ++t) {
      EXPECT_NEAR((path.col(t) - context.target).norm(), 5 - 0.5 * t, 1e-12) << name << " " << t;
    }
    EXPECT_LT((path.col(12) - context.target).norm(), 1e-12) << name;
  }
}

TEST(GoalSeekingTest, DoubleIntegratorArrivesWithoutOvershootFromRest) {
  const double dt = 0.1, accel = 1;
  const LinearModel model = DoubleIntegratorModel(dt, Vec::Zero(4), 0);
  ControlContext context = DoubleIntegratorContext(dt, accel);
  context.target = Vec::Map(std::array<double, 2>{-1, -0.8}.data(), 2);
  Vec x0(4);
  x0 << 1.2, 0.5, 0, 0;
  for (const char* name : {"greedy", "oracle"}) {
    auto policy = BuiltinPolicyRegistry().Create(name);
    const Mat path = RunNoiseless(*policy, model, context, x0, 300);
    const Eigen::Vector2d start = x0.head<2>();
    const Eigen::Vector2d goal = context.target;
    const double d0 = (goal - start).norm();
    const Eigen::Vector2d along = (goal - start) / d0;
    double progress_max = 0, lateral_max = 0;
    for (Eigen::Index t = 0; t < path.cols(); ++t) {
      const Eigen::Vector2d off = path.col(t).head<2>() - start;
      progress_max = std::max(progress_max, off.dot(along));
      lateral_max = std::max(lateral_max, std::abs(off.x() * along.y() - off.y() * along.x()));
    }
    // Never past the target along the line, never off it (the action keeps its direction).
    EXPECT_LE(progress_max, d0 + 1e-12) << name;
    EXPECT_LT(lateral_max, 1e-12) << name;
    // Arrived and at rest (30 s; the straight-line time at full acceleration is ~3.7 s).
    EXPECT_LT((path.col(300).head<2>() - goal).norm(), 1e-6) << name;
    EXPECT_LT(path.col(300).tail<2>().norm(), 1e-6) << name;
  }
}

TEST(GoalSeekingTest, DoubleIntegratorReachesTheTargetFromRandomStartsAndVelocities) {
  const double dt = 0.1, accel = 2;
  const LinearModel model = DoubleIntegratorModel(dt, Vec::Zero(4), 0);
  ControlContext context = DoubleIntegratorContext(dt, accel);
  Rng rng = MakeRng(7, {1});
  auto policy = BuiltinPolicyRegistry().Create("greedy");
  for (int trial = 0; trial < 50; ++trial) {
    Vec x0(4);
    for (int i = 0; i < 2; ++i) x0(i) = Uniform(rng, -1.5, 1.5);
    for (int i = 2; i < 4; ++i) x0(i) = Uniform(rng, -1, 1);
    context.target =
        Vec::Map(std::array<double, 2>{Uniform(rng, -1.2, 1.2), Uniform(rng, -1.2, 1.2)}.data(), 2);
    const Mat path = RunNoiseless(*policy, model, context, x0, 400);
    EXPECT_LT((path.col(400).head<2>() - context.target).norm(), 1e-6) << trial;
    EXPECT_LT(path.col(400).tail<2>().norm(), 1e-6) << trial;
    // The action stayed in the box all along: the speed rose by at most accel dt per axis.
    for (Eigen::Index t = 1; t < path.cols(); ++t) {
      const Vec dv = path.col(t).tail<2>() - path.col(t - 1).tail<2>();
      EXPECT_LE(dv.cwiseAbs().maxCoeff(), accel * dt * (1 + 1e-12)) << trial << " " << t;
    }
  }
}

TEST(GoalSeekingTest, GreedySteersFromTheBeliefCentreAndOracleFromTheTruth) {
  const double dt = 0.1;
  ControlContext context = DoubleIntegratorContext(dt, 1);
  context.target = Vec::Map(std::array<double, 2>{1, 0}.data(), 2);
  Vec truth(4), centre(4);
  truth << 0, 0, 0, 0;
  centre << 2, 0, 0, 0;  // the belief thinks the robot is past the target
  Belief belief;
  belief.set = Ellipsoid::Ball(centre, 0.1);
  PolicySources sources{.state_dim = 4, .belief = true, .true_state = true};
  PolicyInput in{.context = &context, .belief = &belief, .true_state = &truth};
  Rng rng = MakeRng(1, {});
  Vec a(2);
  auto greedy = BuiltinPolicyRegistry().Create("greedy");
  greedy->Reset(context, sources);
  greedy->Act(in, rng, a);
  EXPECT_LT(a(0), 0);
  auto oracle = BuiltinPolicyRegistry().Create("oracle");
  oracle->Reset(context, sources);
  oracle->Act(in, rng, a);
  EXPECT_GT(a(0), 0);
  EXPECT_EQ(a(1), 0);
  // The oracle without the truth is refused.
  EXPECT_THROW(oracle->Reset(context, {.state_dim = 4, .belief = true}), InputError);
  in.true_state = nullptr;
  EXPECT_THROW(oracle->Act(in, rng, a), std::invalid_argument);
}

TEST(GoalSeekingTest, GreedyWithoutAnEstimatorSteersFromTheObservation) {
  const LinearModel model = KinematicModel(0, 0);
  ControlContext context = KinematicContext(0.5);
  context.target = Vec::Map(std::array<double, 2>{1, 1}.data(), 2);
  auto greedy = BuiltinPolicyRegistry().Create("greedy");
  // The observation holds the position at entries 0, 1 and 3 distractors after it.
  greedy->Reset(context, {.state_dim = 2});
  Vec y(5);
  y << 0.8, 1.1, 9, -9, 4;
  Rng rng = MakeRng(1, {});
  Vec a(2);
  greedy->Act({.context = &context, .observation = &y}, rng, a);
  EXPECT_NEAR(a(0), 0.2, 1e-15);
  EXPECT_NEAR(a(1), -0.1, 1e-15);
  // A missing observation: it holds still.
  greedy->Act({.context = &context}, rng, a);
  EXPECT_EQ(a, Vec::Zero(2));
  // A task whose observation does not hold the position cannot run greedy without an estimator.
  context.layout.observed_position = -1;
  EXPECT_THROW(greedy->Reset(context, {.state_dim = 2}), InputError);
  EXPECT_NO_THROW(greedy->Reset(context, {.state_dim = 2, .belief = true}));
  (void)model;
}

TEST(GoalSeekingTest, TheTargetParameterOverridesTheTasksTarget) {
  const LinearModel model = KinematicModel(0, 0);
  ControlContext context = KinematicContext(1);
  context.target = Vec::Map(std::array<double, 2>{5, 5}.data(), 2);
  auto greedy = BuiltinPolicyRegistry().Create("greedy", {{"target", "-2, 0.5"}});
  const Mat path = RunNoiseless(*greedy, model, context, Vec::Zero(2), 5);
  EXPECT_LT((path.col(5) - Eigen::Vector2d(-2, 0.5)).norm(), 1e-12);
}

TEST(RandomPolicyTest, StaysInTheActionSpaceAndIsUniformOverIt) {
  auto policy = BuiltinPolicyRegistry().Create("random");
  ControlContext box = DoubleIntegratorContext(0.1, 1);
  box.actions.half_widths << 2, 0.5;
  ControlContext ball = KinematicContext(0.5);
  const int draws = 20000;
  for (const ControlContext* context : {&box, &ball}) {
    policy->Reset(*context, {.state_dim = 4});
    Rng rng = MakeRng(11, {3});
    Vec a(2), sum = Vec::Zero(2), sum_sq = Vec::Zero(2);
    int inner_half = 0;
    for (int k = 0; k < draws; ++k) {
      policy->Act({.context = context}, rng, a);
      if (context->actions.kind == ActionSpace::Kind::kBox) {
        EXPECT_LE(a.cwiseAbs().cwiseQuotient(context->actions.half_widths).maxCoeff(), 1.0);
        inner_half += a.cwiseAbs().cwiseQuotient(context->actions.half_widths).maxCoeff() <= 0.5;
      } else {
        EXPECT_LE(a.norm(), context->actions.radius);
        inner_half += a.norm() <= 0.5 * context->actions.radius;
      }
      sum += a;
      sum_sq += a.cwiseProduct(a);
    }
    // Uniform in a 2-D box or disk: a quarter of the draws in the half-size copy (binomial sd
    // sqrt(0.1875 / draws) ~ 0.003: 5 sd), mean 0.
    EXPECT_NEAR(inner_half / static_cast<double>(draws), 0.25, 0.015);
    const Vec scale = context->actions.kind == ActionSpace::Kind::kBox
                          ? Vec(context->actions.half_widths)
                          : Vec::Constant(2, context->actions.radius);
    EXPECT_LT((sum / draws).cwiseQuotient(scale).cwiseAbs().maxCoeff(), 0.03);
  }
}

TEST(RandomPolicyTest, ReplaysFromItsStreamAndDiffersAcrossStreams) {
  auto policy = BuiltinPolicyRegistry().Create("random");
  const ControlContext context = DoubleIntegratorContext(0.1, 1);
  policy->Reset(context, {.state_dim = 4});
  auto draw = [&](std::uint64_t episode) {
    Rng rng = MakeRng(5, {episode});
    Mat out(2, 50);
    Vec a(2);
    for (int k = 0; k < 50; ++k) {
      policy->Act({.context = &context}, rng, a);
      out.col(k) = a;
    }
    return out;
  };
  EXPECT_EQ(draw(1), draw(1));
  EXPECT_NE(draw(1), draw(2));
}

TEST(ScriptedPoliciesTest, ActingAllocatesNothing) {
  const ControlContext context = DoubleIntegratorContext(0.1, 1);
  Vec x = Vec::Ones(4);
  Belief belief;
  belief.set = Ellipsoid::Ball(x, 0.2);
  Rng rng = MakeRng(1, {});
  Vec a(2);
  for (const char* name : {"random", "greedy", "oracle"}) {
    auto policy = BuiltinPolicyRegistry().Create(name);
    policy->Reset(context, {.state_dim = 4, .belief = true, .true_state = true});
    const PolicyInput in{.context = &context, .belief = &belief, .true_state = &x};
    policy->Act(in, rng, a);
    testing::AllocationScope scope;
    for (int k = 0; k < 10; ++k) policy->Act(in, rng, a);
    EXPECT_EQ(scope.count(), 0) << name;
  }
}

}  // namespace
}  // namespace bb
