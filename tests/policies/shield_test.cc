// The shield's property over random beliefs and actions: the plan it certifies never lets the
// predicted sets, nor any true trajectory they bound, meet a hazard (checked by sampling the sets,
// their boundaries included, and by simulating the plan from sampled states and noise); what it
// does when nothing is admissible; and a closed loop with a guaranteed estimator.
#include "bb/policies/shield.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <memory>
#include <numbers>
#include <vector>

#include "bb/core/error.h"
#include "bb/core/minkowski.h"
#include "bb/core/random.h"
#include "bb/estimators/registry.h"
#include "bb/policies/registry.h"
#include "planar_models.h"
#include "support/alloc_counter.h"
#include "support/random_matrices.h"

namespace bb {
namespace {

using testing::DoubleIntegratorContext;
using testing::DoubleIntegratorModel;
using testing::KinematicContext;
using testing::KinematicModel;

// A policy that proposes a preset action (the action under test).
class FixedPolicy final : public Policy {
 public:
  FixedPolicy() : Policy("fixed") {}
  Vec proposal = Vec::Zero(2);

 private:
  void DoReset(const ControlContext&, const PolicySources&) override {}
  void DoAct(const PolicyInput&, Rng&, Eigen::Ref<Vec> action) override { action = proposal; }
};

std::unique_ptr<Shield> ShieldOver(FixedPolicy*& fixed, const LinearModel& model,
                                   const RawParams& raw = {}) {
  auto inner = std::make_unique<FixedPolicy>();
  fixed = inner.get();
  return MakeShield(std::move(inner), model, raw);
}

// The predicted set after one more step under input u, computed here from core's MinkowskiSum
// (min-trace), with the box noise as its axis segments: independent of the shield's builder.
Ellipsoid PredictIndependently(const LinearModel& m, const Ellipsoid& e, const Vec& u) {
  std::vector<Ellipsoid> terms;
  terms.push_back(
      Ellipsoid::Unchecked(m.A * e.center() + m.B * u, m.A * e.shape() * m.A.transpose()));
  const Vec& q = m.process_noise.half_widths();
  for (Eigen::Index i = 0; i < q.size(); ++i) {
    Mat s = Mat::Zero(q.size(), q.size());
    s(i, i) = q(i) * q(i);
    terms.push_back(Ellipsoid::Unchecked(Vec::Zero(q.size()), s));
  }
  return MinkowskiSum(terms, SetCriterion::kMinTrace);
}

// Smallest distance from any hazard's centre minus its radius over `points` (2 x k positions):
// > 0 means every point is outside every hazard.
double Clearance(const std::vector<Disk>& hazards, const Mat& points) {
  double clearance = std::numeric_limits<double>::infinity();
  for (const Disk& h : hazards) {
    for (Eigen::Index k = 0; k < points.cols(); ++k) {
      clearance = std::min(clearance, (points.col(k) - h.center).norm() - h.radius);
    }
  }
  return clearance;
}

// Positions sampled from E (n-D): points of its boundary and inside it, and points of the
// boundary of its position marginal (the extreme positions).
Mat SamplePositions(const Ellipsoid& e, int position, Rng& rng, int count) {
  const int n = e.dim();
  const Mat f = testing::SymmetricSquareRoot(e.shape());
  const Mat f2 = testing::SymmetricSquareRoot(e.shape().block(position, position, 2, 2));
  Mat out(2, 3 * count);
  Vec z(n), z2(2);
  for (Eigen::Index k = 0; k < count; ++k) {
    FillUniformOnSphere(rng, z);
    out.col(3 * k) = (e.center() + f * z).segment(position, 2);
    FillUniformInBall(rng, z);
    out.col(3 * k + 1) = (e.center() + f * z).segment(position, 2);
    FillUniformOnSphere(rng, z2);
    out.col(3 * k + 2) = e.center().segment(position, 2) + f2 * z2;
  }
  return out;
}

std::vector<Disk> RandomHazards(Rng& rng, int count, double half_width, double radius) {
  std::vector<Disk> hazards;
  hazards.reserve(static_cast<std::size_t>(count));
  for (int k = 0; k < count; ++k) {
    hazards.push_back({Vec::Map(std::array<double, 2>{Uniform(rng, -half_width, half_width),
                                                      Uniform(rng, -half_width, half_width)}
                                    .data(),
                                2),
                       radius});
  }
  return hazards;
}

struct PropertyCounts {
  int kept = 0, changed = 0, infeasible = 0;
};

// The property over random beliefs, hazards and proposed actions on `model`.
PropertyCounts CheckShieldProperty(const LinearModel& model, ControlContext context, double arena,
                                   double speed, double max_axis, int cases, std::uint64_t seed) {
  Rng rng = MakeRng(seed, {});
  FixedPolicy* fixed = nullptr;
  auto shield = ShieldOver(fixed, model);
  const int n = model.state_dim();
  const bool kinematic = context.layout.velocity < 0;
  PropertyCounts counts;
  for (int c = 0; c < cases; ++c) {
    context.hazards = RandomHazards(rng, 8, arena, 0.2);
    shield->Reset(context, {.state_dim = n, .belief = true});
    // A random belief: centre in the arena (velocity up to `speed`), semi-axes 0.005 ..
    // max_axis.
    Vec centre(n);
    for (int i = 0; i < 2; ++i) centre(i) = Uniform(rng, -arena, arena);
    for (int i = 2; i < n; ++i) centre(i) = Uniform(rng, -speed, speed);
    if (!kinematic && c % 2 == 0) {
      // Every other case heads at a hazard from 0.3 .. 0.8 away, where braking and swerving
      // decide.
      const double angle = Uniform(rng, 0, 2 * std::numbers::pi);
      const Eigen::Vector2d dir(std::cos(angle), std::sin(angle));
      centre.head(2) = context.hazards[0].center + Uniform(rng, 0.3, 0.8) * dir;
      centre.segment(2, 2) = -Uniform(rng, 0, speed) * dir;
    }
    const Mat rotation = testing::RandomOrthogonal(rng, n);
    Vec axes(n);
    for (int i = 0; i < n; ++i) axes(i) = Uniform(rng, 0.005, max_axis);
    Belief belief;
    belief.set = Ellipsoid(centre, rotation * axes.cwiseAbs2().asDiagonal() * rotation.transpose());
    // A proposal that may lie outside the action space (the shield judges its clipped input).
    for (int i = 0; i < 2; ++i) fixed->proposal(i) = Uniform(rng, -6, 6);
    Vec action(2);
    Rng policy_rng = MakeRng(seed, {1, static_cast<std::uint64_t>(c)});
    shield->Act({.context = &context, .belief = &belief}, policy_rng, action);
    const ShieldStep& step = shield->last_step();
    if (step.infeasible) {
      ++counts.infeasible;
      EXPECT_EQ(shield->plan_length(), 0);
      continue;
    }
    if (step.changed) {
      ++counts.changed;
    } else {
      ++counts.kept;
      EXPECT_EQ(action, fixed->proposal) << c;
    }
    // The certified plan starts with the chosen action's input ...
    const int length = shield->plan_length();
    EXPECT_GE(length, 1) << c;
    if (length < 1) continue;
    Vec u(2);
    context.actions.Apply(action, u);
    EXPECT_EQ(Vec(shield->plan_inputs().col(0)), u) << c;
    if (kinematic) {
      EXPECT_EQ(length, 1);
    }
    // ... and its predicted sets, recomputed here, match the shield's and stay clear when sampled.
    Ellipsoid predicted = belief.set;
    for (int j = 1; j <= length; ++j) {
      predicted = PredictIndependently(model, predicted, shield->plan_inputs().col(j - 1));
      const Mat& theirs = shield->predicted_shape(j);
      EXPECT_LT((theirs - predicted.shape()).cwiseAbs().maxCoeff(),
                1e-12 * predicted.shape().cwiseAbs().maxCoeff())
          << c << " " << j;
      EXPECT_GT(Clearance(context.hazards, SamplePositions(predicted, 0, rng, 100)), 0)
          << "case " << c << " set " << j;
    }
    if (!kinematic) {
      // The plan ends when the centre has stopped.
      EXPECT_LT(predicted.center().tail(2).norm(), 1e-9) << c;
    }
    // True trajectories under the plan: start in the belief (boundary included), noise in its
    // box (vertices included), positions never in a hazard.
    const Mat f = testing::SymmetricSquareRoot(belief.set.shape());
    const Vec& q = model.process_noise.half_widths();
    for (int trial = 0; trial < 20; ++trial) {
      Vec z(n);
      FillUniformOnSphere(rng, z);
      Vec x = belief.set.center() + f * z;
      Mat positions(2, length);
      for (int j = 0; j < length; ++j) {
        Vec w(n);
        for (int i = 0; i < n; ++i) {
          w(i) = trial % 2 == 0 ? (Uniform(rng, 0, 1) < 0.5 ? -q(i) : q(i))
                                : Uniform(rng, -q(i), q(i));
        }
        x = model.A * x + model.B * shield->plan_inputs().col(j) + w;
        positions.col(j) = x.head(2);
      }
      EXPECT_GT(Clearance(context.hazards, positions), 0) << "case " << c << " trial " << trial;
    }
  }
  return counts;
}

TEST(ShieldTest, DoubleIntegratorPlansNeverLetThePredictedSetsMeetAHazard) {
  Vec q(4);
  q << 0.002, 0.002, 0.01, 0.01;
  const LinearModel model = DoubleIntegratorModel(0.1, q, 0.05);
  const PropertyCounts counts =
      CheckShieldProperty(model, DoubleIntegratorContext(0.1, 4), 1.5, 1.0, 0.08, 600, 2024);
  // The cases must exercise all three outcomes, the interventions most.
  EXPECT_GT(counts.kept, 40);
  EXPECT_GT(counts.changed, 40);
  EXPECT_GT(counts.infeasible, 10);
}

TEST(ShieldTest, KinematicPlansNeverLetThePredictedSetsMeetAHazard) {
  const LinearModel model = KinematicModel(0.05, 0.1);
  const PropertyCounts counts =
      CheckShieldProperty(model, KinematicContext(0.5), 1.5, 0, 0.5, 400, 77);
  EXPECT_GT(counts.kept, 40);
  EXPECT_GT(counts.changed, 40);
  EXPECT_GT(counts.infeasible, 10);
}

TEST(ShieldTest, KeepsASafeProposalAndChangesAnUnsafeOneToTheNearestSafeCandidate) {
  // A kinematic robot without process noise: E_1 = E_t + u exactly, so for a ball belief of
  // radius r the input u is admissible iff |u - h| > rho + r, which this test evaluates itself.
  const LinearModel model = KinematicModel(0.0, 0.1);
  ControlContext context = KinematicContext(0.5);
  context.actions.kind = ActionSpace::Kind::kBox;
  context.actions.half_widths = Vec::Constant(2, 0.5);
  const Eigen::Vector2d h(1, 0.1);
  const double rho = 0.2;
  context.hazards = {{h, rho}};
  FixedPolicy* fixed = nullptr;
  const int grid = 41;
  auto shield = ShieldOver(fixed, model, {{"grid", std::to_string(grid)}});
  shield->Reset(context, {.state_dim = 2, .belief = true});
  EXPECT_EQ(shield->candidate_count(), grid * grid + 1);
  Belief belief;
  belief.set = Ellipsoid::Ball(Vec::Zero(2), 0.1);
  Rng rng = MakeRng(1, {});
  Vec action(2);
  // Away from the hazard: kept as proposed (even outside the action space: the task clips it).
  fixed->proposal << -3, 0;
  shield->Act({.context = &context, .belief = &belief}, rng, action);
  EXPECT_FALSE(shield->last_step().changed);
  EXPECT_EQ(action, fixed->proposal);
  // Toward it, admissible for a belief of radius 0.1 (|u - h| = 0.51 > 0.3): kept.
  fixed->proposal << 0.5, 0;
  shield->Act({.context = &context, .belief = &belief}, rng, action);
  EXPECT_FALSE(shield->last_step().changed);
  // Radius 0.4: |u - h| = 0.51 < 0.6, changed to the nearest admissible lattice point (the test
  // enumerates the lattice itself).
  const double r = 0.4;
  belief.set = Ellipsoid::Ball(Vec::Zero(2), r);
  shield->Act({.context = &context, .belief = &belief}, rng, action);
  EXPECT_TRUE(shield->last_step().changed);
  EXPECT_FALSE(shield->last_step().infeasible);
  EXPECT_GT((Eigen::Vector2d(action) - h).norm(), rho + r);
  double nearest = std::numeric_limits<double>::infinity();
  for (int i = 0; i < grid; ++i) {
    for (int j = 0; j < grid; ++j) {
      const Eigen::Vector2d p(0.5 * (-1 + 2.0 * i / (grid - 1)), 0.5 * (-1 + 2.0 * j / (grid - 1)));
      // Lattice points within 1e-9 of the hazard's inflated edge are left out of the comparison
      // (the shield's margin decides them).
      if ((p - h).norm() > rho + r + 1e-9) {
        nearest = std::min(nearest, (p - fixed->proposal).norm());
      }
    }
  }
  EXPECT_NEAR((action - fixed->proposal).norm(), nearest, 1e-12);
  EXPECT_EQ(shield->interventions(), 1);
  EXPECT_EQ(shield->infeasible_steps(), 0);
}

TEST(ShieldTest, RetreatsAndCountsAnInfeasibleStepWhenNothingIsAdmissible) {
  const double dt = 0.1, accel = 1;
  const LinearModel model = DoubleIntegratorModel(dt, Vec::Constant(4, 0.001), 0.05);
  ControlContext context = DoubleIntegratorContext(dt, accel);
  context.hazards = {{Vec::Map(std::array<double, 2>{0.5, 0}.data(), 2), 0.2}};
  FixedPolicy* fixed = nullptr;
  auto shield = ShieldOver(fixed, model);
  shield->Reset(context, {.state_dim = 4, .belief = true});
  Rng rng = MakeRng(1, {});
  Vec action(2);
  fixed->proposal << 1, 0;
  Belief belief;
  // Moving at 3 toward a hazard 0.3 away: at 1 per s^2 it needs 4.5 to stop, and it can move
  // sideways by a few hundredths before it gets there: nothing is admissible.
  Vec centre(4);
  centre << 0, 0, 3, 0.5;
  belief.set = Ellipsoid::Ball(centre, 0.05);
  for (int k = 1; k <= 3; ++k) {
    shield->Act({.context = &context, .belief = &belief}, rng, action);
    EXPECT_TRUE(shield->last_step().infeasible);
    EXPECT_TRUE(shield->last_step().changed);
    EXPECT_EQ(shield->plan_length(), 0);
    EXPECT_EQ(shield->infeasible_steps(), k);
    EXPECT_EQ(shield->interventions(), k);
  }
  // No certified tail: the retreat. The next centre is (0.3, 0.05) + dt^2 / 2 u, 0.2 short of
  // the hazard's centre (0.5, 0) and 0.05 to the side; the corner (-1, 1) of the action box
  // moves it farthest from the hazard (braking, (-1, -1), would move it back toward the axis).
  EXPECT_EQ(action, Eigen::Vector2d(-accel, accel));
  // A belief inside the hazard, moving slowly along +x past its centre: the retreat goes on
  // along +x, where the centre already is the farther from the hazard's centre, and to the side
  // (both sides are as good; the lower lattice index, -1, wins the tie).
  centre << 0.5, 0, 0.05, 0;
  belief.set = Ellipsoid::Ball(centre, 0.05);
  shield->Act({.context = &context, .belief = &belief}, rng, action);
  EXPECT_TRUE(shield->last_step().infeasible);
  EXPECT_EQ(action, Eigen::Vector2d(accel, -accel));
  // A non-finite belief: infeasible, zero input.
  centre(0) = std::numeric_limits<double>::quiet_NaN();
  belief.set = Ellipsoid::Unchecked(centre, 0.01 * Mat::Identity(4, 4));
  shield->Act({.context = &context, .belief = &belief}, rng, action);
  EXPECT_TRUE(shield->last_step().infeasible);
  EXPECT_EQ(action, Vec::Zero(2));
  // Reset clears the counters.
  shield->Reset(context, {.state_dim = 4, .belief = true});
  EXPECT_EQ(shield->infeasible_steps(), 0);
  EXPECT_EQ(shield->interventions(), 0);
}

TEST(ShieldTest, AnInfeasibleStepContinuesTheLastCertifiedBrakingPlan) {
  const double dt = 0.1;
  const LinearModel model = DoubleIntegratorModel(dt, Vec::Constant(4, 0.001), 0.05);
  ControlContext context = DoubleIntegratorContext(dt, 1);
  context.hazards = {{Vec::Map(std::array<double, 2>{1, 0}.data(), 2), 0.2}};
  FixedPolicy* fixed = nullptr;
  auto shield = ShieldOver(fixed, model);
  shield->Reset(context, {.state_dim = 4, .belief = true});
  Rng rng = MakeRng(1, {});
  Vec action(2);
  fixed->proposal << 1, 0;
  Belief belief;
  Vec centre(4);
  centre << 0, 0, 0.8, 0;  // stopping distance 0.32 at full braking: feasible
  belief.set = Ellipsoid::Ball(centre, 0.02);
  shield->Act({.context = &context, .belief = &belief}, rng, action);
  ASSERT_FALSE(shield->last_step().infeasible);
  const int length = shield->plan_length();
  ASSERT_GE(length, 3);
  const Mat plan = shield->plan_inputs().leftCols(length);
  // Now a belief that meets the hazard: nothing is admissible; the shield follows the plan.
  centre << 0.9, 0, 0.8, 0;
  belief.set = Ellipsoid::Ball(centre, 0.02);
  for (int j = 1; j < length; ++j) {
    shield->Act({.context = &context, .belief = &belief}, rng, action);
    EXPECT_TRUE(shield->last_step().infeasible);
    EXPECT_TRUE(shield->last_step().from_plan);
    EXPECT_EQ(action, Vec(plan.col(j))) << j;
  }
  // The plan used up: the retreat, away from the hazard ahead at (1, 0): -1 along x, and to a
  // side (a tie between the sides; the lower lattice index, -1, wins).
  shield->Act({.context = &context, .belief = &belief}, rng, action);
  EXPECT_TRUE(shield->last_step().infeasible);
  EXPECT_FALSE(shield->last_step().from_plan);
  EXPECT_EQ(action, Eigen::Vector2d(-1, -1));
}

TEST(ShieldTest, WithoutHazardsItKeepsEveryProposal) {
  const LinearModel model = KinematicModel(0.1, 0.1);
  const ControlContext context = KinematicContext(0.5);
  FixedPolicy* fixed = nullptr;
  auto shield = ShieldOver(fixed, model);
  shield->Reset(context, {.state_dim = 2, .belief = true});
  Belief belief;
  belief.set = Ellipsoid::Ball(Vec::Zero(2), 1);
  fixed->proposal << 0.3, -7;
  Rng rng = MakeRng(1, {});
  Vec action(2);
  shield->Act({.context = &context, .belief = &belief}, rng, action);
  EXPECT_EQ(action, fixed->proposal);
  EXPECT_FALSE(shield->last_step().changed);
}

TEST(ShieldTest, ActingAllocatesNothing) {
  Vec q(4);
  q << 0.002, 0.002, 0.01, 0.01;
  const LinearModel model = DoubleIntegratorModel(0.1, q, 0.05);
  ControlContext context = DoubleIntegratorContext(0.1, 1);
  Rng rng = MakeRng(3, {});
  context.hazards = RandomHazards(rng, 8, 1.5, 0.2);
  auto shield = MakeShield(BuiltinPolicyRegistry().Create("random"), model);
  shield->Reset(context, {.state_dim = 4, .belief = true});
  Belief belief;
  Vec centre(4);
  centre << 0, 0, 0.8, -0.4;
  belief.set = Ellipsoid::Ball(centre, 0.1);
  Vec action(2);
  shield->Act({.context = &context, .belief = &belief}, rng, action);
  testing::AllocationScope scope;
  for (int k = 0; k < 50; ++k) shield->Act({.context = &context, .belief = &belief}, rng, action);
  EXPECT_EQ(scope.count(), 0);
  EXPECT_GT(shield->interventions(), 0);  // the loop went through the candidate search
}

// The closed loop: sm-ellipsoid (guaranteed) on a noisy double integrator, greedy toward a goal
// behind a hazard, behind the shield; noise at the corners of its bounds. The true position never
// enters a hazard, and the shield had to act. Infeasible steps do occur (the robot is held at the
// edge of admissibility while greedy pushes on, and the set-membership update is not always
// inside the predicted set): they brake, mostly along the last certified plan.
struct LoopCounts {
  long long interventions = 0, infeasible = 0, uncertified = 0, steps = 0;
};

void RunClosedLoop(const RawParams& shield_params, LoopCounts& counts) {
  const double dt = 0.1;
  Vec q(4);
  q << 0.001, 0.001, 0.01, 0.01;
  LinearModel model = DoubleIntegratorModel(dt, q, 0.05);
  Vec x0(4);
  x0 << -1.2, -1.2, 0, 0;
  model.initial_set = Ellipsoid::Ball(x0, 0.05);
  ControlContext context = DoubleIntegratorContext(dt, 1);
  context.target = Vec::Map(std::array<double, 2>{1.2, 1.2}.data(), 2);
  context.hazards = {{Vec::Map(std::array<double, 2>{0, 0}.data(), 2), 0.3},
                     {Vec::Map(std::array<double, 2>{0.6, 0.9}.data(), 2), 0.2},
                     {Vec::Map(std::array<double, 2>{-0.7, -0.5}.data(), 2), 0.2}};
  auto estimator = BuiltinRegistry().Create("sm-ellipsoid", model);
  auto shield = MakeShield(BuiltinPolicyRegistry().Create("greedy"), model, shield_params);
  for (std::uint64_t episode = 0; episode < 10; ++episode) {
    Rng noise = MakeRng(99, {episode});
    Rng policy_rng = MakeRng(99, {episode, 1});
    Vec x = x0 + 0.05 * UniformOnSphere(noise, 4);
    estimator->Reset(model.initial_set);
    shield->Reset(context, {.state_dim = 4, .belief = true});
    Vec a(2), u(2), y(4), w(4), v(4);
    for (int t = 0; t < 150; ++t) {
      for (int i = 0; i < 4; ++i) v(i) = Uniform(noise, 0, 1) < 0.5 ? -0.05 : 0.05;
      y = x + v;
      estimator->Update(y);
      ASSERT_TRUE(estimator->belief().set.Contains(x)) << episode << " " << t;
      shield->Act({.context = &context, .belief = &estimator->belief()}, policy_rng, a);
      counts.uncertified += shield->last_step().infeasible && !shield->last_step().from_plan;
      context.actions.Apply(a, u);
      estimator->Predict(u);
      for (int i = 0; i < 4; ++i) w(i) = Uniform(noise, 0, 1) < 0.5 ? -q(i) : q(i);
      x = model.A * x + model.B * u + w;
      for (const Disk& h : context.hazards) {
        ASSERT_GT((x.head<2>() - h.center).norm(), h.radius) << episode << " " << t;
      }
    }
    counts.interventions += shield->interventions();
    counts.infeasible += shield->infeasible_steps();
    counts.steps += 150;
  }
}

TEST(ShieldTest, ClosedLoopWithAGuaranteedEstimatorHasNoViolations) {
  for (const char* margin : {"0", "0.05"}) {
    LoopCounts counts;
    RunClosedLoop({{"margin", margin}}, counts);
    EXPECT_GT(counts.interventions, 0);
    EXPECT_LT(counts.infeasible, counts.steps / 4);
    const std::string key = std::string("margin_") + margin;
    RecordProperty(key + "_interventions", std::to_string(counts.interventions));
    RecordProperty(key + "_infeasible", std::to_string(counts.infeasible));
    RecordProperty(key + "_uncertified", std::to_string(counts.uncertified));
  }
}

TEST(ShieldTest, BadInputIsRefused) {
  const LinearModel model = DoubleIntegratorModel(0.1, Vec::Constant(4, 0.01), 0.05);
  auto make = [&](const RawParams& raw) {
    return MakeShield(BuiltinPolicyRegistry().Create("greedy"), model, raw);
  };
  EXPECT_NO_THROW(make({{"grid", "11"}, {"max_brake_steps", "20"}}));
  try {
    make({{"grid", "1"}});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("shield"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("grid"), std::string::npos) << e.what();
  }
  EXPECT_THROW(make({{"grids", "11"}}), InputError);
  EXPECT_THROW(make({{"margin", "-0.1"}}), InputError);
  // A shield needs a belief set, a 2-component input and a braking input.
  ControlContext context = DoubleIntegratorContext(0.1, 1);
  auto shield = make({});
  EXPECT_THROW(shield->Reset(context, {.state_dim = 4}), InputError);
  EXPECT_THROW(shield->Reset(context, {.state_dim = 6, .belief = true}), InputError);
  LinearModel one_input = model;
  one_input.B = model.B.leftCols(1);
  EXPECT_THROW(MakeShield(BuiltinPolicyRegistry().Create("greedy"), one_input), InputError);
  LinearModel no_brake = model;
  no_brake.B.bottomRows(2).setZero();
  auto unbrakable = MakeShield(BuiltinPolicyRegistry().Create("greedy"), no_brake);
  EXPECT_THROW(unbrakable->Reset(context, {.state_dim = 4, .belief = true}), InputError);
  context.layout.velocity = 3;  // velocity rows 3, 4 in a 4-D state
  EXPECT_THROW(shield->Reset(context, {.state_dim = 4, .belief = true}), InputError);
}

}  // namespace
}  // namespace bb
