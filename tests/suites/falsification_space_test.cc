// The decision space of falsification: every point of the cube decodes to an admissible trajectory
// (x_0 in the initial set, every noise inside its bound), the extreme points reach the boundaries,
// and trajectories of the noise generators encode back to themselves.
#include "bb/suites/falsification_space.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "bb/core/random.h"
#include "bb/envs/noise.h"
#include "bb/envs/simulate.h"

namespace bb {
namespace {

// Points just outside a set by round-off count as inside (ellipsoid.h's containment slack).
constexpr double kTol = kContainmentTol;

TEST(CubeToBall, MapsFacesToTheSphereAndBack) {
  Rng rng = MakeRng(1, {});
  for (int k = 1; k <= 6; ++k) {
    for (int trial = 0; trial < 200; ++trial) {
      Vec z(k);
      for (int i = 0; i < k; ++i) z(i) = Uniform(rng, -1, 1);
      const Vec s = CubeToBall(z);
      EXPECT_NEAR(s.norm(), z.cwiseAbs().maxCoeff(), 1e-15);  // the gauge is kept
      EXPECT_LT((BallToCube(s) - z).lpNorm<Eigen::Infinity>(), 1e-14);
      // A face point goes onto the sphere.
      z(trial % k) = trial % 2 == 0 ? 1.0 : -1.0;
      EXPECT_NEAR(CubeToBall(z).norm(), 1.0, 1e-15);
    }
  }
  EXPECT_EQ(CubeToBall(Vec::Zero(3)), Vec::Zero(3));
  EXPECT_EQ(BallToCube(Vec::Zero(3)), Vec::Zero(3));
  // Outside the ball: onto a face, never outside the cube.
  EXPECT_NEAR(BallToCube(Vec::Constant(2, 5.0)).lpNorm<Eigen::Infinity>(), 1.0, 1e-15);
}

struct Case {
  std::string scenario;
  RawParams params;
};

std::vector<Case> Cases() {
  return {
      {"constant-velocity", {}},
      {"scalar", {}},
      {"scalar", {{"noise_shape", "ellipsoid"}}},
      {"random-stable", {}},
      {"random-stable", {{"noise_shape", "ellipsoid"}, {"state_dim", "3"}, {"obs_dim", "2"}}},
      // A flat initial set and a zero process-noise component: degenerate but admissible.
      {"constant-velocity", {{"initial_velocity_radius", "0"}, {"accel_bound", "0"}}},
  };
}

std::string Name(const Case& c) {
  std::string name = c.scenario;
  for (const auto& [k, v] : c.params) name += " " + k + "=" + v;
  return name;
}

// Every piece of z's trajectory inside its set; returns the largest gauge seen.
double CheckAdmissible(const FalsificationSpace& space, const VecRef& z, const std::string& what) {
  const SystemModel& model = space.scenario().model();
  const Trajectory trajectory = space.Decode(z);
  const double d0 = model.initial_set().NormalizedDistance(trajectory.states.col(0));
  EXPECT_LE(d0, 1 + kTol) << what;
  double largest = d0;
  Vec fx(model.state_dim());
  Vec hx(model.obs_dim());
  for (int t = 0; t < space.horizon(); ++t) {
    const Vec v = space.ObservationNoise(z, t);
    EXPECT_LE(model.observation_noise().Gauge(v), 1 + kTol) << what << " v_" << t;
    model.Observe(trajectory.states.col(t), hx);
    EXPECT_LT((trajectory.observations.col(t) - hx - v).lpNorm<Eigen::Infinity>(), 1e-12);
    largest = std::max(largest, model.observation_noise().Gauge(v));
    if (t + 1 < space.horizon()) {
      const Vec w = space.ProcessNoise(z, t);
      EXPECT_LE(model.process_noise().Gauge(w), 1 + kTol) << what << " w_" << t;
      model.Propagate(trajectory.states.col(t), trajectory.inputs.col(t), fx);
      EXPECT_LT((trajectory.states.col(t + 1) - fx - w).lpNorm<Eigen::Infinity>(), 1e-12);
      largest = std::max(largest, model.process_noise().Gauge(w));
    }
  }
  return largest;
}

TEST(FalsificationSpace, LayoutOfTheDecisionVector) {
  const auto cv = MakeScenario("constant-velocity", {});
  const FalsificationSpace space(*cv, 5);
  EXPECT_EQ(space.initial_dim(), 4);
  EXPECT_EQ(space.process_dim(), 4);  // a box: its coordinates
  EXPECT_EQ(space.observation_dim(), 2);
  EXPECT_EQ(space.dim(), 4 + 4 * 4 + 5 * 2);
  const auto rs = MakeScenario("random-stable", {{"noise_shape", "ellipsoid"}, {"obs_dim", "3"}});
  const FalsificationSpace ellipsoidal(*rs, 3);
  EXPECT_EQ(ellipsoidal.process_dim(), 4);  // the rank of Q
  EXPECT_EQ(ellipsoidal.observation_dim(), 3);
  const auto flat = MakeScenario("constant-velocity", {{"initial_velocity_radius", "0"}});
  EXPECT_EQ(FalsificationSpace(*flat, 2).initial_dim(), 2);  // the rank of P_0
  EXPECT_THROW(FalsificationSpace(*cv, 0), std::invalid_argument);
  EXPECT_THROW(space.Decode(Vec::Zero(3)), std::invalid_argument);
  EXPECT_THROW(space.ProcessNoise(Vec::Zero(space.dim()), 4), std::invalid_argument);
  EXPECT_THROW(space.ObservationNoise(Vec::Zero(space.dim()), 5), std::invalid_argument);
}

TEST(FalsificationSpace, RandomPointsGiveAdmissibleTrajectories) {
  for (const Case& c : Cases()) {
    const auto scenario = MakeScenario(c.scenario, c.params);
    const FalsificationSpace space(*scenario, 6);
    Rng rng = MakeRng(2, {StableHash(Name(c))});
    for (int trial = 0; trial < 50; ++trial) {
      Vec z(space.dim());
      for (Eigen::Index i = 0; i < z.size(); ++i) z(i) = Uniform(rng, -1, 1);
      CheckAdmissible(space, z, Name(c));
    }
  }
}

TEST(FalsificationSpace, ExtremePointsReachTheBoundaries) {
  for (const Case& c : Cases()) {
    const auto scenario = MakeScenario(c.scenario, c.params);
    const FalsificationSpace space(*scenario, 4);
    Rng rng = MakeRng(3, {StableHash(Name(c))});
    // Vertices with random signs, all +1, all -1: every set is touched (gauge 1), nothing is left.
    std::vector<Vec> vertices = {Vec::Ones(space.dim()), -Vec::Ones(space.dim())};
    for (int trial = 0; trial < 30; ++trial) {
      Vec z(space.dim());
      for (Eigen::Index i = 0; i < z.size(); ++i) z(i) = Uniform(rng, 0, 1) < 0.5 ? -1.0 : 1.0;
      vertices.push_back(z);
    }
    for (const Vec& z : vertices) {
      EXPECT_NEAR(CheckAdmissible(space, z, Name(c)), 1.0, 1e-12) << Name(c);
      const SystemModel& model = scenario->model();
      const Trajectory trajectory = space.Decode(z);
      if (space.initial_dim() > 0) {
        EXPECT_NEAR(model.initial_set().NormalizedDistance(trajectory.states.col(0)), 1.0, 1e-9);
      }
      for (int t = 0; t < space.horizon(); ++t) {
        EXPECT_NEAR(model.observation_noise().Gauge(space.ObservationNoise(z, t)), 1.0, 1e-12);
      }
    }
    // Entries outside the cube are clamped, so any vector decodes admissibly.
    CheckAdmissible(space, Vec::Constant(space.dim(), 7.0), Name(c));
    // The centre: x_0 = c_0, zero noise.
    const Trajectory centre = space.Decode(Vec::Zero(space.dim()));
    EXPECT_EQ(centre.states.col(0), scenario->model().initial_set().center());
  }
}

TEST(FalsificationSpace, EncodeInvertsDecode) {
  for (const Case& c : Cases()) {
    const auto scenario = MakeScenario(c.scenario, c.params);
    const FalsificationSpace space(*scenario, 5);
    Rng rng = MakeRng(4, {StableHash(Name(c))});
    for (int trial = 0; trial < 20; ++trial) {
      Vec z(space.dim());
      for (Eigen::Index i = 0; i < z.size(); ++i) z(i) = Uniform(rng, -1, 1);
      // Coordinates of a zero half-width carry nothing and encode to 0.
      const Vec back = space.Encode(space.Decode(z));
      const Trajectory again = space.Decode(back);
      EXPECT_LT((again.states - space.Decode(z).states).lpNorm<Eigen::Infinity>(), 1e-12)
          << Name(c);
      EXPECT_LT((again.observations - space.Decode(z).observations).lpNorm<Eigen::Infinity>(),
                1e-12);
    }
  }
}

TEST(FalsificationSpace, GeneratorTrajectoriesEncodeToThemselves) {
  for (const Case& c : Cases()) {
    const auto scenario = MakeScenario(c.scenario, c.params);
    const FalsificationSpace space(*scenario, 8);
    for (const char* name : {"boundary", "vertex", "uniform"}) {
      const auto generator = MakeNoiseGenerator(name, {});
      Rng rng = MakeRng(5, {StableHash(name)});
      const Trajectory simulated = Simulate(*scenario, *generator, {.steps = 8}, rng);
      const Vec z = space.Encode(simulated);
      EXPECT_LE(z.cwiseAbs().maxCoeff(), 1.0);
      const Trajectory decoded = space.Decode(z);
      EXPECT_LT((decoded.states - simulated.states).lpNorm<Eigen::Infinity>(), 1e-12)
          << Name(c) << " " << name;
      EXPECT_LT((decoded.observations - simulated.observations).lpNorm<Eigen::Infinity>(), 1e-12);
      EXPECT_EQ(decoded.inputs, simulated.inputs);
    }
  }
}

TEST(FalsificationSpace, EncodeRejectsOtherTrajectories) {
  const auto scenario = MakeScenario("scalar", {});
  const FalsificationSpace space(*scenario, 4);
  const Trajectory good = space.Decode(Vec::Zero(space.dim()));
  EXPECT_THROW(FalsificationSpace(*scenario, 3).Encode(good), std::invalid_argument);
  Trajectory missing = good;
  missing.observed[1] = 0;
  EXPECT_THROW(space.Encode(missing), std::invalid_argument);
  Trajectory no_truth = good;
  no_truth.states.resize(0, 0);
  EXPECT_THROW(space.Encode(no_truth), std::invalid_argument);
}

}  // namespace
}  // namespace bb
