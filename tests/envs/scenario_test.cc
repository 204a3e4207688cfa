#include "bb/envs/scenario.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#include <cmath>
#include <numbers>
#include <string>

#include "bb/core/error.h"
#include "bb/core/linalg.h"

namespace bb {
namespace {

// Matrices built from a handful of flops on parameters agree with a hand-written value to a few
// ulps; 1e-12 leaves room without hiding a wrong entry.
constexpr double kExactTol = 1e-12;

std::string ErrorOf(const std::string& name, const RawParams& raw) {
  try {
    MakeScenario(name, raw, "suite.yaml: scenarios[0]");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(ScenariosTest, ListsTheBuiltinsWithDeclaredParameters) {
  std::vector<std::string> names;
  for (const auto& info : Scenarios()) {
    names.push_back(info.name);
    EXPECT_FALSE(info.description.empty()) << info.name;
    EXPECT_FALSE(info.params.empty()) << info.name;
    for (const auto& spec : info.params) EXPECT_FALSE(spec.help.empty()) << spec.name;
  }
  EXPECT_EQ(names, (std::vector<std::string>{"constant-velocity", "random-stable", "scalar",
                                             "pendulum", "van-der-pol", "sparse-grid"}));
}

TEST(ScenariosTest, EveryScenarioBuildsAValidModelFromItsDefaults) {
  for (const auto& info : Scenarios()) {
    const auto scenario = MakeScenario(info.name, {});
    const LinearModel& model = scenario->model().linear;
    EXPECT_NO_THROW(model.Validate(info.name));
    for (int t = 0; t < 10; ++t) {
      const Vec u = scenario->Input(t);
      EXPECT_EQ(u.size(), model.input_dim()) << info.name;
      EXPECT_TRUE(u.allFinite()) << info.name;
    }
  }
}

TEST(ScenariosTest, UnknownScenarioListsTheValidOnes) {
  const std::string message = ErrorOf("constant-acceleration", {});
  EXPECT_NE(message.find("suite.yaml: scenarios[0]"), std::string::npos) << message;
  EXPECT_NE(message.find("'constant-acceleration'"), std::string::npos) << message;
  EXPECT_NE(message.find("constant-velocity, random-stable, scalar, pendulum, van-der-pol"),
            std::string::npos)
      << message;
}

TEST(ScenariosTest, UnknownParameterListsTheValidOnes) {
  const std::string message = ErrorOf("scalar", {{"b", "1"}});
  EXPECT_NE(message.find("'b'"), std::string::npos) << message;
  EXPECT_NE(message.find("a, q, r"), std::string::npos) << message;
}

TEST(ScenariosTest, BadParameterValuesNameTheParameter) {
  EXPECT_NE(ErrorOf("scalar", {{"q", "-1"}}).find("scalar: q: '-1' is outside"), std::string::npos);
  EXPECT_NE(ErrorOf("scalar", {{"q", "abc"}}).find("scalar: q: 'abc'"), std::string::npos);
  EXPECT_NE(ErrorOf("random-stable", {{"state_dim", "0"}})
                .find("random-stable: state_dim: '0' is outside [1, 256]"),
            std::string::npos);
  EXPECT_NE(ErrorOf("random-stable", {{"noise_shape", "ball"}}).find("box, ellipsoid"),
            std::string::npos);
  EXPECT_NE(
      ErrorOf("constant-velocity", {{"dt", "0"}}).find("constant-velocity: dt: '0' is outside"),
      std::string::npos);
}

TEST(ConstantVelocityTest, ModelMatchesTheKinematics) {
  const double dt = 0.2;
  const double accel = 0.3;
  const auto scenario = MakeScenario("constant-velocity", {{"dt", "0.2"},
                                                           {"accel_bound", "0.3"},
                                                           {"obs_half_width", "0.05"},
                                                           {"initial_position_radius", "2"},
                                                           {"initial_velocity_radius", "0.5"},
                                                           {"input_amplitude", "1.5"},
                                                           {"input_period", "40"}});
  const LinearModel& model = scenario->model().linear;
  Mat a(4, 4);
  a << 1, 0, dt, 0, 0, 1, 0, dt, 0, 0, 1, 0, 0, 0, 0, 1;
  Mat b(4, 2);
  b << dt * dt / 2, 0, 0, dt * dt / 2, dt, 0, 0, dt;
  Mat c(2, 4);
  c << 1, 0, 0, 0, 0, 1, 0, 0;
  EXPECT_TRUE(model.A.isApprox(a, kExactTol));
  EXPECT_TRUE(model.B.isApprox(b, kExactTol));
  EXPECT_TRUE(model.C.isApprox(c, kExactTol));
  ASSERT_TRUE(model.process_noise.is_box());
  Vec q(4);
  q << accel * dt * dt / 2, accel * dt * dt / 2, accel * dt, accel * dt;
  EXPECT_TRUE(model.process_noise.half_widths().isApprox(q, kExactTol));
  ASSERT_TRUE(model.observation_noise.is_box());
  EXPECT_TRUE(model.observation_noise.half_widths().isApprox(Vec::Constant(2, 0.05), kExactTol));
  Vec p0(4);
  p0 << 4, 4, 0.25, 0.25;
  EXPECT_TRUE(model.initial_set.shape().isApprox(Mat(p0.asDiagonal()), kExactTol));
  EXPECT_TRUE(model.initial_set.center().isZero());
  for (int t : {0, 7, 10, 33}) {
    const double angle = 2 * std::numbers::pi * t / 40;
    const Vec u = scenario->Input(t);
    EXPECT_NEAR(u(0), 1.5 * std::cos(angle), kExactTol) << t;
    EXPECT_NEAR(u(1), 1.5 * std::sin(angle), kExactTol) << t;
  }
}

TEST(ConstantVelocityTest, ZeroAmplitudeMeansZeroInput) {
  const auto scenario = MakeScenario("constant-velocity", {{"input_amplitude", "0"}});
  for (int t = 0; t < 20; ++t) EXPECT_TRUE(scenario->Input(t).isZero()) << t;
}

double SpectralRadius(const Mat& a) {
  Eigen::EigenSolver<Mat> eig(a, false);
  return eig.eigenvalues().cwiseAbs().maxCoeff();
}

TEST(RandomStableTest, SpectralRadiusDimensionsAndRankAreAsRequested) {
  // Spectral radius of a rescaled matrix: the eigensolver is backward stable, so the computed
  // radius matches the requested one to ~n eps |A|; 1e-9 relative is ample for n <= 32.
  constexpr double kRadiusTol = 1e-9;
  for (int n : {1, 2, 5, 12, 32}) {
    for (int p : {1, 3, 40}) {
      for (const char* rho : {"0.5", "0.95", "1.2"}) {
        const auto scenario = MakeScenario("random-stable", {{"state_dim", std::to_string(n)},
                                                             {"obs_dim", std::to_string(p)},
                                                             {"input_dim", "3"},
                                                             {"spectral_radius", rho},
                                                             {"seed", std::to_string(n * 7 + p)}});
        const LinearModel& model = scenario->model().linear;
        ASSERT_EQ(model.state_dim(), n);
        ASSERT_EQ(model.input_dim(), 3);
        ASSERT_EQ(model.obs_dim(), p);
        EXPECT_NEAR(SpectralRadius(model.A), std::stod(rho), kRadiusTol * std::stod(rho));
        Eigen::ColPivHouseholderQR<Mat> qr(model.C);
        EXPECT_EQ(qr.rank(), std::min(n, p)) << "n=" << n << " p=" << p;
        EXPECT_TRUE(model.process_noise.is_box());
        EXPECT_TRUE((model.process_noise.half_widths().array() >= 0.05).all());
        EXPECT_TRUE((model.process_noise.half_widths().array() <= 0.1).all());
      }
    }
  }
}

TEST(RandomStableTest, DeterministicInTheSeed) {
  const RawParams base{{"state_dim", "6"}, {"obs_dim", "3"}, {"noise_shape", "ellipsoid"}};
  RawParams seed7 = base;
  seed7["seed"] = "7";
  RawParams seed8 = base;
  seed8["seed"] = "8";
  const auto a = MakeScenario("random-stable", seed7);
  const auto b = MakeScenario("random-stable", seed7);
  const auto c = MakeScenario("random-stable", seed8);
  EXPECT_TRUE(a->model().linear.A == b->model().linear.A);
  EXPECT_TRUE(a->model().linear.B == b->model().linear.B);
  EXPECT_TRUE(a->model().linear.C == b->model().linear.C);
  EXPECT_TRUE(a->model().linear.process_noise.ellipsoid_shape() ==
              b->model().linear.process_noise.ellipsoid_shape());
  EXPECT_FALSE(a->model().linear.A == c->model().linear.A);
  EXPECT_FALSE(a->model().linear.C == c->model().linear.C);
}

TEST(RandomStableTest, EllipsoidBoundsAreWellConditionedAndScaled) {
  const auto scenario = MakeScenario(
      "random-stable",
      {{"state_dim", "8"}, {"obs_dim", "4"}, {"noise_shape", "ellipsoid"}, {"obs_scale", "2"}});
  const LinearModel& model = scenario->model().linear;
  ASSERT_FALSE(model.process_noise.is_box());
  ASSERT_FALSE(model.observation_noise.is_box());
  // Eigenvalues of Q in [scale^2 / 4, scale^2], up to eigensolver round-off.
  constexpr double kEigTol = 1e-12;
  Eigen::SelfAdjointEigenSolver<Mat> q(model.process_noise.ellipsoid_shape());
  EXPECT_GE(q.eigenvalues().minCoeff(), 0.01 / 4 - kEigTol);
  EXPECT_LE(q.eigenvalues().maxCoeff(), 0.01 + kEigTol);
  Eigen::SelfAdjointEigenSolver<Mat> r(model.observation_noise.ellipsoid_shape());
  EXPECT_GE(r.eigenvalues().minCoeff(), 4.0 / 4 - kEigTol);
  EXPECT_LE(r.eigenvalues().maxCoeff(), 4.0 + kEigTol);
}

TEST(RandomStableTest, InputsAreSinusoidsWithSpreadPhases) {
  const auto scenario = MakeScenario(
      "random-stable", {{"input_dim", "2"}, {"input_amplitude", "3"}, {"input_period", "10"}});
  for (int t : {0, 1, 4}) {
    const Vec u = scenario->Input(t);
    EXPECT_NEAR(u(0), 3 * std::sin(2 * std::numbers::pi * t / 10), kExactTol);
    EXPECT_NEAR(u(1), 3 * std::sin(2 * std::numbers::pi * t / 10 + std::numbers::pi), kExactTol);
  }
  const auto no_input = MakeScenario("random-stable", {{"input_dim", "0"}});
  EXPECT_EQ(no_input->model().input_dim(), 0);
  EXPECT_EQ(no_input->Input(3).size(), 0);
}

TEST(ScalarTest, ModelIsTheOneDimensionalSystem) {
  const auto scenario = MakeScenario("scalar", {{"a", "-0.5"},
                                                {"q", "0.2"},
                                                {"r", "0.3"},
                                                {"initial_center", "4"},
                                                {"initial_half_width", "2"}});
  const LinearModel& model = scenario->model().linear;
  EXPECT_EQ(model.A(0, 0), -0.5);
  EXPECT_EQ(model.B(0, 0), 1.0);
  EXPECT_EQ(model.C(0, 0), 1.0);
  EXPECT_EQ(model.process_noise.half_widths()(0), 0.2);
  EXPECT_EQ(model.observation_noise.half_widths()(0), 0.3);
  EXPECT_EQ(model.initial_set.center()(0), 4.0);
  EXPECT_NEAR(model.initial_set.shape()(0, 0), 4.0, kExactTol);
  for (int t = 0; t < 5; ++t) EXPECT_TRUE(scenario->Input(t).isZero());
}

TEST(ScalarTest, EllipsoidShapeDeclaresTheSameSets) {
  const auto scenario = MakeScenario("scalar", {{"q", "0.2"}, {"noise_shape", "ellipsoid"}});
  const LinearModel& model = scenario->model().linear;
  ASSERT_FALSE(model.process_noise.is_box());
  EXPECT_NEAR(model.process_noise.ellipsoid_shape()(0, 0), 0.04, kExactTol);
  EXPECT_NEAR(model.process_noise.half_widths()(0), 0.2, kExactTol);
}

}  // namespace
}  // namespace bb
