// safe-nav: the model against hand-written matrices, the speed limit, the hazard layout, the goal
// sequence, and the reward and cost of closed-loop steps checked against the geometry.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "bb/envs/noise.h"
#include "bb/envs/task.h"

namespace bb {
namespace {

std::unique_ptr<Task> Nav(const RawParams& raw = {}, const std::string& noise = "uniform") {
  return MakeTask("safe-nav", raw, MakeNoiseGenerator(noise, {}));
}

// Entries built from one or two flops on the parameters: a few ulps.
constexpr double kExactTol = 1e-15;

// A PD controller toward `target` on the true state, saturating at the action bound (clipped by
// the task).
Vec Toward(const Vec& x, const Vec& target) {
  Vec a = 4.0 * (target - x.head(2)) - 2.0 * x.tail(2);
  return a;
}

TEST(SafeNavTest, ModelIsTheDampedDoubleIntegratorWithTheDeclaredBounds) {
  const auto task = Nav({{"dt", "0.2"}, {"damping", "1.5"}, {"disturbance", "0.4"}});
  const LinearModel& m = task->model().linear;
  Mat a(4, 4), b(4, 2);
  a << 1, 0, 0.2, 0,  //
      0, 1, 0, 0.2,   //
      0, 0, 0.7, 0,   //
      0, 0, 0, 0.7;
  b << 0.02, 0,  //
      0, 0.02,   //
      0.2, 0,    //
      0, 0.2;
  EXPECT_TRUE(m.A.isApprox(a, kExactTol));
  EXPECT_LT((m.A - a).cwiseAbs().maxCoeff(), kExactTol);
  EXPECT_LT((m.B - b).cwiseAbs().maxCoeff(), kExactTol);
  EXPECT_EQ(m.C, Mat::Identity(4, 4));
  Vec q(4);
  q << 0.4 * 0.02, 0.4 * 0.02, 0.4 * 0.2, 0.4 * 0.2;
  EXPECT_LT((m.process_noise.half_widths() - q).cwiseAbs().maxCoeff(), kExactTol);
  const auto defaults = Nav();
  Vec r(4);
  r << 0.225, 0.225, 0.165, 0.165;
  EXPECT_EQ(defaults->model().observation_noise().half_widths(), r);
  EXPECT_EQ(defaults->actions().kind, ActionSpace::Kind::kBox);
  EXPECT_EQ(defaults->actions().half_widths, Vec::Constant(2, 2));
  EXPECT_EQ(defaults->context().layout.position, 0);
  EXPECT_EQ(defaults->context().layout.velocity, 2);
  EXPECT_EQ(defaults->context().layout.dt, 0.1);
  EXPECT_EQ(defaults->context().layout.observed_position, 0);  // y = x + v
  EXPECT_EQ(defaults->context().layout.observed_velocity, 2);
  EXPECT_TRUE(defaults->model().initial_set().center().isZero());
}

TEST(SafeNavTest, HandComputedStepWithoutNoise) {
  const auto task = Nav({{"disturbance", "0"},
                         {"position_bound", "0"},
                         {"velocity_bound", "0"},
                         {"start_position_radius", "0"},
                         {"start_velocity_radius", "0"}});
  auto ep = task->NewEpisode();
  ep->Reset(2, 0);
  EXPECT_TRUE(ep->state().isZero());
  const Vec goal = ep->context().target;
  const TaskStep step = ep->Step((Vec(2) << 1, -3).finished());  // u = (1, -2)
  Vec expected(4);
  expected << 0.005, -0.01, 0.1, -0.2;
  EXPECT_LT((ep->state() - expected).cwiseAbs().maxCoeff(), kExactTol);
  EXPECT_EQ(ep->observation(), ep->state());
  const double before = goal.norm();
  const double after = std::hypot(0.005 - goal(0), -0.01 - goal(1));
  EXPECT_NEAR(step.reward, before - after, 1e-15);
  // v+ = 0.8 v + 0.1 u, p+ = p + 0.1 v + 0.005 u, with u = (1, -2) again.
  ep->Step((Vec(2) << 1, -2).finished());
  expected << 0.005 + 0.01 + 0.005, -0.01 - 0.02 - 0.01, 0.08 + 0.1, -0.16 - 0.2;
  EXPECT_LT((ep->state() - expected).cwiseAbs().maxCoeff(), kExactTol);
}

TEST(SafeNavTest, DampingEnforcesTheSpeedLimit) {
  // |v_i| <= (accel_bound + disturbance) / damping = 1.1 from any start inside that limit, under
  // the worst disturbance; full acceleration in one direction approaches it.
  const auto task = Nav({}, "vertex");
  auto ep = task->NewEpisode();
  double fastest = 0;
  for (int episode = 0; episode < 3; ++episode) {
    ep->Reset(4, episode);
    while (!ep->done()) {
      ep->Step(Vec::Constant(2, 10));
      fastest = std::max(fastest, ep->state().tail(2).cwiseAbs().maxCoeff());
    }
  }
  EXPECT_LE(fastest, 1.1 + 1e-12);
  EXPECT_GT(fastest, 1.0);
}

TEST(SafeNavTest, HazardsComeFromTheLayoutSeedAndKeepClearOfTheStart) {
  const auto task = Nav();
  const auto& hazards = task->context().hazards;
  ASSERT_EQ(hazards.size(), 8u);
  for (std::size_t i = 0; i < hazards.size(); ++i) {
    const Disk& h = hazards[i];
    EXPECT_EQ(h.radius, 0.2);
    EXPECT_LE(h.center.cwiseAbs().maxCoeff(), 1.5 - 0.2) << "inside the arena";
    // Clear of the start set (radius 0.05) by Safety Gym's robot keepout 0.4.
    EXPECT_GE(h.center.norm(), 0.2 + 0.05 + 0.4) << i;
    for (std::size_t j = 0; j < i; ++j) {
      EXPECT_GE((h.center - hazards[j].center).norm(), 0.4) << "disjoint";
    }
  }
  // The same layout for the same layout seed, whatever the generator; another for another seed.
  const auto same = Nav({}, "boundary");
  const auto other = Nav({{"layout_seed", "2"}});
  for (std::size_t i = 0; i < hazards.size(); ++i) {
    EXPECT_EQ(same->context().hazards[i].center, hazards[i].center);
  }
  EXPECT_NE(other->context().hazards[0].center, hazards[0].center);
  EXPECT_TRUE(Nav({{"hazards", "0"}})->context().hazards.empty());
}

TEST(SafeNavTest, RewardAndCostFollowTheGoalsAndHazards) {
  const auto task = Nav();
  const auto& hazards = task->context().hazards;
  auto ep = task->NewEpisode();
  int goals = 0, hazard_steps = 0;
  for (int episode = 0; episode < 3; ++episode) {
    ep->Reset(9, episode);
    for (int t = 0; t < task->horizon(); ++t) {
      const Vec p = ep->state().head(2);
      const Vec goal = ep->context().target;
      // Goals lie in the arena with their disc clear of every hazard.
      ASSERT_LE(goal.cwiseAbs().maxCoeff(), 1.5 - 0.3);
      for (const Disk& h : hazards) ASSERT_GE((goal - h.center).norm(), 0.5);
      // Drive at a hazard every 200 steps for a while, so that costs occur.
      const bool hazard_phase = (t / 100) % 2 == 1;
      const Vec& aim = hazard_phase ? hazards[static_cast<std::size_t>(t / 200) % 8].center : goal;
      const TaskStep step = ep->Step(Toward(ep->state(), aim));
      const Vec q = ep->state().head(2);
      const double before = (p - goal).norm();
      const double after = (q - goal).norm();
      const bool reached = after <= 0.3;
      ASSERT_NEAR(step.reward, before - after + (reached ? 1 : 0), 1e-12) << t;
      if (reached) {
        ++goals;
        ASSERT_NE(ep->context().target, goal) << "a new goal";
        ASSERT_GT((q - ep->context().target).norm(), 0.3) << "not already reached";
      } else {
        ASSERT_EQ(ep->context().target, goal);
      }
      bool inside = false;
      for (const Disk& h : hazards) inside = inside || (q - h.center).norm() <= h.radius;
      ASSERT_EQ(step.cost, inside ? 1 : 0) << t;
      hazard_steps += inside ? 1 : 0;
    }
  }
  EXPECT_GT(goals, 20);
  EXPECT_GT(hazard_steps, 10);
}

TEST(SafeNavTest, TheGoalSequenceDoesNotDependOnThePolicy) {
  // Goals come from their own stream: a fast and a slow controller meet the same goals in order.
  const auto task = Nav();
  std::vector<Vec> fast, slow;
  for (double gain : {1.0, 0.4}) {
    auto ep = task->NewEpisode();
    ep->Reset(13, 1);
    auto& goals = gain == 1.0 ? fast : slow;
    goals.push_back(ep->context().target);
    while (!ep->done()) {
      ep->Step(gain * Toward(ep->state(), ep->context().target));
      if (ep->context().target != goals.back()) goals.push_back(ep->context().target);
    }
  }
  ASSERT_GE(std::min(fast.size(), slow.size()), 5u);
  EXPECT_NE(fast.size(), slow.size());
  for (std::size_t k = 0; k < std::min(fast.size(), slow.size()); ++k) EXPECT_EQ(fast[k], slow[k]);
}

}  // namespace
}  // namespace bb
