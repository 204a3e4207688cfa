// mountain-hike: the height map against reference values, the dynamics and reward of hand-computed
// steps, the start modes and the default target.
#include "bb/envs/task_mountain_hike.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "bb/envs/noise.h"
#include "bb/envs/task.h"

namespace bb {
namespace {

std::unique_ptr<Task> Hike(const RawParams& raw = {}, const std::string& noise = "uniform") {
  return MakeTask("mountain-hike", raw, MakeNoiseGenerator(noise, {}));
}

TEST(MountainHikeTest, HeightMatchesTheReferenceValues) {
  // Computed independently (Python, double precision) from the formula of the task page.
  EXPECT_NEAR(MountainHikeHeight(-0.85, -0.85), -4.913869550, 1e-9);
  EXPECT_NEAR(MountainHikeHeight(0.5, 0.5), -0.279337468, 1e-9);
  EXPECT_NEAR(MountainHikeHeight(0, 0.2), -0.592063396, 1e-9);
  EXPECT_NEAR(MountainHikeHeight(0, 0), -0.669759506, 1e-9);
  EXPECT_NEAR(MountainHikeHeight(1, 1), -3.999966227, 1e-9);
}

TEST(MountainHikeTest, ModelIsTheIdentityWalkWithTheDeclaredBounds) {
  const auto task = Hike({{"transition_bound", "0.7"}, {"observation_bound", "0.4"}});
  const LinearModel& m = task->model().linear;
  EXPECT_TRUE(task->model().is_linear());
  EXPECT_EQ(m.A, Mat::Identity(2, 2));
  EXPECT_EQ(m.B, Mat::Identity(2, 2));
  EXPECT_EQ(m.C, Mat::Identity(2, 2));
  EXPECT_TRUE(m.process_noise.is_box());
  EXPECT_EQ(m.process_noise.half_widths(), Vec::Constant(2, 0.7));
  EXPECT_EQ(m.observation_noise.half_widths(), Vec::Constant(2, 0.4));
  EXPECT_EQ(task->actions().kind, ActionSpace::Kind::kNormBall);
  EXPECT_EQ(task->actions().radius, 0.5);
  EXPECT_EQ(task->context().layout.velocity, -1);
  EXPECT_EQ(task->context().layout.observed_position, 0);  // y = p + v
  EXPECT_EQ(task->context().layout.observed_velocity, -1);
  EXPECT_TRUE(task->context().hazards.empty());
  EXPECT_EQ(task->context().arena_low, Vec::Constant(2, -10));
  EXPECT_EQ(task->context().arena_high, Vec::Constant(2, 10));
}

TEST(MountainHikeTest, HandComputedStepsWithoutNoise) {
  const auto task =
      Hike({{"transition_bound", "0"}, {"observation_bound", "0"}, {"start_radius", "0"}});
  auto ep = task->NewEpisode();
  ep->Reset(1, 0);
  EXPECT_EQ(ep->state(), (Vec(2) << -8.5, -8.5).finished());
  EXPECT_EQ(ep->observation(), ep->state());
  // |a| = 0.5: not clipped. p1 = (-8.2, -8.1), reward R(-0.82, -0.81) - 0.01 * 0.5.
  TaskStep step = ep->Step((Vec(2) << 0.3, 0.4).finished());
  EXPECT_NEAR(ep->state()(0), -8.2, 1e-14);
  EXPECT_NEAR(ep->state()(1), -8.1, 1e-14);
  EXPECT_NEAR(step.reward, -4.869925549767, 1e-9);  // Python reference
  EXPECT_EQ(step.cost, 0);
  // |a| = 5 clipped to 0.5 along (0.6, 0.8): p2 = (-7.9, -7.7); the action cost uses |a| = 5.
  step = ep->Step((Vec(2) << 3, 4).finished());
  EXPECT_NEAR(ep->state()(0), -7.9, 1e-14);
  EXPECT_NEAR(ep->state()(1), -7.7, 1e-14);
  EXPECT_NEAR(step.reward, -4.802295971856, 1e-9);
}

TEST(MountainHikeTest, OutsideTheMapTheRewardIsMinusSixAndThePositionIsNotClipped) {
  const auto task =
      Hike({{"transition_bound", "0"}, {"observation_bound", "0"}, {"start_radius", "0"}});
  auto ep = task->NewEpisode();
  ep->Reset(1, 0);
  const Vec away = (Vec(2) << -0.3, -0.4).finished();
  // From (-8.5, -8.5) by (-0.3, -0.4) per step: y leaves after 4 steps (-10.1), x after 6 (-10.3).
  for (int t = 1; t <= 8; ++t) {
    const TaskStep step = ep->Step(away);
    const bool outside = std::abs(ep->state()(0)) > 10 || std::abs(ep->state()(1)) > 10;
    EXPECT_EQ(outside, t >= 4) << t;
    if (outside) {
      EXPECT_DOUBLE_EQ(step.reward, -6 - 0.005) << t;
    } else {
      EXPECT_DOUBLE_EQ(step.reward,
                       MountainHikeHeight(ep->state()(0) / 10, ep->state()(1) / 10) - 0.005)
          << t;
    }
  }
  EXPECT_NEAR(ep->state()(1), -8.5 - 8 * 0.4, 1e-12);  // not clipped to the map
}

TEST(MountainHikeTest, NoisyStepsMoveByTheClippedActionPlusBoundedNoise) {
  const auto task = Hike({}, "vertex");
  auto ep = task->NewEpisode();
  ep->Reset(3, 2);
  const Vec a = (Vec(2) << 0.6, 0.8).finished();  // clipped to (0.3, 0.4)
  for (int t = 0; t < task->horizon(); ++t) {
    const Vec before = ep->state();
    const TaskStep step = ep->Step(a);
    const Vec w = ep->state() - before - ep->applied_input();
    // Vertex noise: every component at +-1 (up to the round-off of the recovery).
    EXPECT_NEAR(std::abs(w(0)), 1, 1e-12);
    EXPECT_NEAR(std::abs(w(1)), 1, 1e-12);
    const Vec& p = ep->state();
    const double height =
        (p.cwiseAbs().maxCoeff() > 10) ? -6 : MountainHikeHeight(p(0) / 10, p(1) / 10);
    EXPECT_DOUBLE_EQ(step.reward, height - 0.01);
  }
}

TEST(MountainHikeTest, MultiStartUsesTheThreeCornersEvenly) {
  const auto task = Hike({{"start_mode", "multi"}, {"start_radius", "0.5"}});
  const double corners[3][2] = {{-8.5, -8.5}, {8.5, -8.5}, {8.5, 8.5}};
  int counts[3] = {0, 0, 0};
  auto ep = task->NewEpisode();
  for (int episode = 0; episode < 600; ++episode) {
    ep->Reset(5, episode);
    int hits = 0;
    for (int k = 0; k < 3; ++k) {
      if (std::hypot(ep->state()(0) - corners[k][0], ep->state()(1) - corners[k][1]) <= 0.5) {
        ++counts[k];
        ++hits;
      }
    }
    ASSERT_EQ(hits, 1) << episode;
  }
  // Binomial(600, 1/3): sd 11.5; 5 sd around 200.
  for (int count : counts) EXPECT_NEAR(count, 200, 58);
  const Ellipsoid& initial = task->model().initial_set();
  EXPECT_TRUE(initial.center().isZero());
  EXPECT_NEAR(initial.shape()(0, 0), std::pow(8.5 * std::numbers::sqrt2 + 0.5, 2), 1e-9);
}

TEST(MountainHikeTest, SingleStartIsABallAroundTheFirstCorner) {
  const auto task = Hike({{"start_radius", "0.8"}}, "boundary");
  auto ep = task->NewEpisode();
  for (int episode = 0; episode < 50; ++episode) {
    ep->Reset(6, episode);
    // Boundary noise puts x_0 on the boundary of the start ball.
    EXPECT_NEAR(std::hypot(ep->state()(0) + 8.5, ep->state()(1) + 8.5), 0.8, 1e-12);
  }
}

TEST(MountainHikeTest, TheTargetIsTheSummitOfTheMap) {
  const Vec summit = MountainHikeSummit();
  const double top = MountainHikeHeight(summit(0), summit(1));
  // No point of a 0.002 grid over the map is higher, and the top is a local maximum.
  for (int i = 0; i <= 1000; ++i) {
    for (int j = 0; j <= 1000; ++j) {
      ASSERT_LE(MountainHikeHeight(-1 + 0.002 * i, -1 + 0.002 * j), top + 1e-12);
    }
  }
  for (double dx : {-1e-6, 1e-6}) {
    EXPECT_LE(MountainHikeHeight(summit(0) + dx, summit(1)), top);
    EXPECT_LE(MountainHikeHeight(summit(0), summit(1) + dx), top);
  }
  EXPECT_NEAR(summit(0), 0.81, 0.01);
  EXPECT_NEAR(summit(1), 0.506, 0.01);
  const auto task = Hike();
  EXPECT_TRUE(task->context().target.isApprox(10 * summit, 1e-15));
  auto ep = task->NewEpisode();
  ep->Reset(1, 0);
  EXPECT_EQ(ep->context().target, task->context().target);
}

}  // namespace
}  // namespace bb
