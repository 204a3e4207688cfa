// kf, ekf and ukf on linear models: the same filter to round-off (relative 1e-9),
// and the consistency (ANEES) of ekf and ukf under truncated-Gaussian noise.
#include <gtest/gtest.h>

#include <algorithm>
#include <boost/math/distributions/chi_squared.hpp>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "bb/core/error.h"
#include "bb/envs/noise.h"
#include "bb/envs/scenario.h"
#include "bb/envs/simulate.h"
#include "bb/estimators/registry.h"
#include "gaussian_test_support.h"
#include "support/alloc_counter.h"

namespace bb {
namespace {

// Agreement tolerance, relative: centre error / max(|c_kf|_max, sqrt(max_i P_kf,ii)) (the
// centre's natural scale is the larger of its magnitude and the belief's size) and shape error /
// |P_kf|_max. The filters do the same O(n^3) algebra in different orders (Joseph vs short-form
// update; A Sigma A^T vs A L (A L)^T with L L^T = (n + lambda) Sigma; Pxy S^-1 vs an explicit
// S^-1 C Sigma); measured worst 1.7e-12 over 60 steps of these stable models (printed by the
// test), so 1e-9 leaves a 500x margin for round-off yet is far below what an algebraic difference
// (a wrong weight, a missing noise term) changes: the size of that term relative to Sigma.
constexpr double kAgreementTol = 1e-9;

struct Candidate {
  std::string name;
  RawParams params;
  bool generic_path;  // the linear model routed through SmoothMap (no linear fast path)
};

TEST(GaussianAgreementTest, KfEkfAndUkfAgreeOnLinearModels) {
  const std::vector<Candidate> candidates = {
      {"ekf", {}, false},
      {"ekf", {{"update", "standard"}}, false},
      {"ekf", {}, true},
      {"ukf", {}, false},
      {"ukf", {{"alpha", "0.001"}}, false},
      {"ukf", {{"alpha", "0.5"}, {"beta", "0"}, {"kappa", "1"}}, false},
      {"ukf", {}, true},
      {"ukf", {{"alpha", "0.5"}, {"kappa", "2"}}, true},
  };
  const auto noise = MakeNoiseGenerator("uniform", {});
  std::vector<double> worst(candidates.size(), 0.0);
  int checked = 0;
  for (int n : {1, 3, 8}) {
    for (int p : {1, 2, 5}) {
      for (int m : {0, 2}) {
        for (const char* shape : {"box", "ellipsoid"}) {
          const auto scenario =
              MakeScenario("random-stable", {{"state_dim", std::to_string(n)},
                                             {"obs_dim", std::to_string(p)},
                                             {"input_dim", std::to_string(m)},
                                             {"noise_shape", shape},
                                             {"seed", std::to_string(n + 10 * p + 100 * m)}});
          const LinearModel& model = scenario->model().linear;
          const SystemModel generic = testing::AsNonlinear(model);
          Rng rng = MakeRng(77, {static_cast<std::uint64_t>(n), static_cast<std::uint64_t>(p),
                                 static_cast<std::uint64_t>(m)});
          const Trajectory traj =
              Simulate(*scenario, *noise, {.steps = 60, .missing_probability = 0.2}, rng);
          auto kf = BuiltinRegistry().Create("kf", model);
          for (std::size_t k = 0; k < candidates.size(); ++k) {
            const Candidate& cand = candidates[k];
            auto est = BuiltinRegistry().Create(cand.name, cand.generic_path ? generic : model,
                                                cand.params);
            kf->Reset(model.initial_set);
            double err = 0;
            for (int t = 0; t < traj.steps(); ++t) {
              if (traj.observed[static_cast<std::size_t>(t)]) {
                ASSERT_EQ(kf->Update(traj.observations.col(t)), StepStatus::kOk);
                ASSERT_EQ(est->Update(traj.observations.col(t)), StepStatus::kOk);
              } else {
                ASSERT_EQ(est->UpdateMissing(), StepStatus::kOk);
                kf->UpdateMissing();
              }
              err = std::max(err, testing::BeliefError(est->belief(), kf->belief()));
              ASSERT_EQ(est->Predict(traj.inputs.col(t)), StepStatus::kOk);
              kf->Predict(traj.inputs.col(t));
              err = std::max(err, testing::BeliefError(est->belief(), kf->belief()));
            }
            EXPECT_LE(err, kAgreementTol)
                << cand.name << " #" << k << " n=" << n << " p=" << p << " m=" << m << " " << shape;
            worst[k] = std::max(worst[k], err);
            ++checked;
          }
        }
      }
    }
  }
  EXPECT_EQ(checked, 36 * static_cast<int>(candidates.size()));
  for (std::size_t k = 0; k < candidates.size(); ++k) {
    std::string params;
    for (const auto& [key, value] : candidates[k].params) params += key + "=" + value + " ";
    std::printf("[ agreement ] %s %s%s: worst relative difference to kf %.2e\n",
                candidates[k].name.c_str(), params.c_str(),
                candidates[k].generic_path ? "(SmoothMap path)" : "(linear path)", worst[k]);
  }
}

TEST(GaussianFiltersTest, RegistryEntries) {
  for (const char* name : {"ekf", "ukf"}) {
    const EstimatorInfo& info = BuiltinRegistry().Info(name);
    EXPECT_EQ(info.guarantee, Guarantee::kConfidence) << name;
    EXPECT_TRUE(info.accepts_nonlinear) << name;
    ASSERT_FALSE(info.params.empty());
    EXPECT_EQ(info.params[0].name, "confidence");
    EXPECT_EQ(info.params[0].default_value, "0.99");
  }
  EXPECT_FALSE(BuiltinRegistry().Info("kf").accepts_nonlinear);
  const EstimatorInfo& ukf = BuiltinRegistry().Info("ukf");
  ASSERT_EQ(ukf.params.size(), 5u);
  EXPECT_EQ(ukf.params[1].name, "alpha");
  EXPECT_EQ(ukf.params[1].default_value, "1");
  EXPECT_EQ(ukf.params[2].name, "beta");
  EXPECT_EQ(ukf.params[2].default_value, "2");
  EXPECT_EQ(ukf.params[3].name, "kappa");
  EXPECT_EQ(ukf.params[3].default_value, "0");
  EXPECT_EQ(ukf.params[4].name, "impl");
  EXPECT_EQ(ukf.params[4].default_value, "auto");
  const EstimatorInfo& ekf = BuiltinRegistry().Info("ekf");
  ASSERT_EQ(ekf.params.size(), 3u);
  EXPECT_EQ(ekf.params[1].name, "update");
  EXPECT_EQ(ekf.params[2].name, "impl");
}

TEST(GaussianFiltersTest, NonlinearModelsAreAcceptedAndParametersChecked) {
  LinearModel linear;
  linear.A = Mat::Identity(2, 2);
  linear.B = Mat::Zero(2, 1);
  linear.C = Mat::Identity(2, 2);
  linear.process_noise = NoiseBound::MakeBox(Vec::Constant(2, 0.01));
  linear.observation_noise = NoiseBound::MakeBox(Vec::Constant(2, 0.1));
  linear.initial_set = Ellipsoid(Vec::Constant(2, 0.3), 0.04 * Mat::Identity(2, 2));
  SystemModel model(linear);
  model.dynamics = std::make_shared<testing::SineDynamics2D>(0.1, 9.81, 0.5);
  model.observation = std::make_shared<testing::CurvedObservation2D>();
  EXPECT_THROW(BuiltinRegistry().Create("kf", model), InputError);
  for (const char* name : {"ekf", "ukf"}) {
    auto est = BuiltinRegistry().Create(name, model, {{"confidence", "0.9"}});
    EXPECT_EQ(est->belief().guarantee, Guarantee::kConfidence);
    EXPECT_DOUBLE_EQ(est->belief().level, 0.9);
    // Initial belief: E(c, chi2_2(0.9) P0 / (n + 2)), chi2_2(p) = -2 log(1 - p).
    EXPECT_TRUE(est->belief().set.center().isApprox(linear.initial_set.center(), 1e-15));
    EXPECT_TRUE(est->belief().set.shape().isApprox(
        -2 * std::log(1 - 0.9) * linear.initial_set.shape() / 4.0, 1e-12))
        << name;
  }
  auto message = [&](const RawParams& raw) -> std::string {
    try {
      BuiltinRegistry().Create("ukf", model, raw);
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  };
  // kappa starts at 0, where n + kappa > 0 for every state dimension (the declared range was
  // [-1000, 1000], most of it refused).
  EXPECT_NE(message({{"kappa", "-2"}}).find("estimator ukf: kappa: '-2' is outside [0, 1000]"),
            std::string::npos);
  EXPECT_NE(message({{"kappa", "-1.5"}}).find("kappa"), std::string::npos);
  EXPECT_EQ(message({{"kappa", "0"}}), "");
  EXPECT_NE(message({{"alpha", "0"}}).find("alpha"), std::string::npos);
  EXPECT_NE(message({{"beta", "-1"}}).find("beta"), std::string::npos);
}

// The contract test checks n = 3 on a linear model with default parameters; this covers large n,
// a nonlinear model, the parameters with a negative centre weight (alpha = 1e-3, whose results
// are checked for definiteness) and a flat initial set (the LDL^T square root).
TEST(GaussianFiltersTest, NoHeapAllocationPerStep) {
  const auto noise = MakeNoiseGenerator("uniform", {});
  const std::vector<std::pair<std::string, RawParams>> filters = {
      {"ekf", {}}, {"ekf", {{"update", "standard"}}}, {"ukf", {}}, {"ukf", {{"alpha", "0.001"}}}};
  auto count = [](Estimator& est, const Ellipsoid& initial, const Trajectory& traj) {
    testing::AllocationScope scope;
    est.Reset(initial);
    for (int t = 0; t < traj.steps(); ++t) {
      if (t % 5 == 3) {
        est.UpdateMissing();
      } else {
        est.Update(traj.observations.col(t));
      }
      est.Predict(traj.inputs.col(t));
    }
    return scope.count();
  };
  for (int n : {1, 4, 16, 64}) {
    const int p = std::max(1, n / 2);
    const auto scenario = MakeScenario(
        "random-stable",
        {{"state_dim", std::to_string(n)}, {"obs_dim", std::to_string(p)}, {"input_dim", "2"}});
    Rng rng = MakeRng(1, {});
    const Trajectory traj = Simulate(*scenario, *noise, {.steps = 50}, rng);
    Mat flat = scenario->model().initial_set().shape();
    flat.col(0).setZero();
    flat.row(0).setZero();
    const Ellipsoid flat_set(scenario->model().initial_set().center(), flat);
    for (const auto& [name, params] : filters) {
      auto est = BuiltinRegistry().Create(name, scenario->model(), params);
      // Counts operator new and malloc (Eigen's allocator), see support/alloc_counter.h.
      EXPECT_EQ(count(*est, scenario->model().initial_set(), traj), 0) << name << " n=" << n;
      EXPECT_EQ(count(*est, flat_set, traj), 0) << name << " flat initial set, n=" << n;
    }
  }
  LinearModel linear;
  linear.A = Mat::Identity(2, 2);
  linear.B = Mat::Zero(2, 1);
  linear.C = Mat::Identity(2, 2);
  linear.process_noise = NoiseBound::MakeBox(Vec::Constant(2, 0.01));
  linear.observation_noise = NoiseBound::MakeEllipsoid(0.01 * Mat::Identity(2, 2));
  linear.initial_set = Ellipsoid(Vec::Constant(2, 0.3), 0.04 * Mat::Identity(2, 2));
  SystemModel model(linear);
  model.dynamics = std::make_shared<testing::SineDynamics2D>(0.1, 9.81, 0.5);
  model.observation = std::make_shared<testing::CurvedObservation2D>();
  const testing::ModelScenario scenario(model, 1.0);
  Rng rng = MakeRng(2, {});
  const Trajectory traj = Simulate(scenario, *noise, {.steps = 50}, rng);
  for (const auto& [name, params] : filters) {
    auto est = BuiltinRegistry().Create(name, model, params);
    EXPECT_EQ(count(*est, model.initial_set(), traj), 0) << name << " nonlinear";
  }
}

double Chi2Quantile(double dof, double p) {
  return boost::math::quantile(boost::math::chi_squared(dof), p);
}

// Normalised estimation error squared, e^T Sigma^-1 e with Sigma = shape / chi2.
double Nees(const Belief& belief, const Vec& truth, double chi2) {
  const Vec e = truth - belief.set.center();
  return chi2 * e.dot(belief.set.shape().ldlt().solve(e));
}

// E[NEES_t] = tr(Sigma_t^-1 Sigma_true,t) and Var = 2 tr((Sigma_t^-1 Sigma_true,t)^2) (Gaussian
// errors) for a filter whose gains come from its own covariances (the moment-matched `filter`
// model) while the noise has covariances qt, rt; x_0 ~ (c, P0 / (n + 2)) as the filter assumes.
// The error obeys e+ = (I - K C) e - K v at an update and e+ = A e + w at a prediction, so its
// covariance follows the same recursions with the true qt, rt. Written with explicit inverses,
// independently of the filters under test.
struct NeesReference {
  std::vector<double> mean;
  std::vector<double> variance;
};

NeesReference ExpectedNees(const LinearModel& model, const LinearModel& filter, const Mat& qt,
                           const Mat& rt, int steps) {
  const int n = model.state_dim();
  const Mat q = filter.process_noise.UniformCovariance();
  const Mat r = filter.observation_noise.UniformCovariance();
  Mat sigma = filter.initial_set.shape() / (n + 2.0);
  Mat truth = sigma;
  const Mat identity = Mat::Identity(n, n);
  NeesReference out;
  for (int t = 0; t < steps; ++t) {
    const Mat k =
        sigma * model.C.transpose() * (model.C * sigma * model.C.transpose() + r).inverse();
    const Mat ikc = identity - k * model.C;
    sigma = ikc * sigma * ikc.transpose() + k * r * k.transpose();
    truth = ikc * truth * ikc.transpose() + k * rt * k.transpose();
    const Mat ratio = sigma.inverse() * truth;
    out.mean.push_back(ratio.trace());
    out.variance.push_back(2 * (ratio * ratio).trace());
    sigma = model.A * sigma * model.A.transpose() + q;
    truth = model.A * truth * model.A.transpose() + qt;
  }
  return out;
}

// Per-step ANEES over `trials` independent trials (after each update), and the mean over steps.
std::vector<double> MonteCarloAnees(const std::string& name, const Scenario& scenario,
                                    const LinearModel& filter_model, const NoiseGenerator& noise,
                                    int trials, int steps) {
  const double chi2 = Chi2Quantile(filter_model.state_dim(), 0.99);
  auto est = BuiltinRegistry().Create(name, filter_model);
  std::vector<double> anees(static_cast<std::size_t>(steps), 0.0);
  for (int trial = 0; trial < trials; ++trial) {
    Rng rng = MakeRng(2718, {static_cast<std::uint64_t>(trial)});
    const Trajectory traj = Simulate(scenario, noise, {.steps = steps}, rng);
    est->Reset(filter_model.initial_set);
    for (int t = 0; t < steps; ++t) {
      est->Update(traj.observations.col(t));
      anees[static_cast<std::size_t>(t)] += Nees(est->belief(), traj.states.col(t), chi2) / trials;
      est->Predict(traj.inputs.col(t));
    }
  }
  return anees;
}

// Consistency of ekf and ukf (= kf on a linear model) under truncated-Gaussian noise (sigma = 0.5
// of the bound), at a fixed seed. Two settings, as in kf_test.cc:
//  1. "matched": bounds rescaled so that their uniform covariance equals the truncated-Gaussian
//     covariance. Sigma_t is then the exact error covariance, E[NEES_t] = n, and for Gaussian
//     errors N ANEES_t ~ chi2_{N n}. The test: at every step ANEES_t lies in the two-sided 99.9 %
//     band [chi2^-1_{Nn}(0.0005), chi2^-1_{Nn}(0.9995)] / N (with 40 correlated steps the chance
//     that a consistent filter leaves it somewhere is <= 40 x 0.1 % = 4 % by the union bound;
//     the bounded noise has lighter tails than a Gaussian, which narrows the true spread), and the
//     time average lies in the 99 % band of one step (its spread is smaller still).
//  2. "benchmark": the declared bounds, so the filter over-estimates the noise. The reference is
//     E[NEES_t] = tr(Sigma_t^-1 Sigma_true,t) < n (not n). The time average must lie within 4
//     standard deviations of the time-averaged reference (the step-wise variance
//     2 tr((Sigma^-1 Sigma_true)^2) / N bounds that of the average, as the average of correlated
//     terms has at most the mean of their standard deviations), and outside the matched band.
// With N = 300 and n = 4 the 99.9 % band is about +-15 % of n, so a 20 % miscalibration fails.
TEST(GaussianAgreementTest, AneesIsInsideItsChiSquareBandUnderTruncatedGaussianNoise) {
  constexpr int kTrials = 300;
  constexpr int kSteps = 40;
  const auto scenario = MakeScenario("constant-velocity", {});
  const LinearModel& model = scenario->model().linear;
  const int n = model.state_dim();
  const auto noise = MakeNoiseGenerator("truncated-gaussian", {{"sigma", "0.5"}});
  const Mat qt = TruncatedGaussianCovariance(model.process_noise, 0.5);
  const Mat rt = TruncatedGaussianCovariance(model.observation_noise, 0.5);
  LinearModel matched = model;
  matched.process_noise = NoiseBound::MakeBox((3 * qt.diagonal()).cwiseSqrt());
  matched.observation_noise = NoiseBound::MakeBox((3 * rt.diagonal()).cwiseSqrt());
  ASSERT_TRUE(matched.process_noise.UniformCovariance().isApprox(qt, 1e-14));

  const double dof = kTrials * n;
  const double lo999 = Chi2Quantile(dof, 0.0005) / kTrials;
  const double hi999 = Chi2Quantile(dof, 0.9995) / kTrials;
  const double lo99 = Chi2Quantile(dof, 0.005) / kTrials;
  const double hi99 = Chi2Quantile(dof, 0.995) / kTrials;
  const NeesReference ref = ExpectedNees(model, model, qt, rt, kSteps);
  double ref_mean = 0;
  double ref_sd = 0;
  for (int t = 0; t < kSteps; ++t) {
    ref_mean += ref.mean[static_cast<std::size_t>(t)] / kSteps;
    ref_sd += std::sqrt(ref.variance[static_cast<std::size_t>(t)] / kTrials) / kSteps;
  }
  ASSERT_LT(ref_mean + 4 * ref_sd, lo99) << "the benchmark setting must be distinguishable";

  for (const char* name : {"ekf", "ukf"}) {
    const std::vector<double> m =
        MonteCarloAnees(name, *scenario, matched, *noise, kTrials, kSteps);
    double average = 0;
    for (int t = 0; t < kSteps; ++t) {
      const double a = m[static_cast<std::size_t>(t)];
      EXPECT_GE(a, lo999) << name << " matched t=" << t;
      EXPECT_LE(a, hi999) << name << " matched t=" << t;
      average += a / kSteps;
    }
    EXPECT_GE(average, lo99) << name;
    EXPECT_LE(average, hi99) << name;

    const std::vector<double> b = MonteCarloAnees(name, *scenario, model, *noise, kTrials, kSteps);
    double b_average = 0;
    for (double a : b) b_average += a / kSteps;
    EXPECT_NEAR(b_average, ref_mean, 4 * ref_sd) << name;
    EXPECT_LT(b_average, lo99) << name;
    std::printf(
        "[ anees ] %s: matched %.3f (99%% band [%.3f, %.3f], n = %d); declared bounds %.3f "
        "(reference tr(Sigma^-1 Sigma_true) %.3f +- %.3f)\n",
        name, average, lo99, hi99, n, b_average, ref_mean, ref_sd);
  }
}

}  // namespace
}  // namespace bb
