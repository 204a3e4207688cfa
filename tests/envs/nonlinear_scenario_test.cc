// The nonlinear scenarios (pendulum, van-der-pol): their models, parameters and bounds, Simulate
// following f and h (checked against the equations written out here), and every noise generator
// staying inside the bounds on them.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "bb/core/error.h"
#include "bb/core/random.h"
#include "bb/envs/noise.h"
#include "bb/envs/scenario.h"
#include "bb/envs/simulate.h"

namespace bb {
namespace {

// One Euler step is a handful of flops and one sine: equal to the hand-written formula to a few
// ulps; 1e-12 leaves room without hiding a wrong term (the terms are >= 1e-4 here).
constexpr double kExactTol = 1e-12;

TEST(PendulumScenario, ModelShapesFollowTheMeasurement) {
  const auto angle = MakeScenario("pendulum", {});
  EXPECT_FALSE(angle->model().has_linear_dynamics());
  EXPECT_TRUE(angle->model().has_linear_observation());
  EXPECT_EQ(angle->model().state_dim(), 2);
  EXPECT_EQ(angle->model().input_dim(), 1);
  EXPECT_EQ(angle->model().obs_dim(), 1);
  EXPECT_EQ(angle->model().linear.C, (Mat(1, 2) << 1, 0).finished());

  const auto horizontal = MakeScenario("pendulum", {{"measurement", "horizontal"}});
  EXPECT_FALSE(horizontal->model().has_linear_observation());
  EXPECT_EQ(horizontal->model().obs_dim(), 1);
  const auto position = MakeScenario("pendulum", {{"measurement", "position"}});
  EXPECT_EQ(position->model().obs_dim(), 2);
  for (const auto* s : {angle.get(), horizontal.get(), position.get()}) {
    EXPECT_NO_THROW(s->model().Validate("pendulum"));
  }
}

TEST(PendulumScenario, BoundsAndInitialSetFromTheParameters) {
  const double dt = 0.04, tau = 2.0, r = 0.03;
  const auto box = MakeScenario("pendulum", {{"dt", "0.04"},
                                             {"torque_bound", "2"},
                                             {"obs_bound", "0.03"},
                                             {"initial_angle", "0.7"},
                                             {"initial_angle_radius", "0.1"},
                                             {"initial_rate_radius", "0.4"}});
  const NoiseBound& w = box->model().process_noise();
  ASSERT_TRUE(w.is_box());
  EXPECT_NEAR(w.half_widths()(0), tau * dt * dt / 2, kExactTol);
  EXPECT_NEAR(w.half_widths()(1), tau * dt, kExactTol);
  EXPECT_NEAR(box->model().observation_noise().half_widths()(0), r, kExactTol);
  EXPECT_NEAR(box->model().initial_set().center()(0), 0.7, kExactTol);
  EXPECT_NEAR(box->model().initial_set().shape()(0, 0), 0.01, kExactTol);
  EXPECT_NEAR(box->model().initial_set().shape()(1, 1), 0.16, kExactTol);
  // The linear part holds the Jacobian at the initial centre, u = 0.
  EXPECT_NEAR(box->model().linear.A(1, 0), -dt * 9.81 * std::cos(0.7), kExactTol);
  EXPECT_NEAR(box->model().linear.B(1, 0), dt, kExactTol);

  // The ellipsoid option is the ellipse inscribed in the same box.
  const auto ellipsoid = MakeScenario(
      "pendulum", {{"dt", "0.04"}, {"torque_bound", "2"}, {"noise_shape", "ellipsoid"}});
  const Mat& q = ellipsoid->model().process_noise().ellipsoid_shape();
  EXPECT_NEAR(q(0, 0), std::pow(tau * dt * dt / 2, 2), kExactTol);
  EXPECT_NEAR(q(1, 1), std::pow(tau * dt, 2), kExactTol);
  EXPECT_EQ(q(0, 1), 0);
}

TEST(PendulumScenario, BadParametersAreInputErrors) {
  try {
    MakeScenario("pendulum", {{"measurement", "velocity"}}, "suite.yaml: scenarios[2]");
    FAIL() << "no error";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("measurement"), std::string::npos) << message;
    EXPECT_NE(message.find("suite.yaml: scenarios[2]"), std::string::npos) << message;
  }
  EXPECT_THROW(MakeScenario("pendulum", {{"dt", "0"}}), InputError);
  EXPECT_THROW(MakeScenario("van-der-pol", {{"mu", "-1"}}), InputError);
  EXPECT_THROW(MakeScenario("van-der-pol", {{"noise_shape", "ball"}}), InputError);
}

// With zero noise (bias at fraction 0) every step is exactly the written-out equations.
TEST(PendulumScenario, SimulateFollowsTheEquations) {
  const double dt = 0.05, gl = 6.0, b = 0.7, l = 1.3;
  for (const char* measurement : {"angle", "horizontal", "position"}) {
    const auto scenario = MakeScenario("pendulum", {{"dt", "0.05"},
                                                    {"gravity_over_length", "6"},
                                                    {"damping", "0.7"},
                                                    {"length", "1.3"},
                                                    {"measurement", measurement},
                                                    {"input_amplitude", "1.5"},
                                                    {"input_period", "10"}});
    const auto noise = MakeNoiseGenerator("bias", {{"fraction", "0"}});
    Rng rng = MakeRng(1, {});
    const Trajectory traj = Simulate(*scenario, *noise, {.steps = 30}, rng);
    const std::string m = measurement;
    for (int t = 0; t < traj.steps(); ++t) {
      const double angle = traj.states(0, t), rate = traj.states(1, t);
      const double u = 1.5 * std::sin(2 * std::numbers::pi * t / 10);
      EXPECT_NEAR(traj.inputs(0, t), u, kExactTol);
      if (m == "angle") {
        EXPECT_NEAR(traj.observations(0, t), angle, kExactTol);
      } else {
        EXPECT_NEAR(traj.observations(0, t), l * std::sin(angle), kExactTol);
        if (m == "position") {
          EXPECT_NEAR(traj.observations(1, t), -l * std::cos(angle), kExactTol);
        }
      }
      if (t + 1 < traj.steps()) {
        EXPECT_NEAR(traj.states(0, t + 1), angle + dt * rate, kExactTol) << m << " t=" << t;
        EXPECT_NEAR(traj.states(1, t + 1), rate + dt * (-gl * std::sin(angle) - b * rate + u),
                    kExactTol)
            << m << " t=" << t;
      }
    }
    // The trajectory actually moves (the check above is not about a resting pendulum).
    EXPECT_GT(std::abs(traj.states(0, 29) - traj.states(0, 0)), 0.05) << m;
  }
}

TEST(VanDerPolScenario, SimulateFollowsTheEquations) {
  const double mu = 1.4, dt = 0.03;
  const auto scenario = MakeScenario(
      "van-der-pol",
      {{"mu", "1.4"}, {"dt", "0.03"}, {"input_amplitude", "0.5"}, {"input_period", "20"}});
  EXPECT_FALSE(scenario->model().has_linear_dynamics());
  EXPECT_TRUE(scenario->model().has_linear_observation());
  const auto noise = MakeNoiseGenerator("bias", {{"fraction", "0"}});
  Rng rng = MakeRng(2, {});
  const Trajectory traj = Simulate(*scenario, *noise, {.steps = 40}, rng);
  for (int t = 0; t + 1 < traj.steps(); ++t) {
    const double x0 = traj.states(0, t), x1 = traj.states(1, t);
    const double u = 0.5 * std::sin(2 * std::numbers::pi * t / 20);
    EXPECT_NEAR(traj.observations(0, t), x0, kExactTol);
    EXPECT_NEAR(traj.states(0, t + 1), x0 + dt * x1, kExactTol) << "t=" << t;
    EXPECT_NEAR(traj.states(1, t + 1), x1 + dt * (mu * (1 - x0 * x0) * x1 - x0 + u), kExactTol)
        << "t=" << t;
  }
}

// Every generator of envs/ on every nonlinear configuration: finite trajectories whose noise
// (recovered as x_{t+1} - f(x_t, u_t) and y_t - h(x_t)) lies inside the declared bounds.
TEST(NonlinearScenarios, EveryNoiseGeneratorStaysInsideTheBounds) {
  std::vector<std::pair<std::string, RawParams>> configs;
  for (const char* shape : {"box", "ellipsoid"}) {
    for (const char* measurement : {"angle", "horizontal", "position"}) {
      configs.push_back({"pendulum", {{"measurement", measurement}, {"noise_shape", shape}}});
    }
    configs.push_back({"van-der-pol", {{"noise_shape", shape}}});
  }
  for (const auto& [name, raw] : configs) {
    const auto scenario = MakeScenario(name, raw);
    const SystemModel& model = scenario->model();
    for (const auto& info : NoiseGenerators()) {
      const auto noise = MakeNoiseGenerator(info.name, {});
      Rng rng = MakeRng(3, {StableHash(info.name)});
      const Trajectory traj = Simulate(*scenario, *noise, {.steps = 50}, rng);
      ASSERT_TRUE(traj.states.allFinite()) << name << " " << info.name;
      ASSERT_TRUE(traj.observations.allFinite()) << name << " " << info.name;
      EXPECT_TRUE(model.initial_set().Contains(traj.states.col(0))) << name << " " << info.name;
      Vec fx(2), hx(model.obs_dim());
      for (int t = 0; t < traj.steps(); ++t) {
        model.Observe(traj.states.col(t), hx);
        EXPECT_LE(model.observation_noise().Gauge(traj.observations.col(t) - hx), 1 + 1e-9)
            << name << " " << info.name << " t=" << t;
        if (t + 1 < traj.steps()) {
          model.Propagate(traj.states.col(t), traj.inputs.col(t), fx);
          EXPECT_LE(model.process_noise().Gauge(traj.states.col(t + 1) - fx), 1 + 1e-9)
              << name << " " << info.name << " t=" << t;
        }
      }
    }
  }
}

}  // namespace
}  // namespace bb
