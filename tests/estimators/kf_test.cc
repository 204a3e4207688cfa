// Tests of `kf` (estimators/src/gaussian/kf.cc).
#include "bb/estimators/gaussian/kf.h"

#include <gtest/gtest.h>

#include <boost/math/distributions/chi_squared.hpp>
#include <boost/math/distributions/normal.hpp>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include "bb/core/error.h"
#include "bb/envs/noise.h"
#include "bb/envs/scenario.h"
#include "bb/envs/simulate.h"
#include "bb/estimators/registry.h"
#include "gaussian_test_support.h"
#include "step_allocations.h"

namespace bb {
namespace {

// The filter and the textbook reference do the same O(n^3) arithmetic in a different order
// (in-place Cholesky solves vs an explicit inverse); over 60 steps of a stable model they agree
// to ~1e-13 relative, so 1e-9 is a loose bound that still catches any algebraic difference.
constexpr double kAgreementTol = 1e-9;

using testing::KfRegistry;

double Chi2Quantile(int n, double p) {
  return boost::math::quantile(boost::math::chi_squared(n), p);
}

// The moment-matched covariance, written out independently of NoiseBound::UniformCovariance:
// uniform in a box, diag(q_i^2 / 3); uniform in an ellipsoid of R^d, Q / (d + 2).
Mat MomentMatched(const NoiseBound& bound) {
  if (bound.is_box()) return (bound.half_widths().array().square() / 3).matrix().asDiagonal();
  return bound.ellipsoid_shape() / (bound.dim() + 2.0);
}

// The textbook Kalman filter, with allocations and explicit inverses.
struct TextbookKf {
  TextbookKf(const LinearModel& model, bool joseph_form)
      : A(model.A),
        B(model.B),
        C(model.C),
        Q(MomentMatched(model.process_noise)),
        R(MomentMatched(model.observation_noise)),
        joseph(joseph_form),
        x(model.initial_set.center()),
        P(model.initial_set.shape() / (model.state_dim() + 2.0)) {}

  void Predict(const Vec& u) {
    x = A * x + B * u;
    P = A * P * A.transpose() + Q;
  }
  // Returns the gain used.
  Mat Update(const Vec& y) {
    const Mat S = C * P * C.transpose() + R;
    Mat K = P * C.transpose() * S.inverse();
    x = x + K * (y - C * x);
    const Mat I_KC = Mat::Identity(P.rows(), P.cols()) - K * C;
    P = joseph ? Mat(I_KC * P * I_KC.transpose() + K * R * K.transpose()) : Mat(I_KC * P);
    return K;
  }

  Mat A, B, C, Q, R;
  bool joseph;
  Vec x;
  Mat P;
};

double MaxRelativeDifference(const Mat& a, const Mat& b) {
  return (a - b).cwiseAbs().maxCoeff() / std::max(1.0, b.cwiseAbs().maxCoeff());
}

TEST(KalmanFilterTest, ScalarCaseFollowsTheHandRecursion) {
  const double a = 0.9, q = 0.3, r = 0.2, c0 = 0.5, h0 = 1.5;
  const auto scenario = MakeScenario("scalar", {{"a", "0.9"},
                                                {"q", "0.3"},
                                                {"r", "0.2"},
                                                {"initial_center", "0.5"},
                                                {"initial_half_width", "1.5"},
                                                {"input_amplitude", "1"},
                                                {"input_period", "10"}});
  for (const char* form : {"joseph", "standard"}) {
    auto kf = KfRegistry().Create("kf", scenario->model(), {{"update", form}});
    // chi2_1 quantile = (normal quantile at (1 + p) / 2)^2.
    const double z = boost::math::quantile(boost::math::normal(), 0.995);
    const double scale = z * z;
    // Hand recursion: Sigma_0 = h0^2 / 3 (uniform on [c0 - h0, c0 + h0]); Q = q^2 / 3, R = r^2 / 3.
    double x = c0;
    double s = h0 * h0 / 3;
    const std::vector<std::optional<double>> ys = {0.7, -0.1, 0.4, std::nullopt, 1.2, 0.9};
    for (int t = 0; t < static_cast<int>(ys.size()); ++t) {
      if (ys[static_cast<std::size_t>(t)]) {
        const double y = *ys[static_cast<std::size_t>(t)];
        ASSERT_EQ(kf->Update(Vec::Constant(1, y)), StepStatus::kOk);
        const double k = s / (s + r * r / 3);
        x += k * (y - x);
        s = (1 - k) * s;
      } else {
        ASSERT_EQ(kf->UpdateMissing(), StepStatus::kOk);
      }
      EXPECT_NEAR(kf->belief().set.center()(0), x, 1e-12) << form << " t=" << t;
      EXPECT_NEAR(kf->belief().set.shape()(0, 0), scale * s, 1e-12 * scale * s)
          << form << " t=" << t;
      const double u = std::sin(2 * std::numbers::pi * t / 10);
      ASSERT_EQ(kf->Predict(scenario->Input(t)), StepStatus::kOk);
      x = a * x + u;
      s = a * a * s + q * q / 3;
      EXPECT_NEAR(kf->belief().set.center()(0), x, 1e-12) << form << " t=" << t;
      EXPECT_NEAR(kf->belief().set.shape()(0, 0), scale * s, 1e-12 * scale * s)
          << form << " t=" << t;
    }
  }
}

TEST(KalmanFilterTest, BeliefIsTheChiSquareEllipsoid) {
  for (int n : {1, 2, 4}) {
    const auto scenario = MakeScenario("random-stable", {{"state_dim", std::to_string(n)}});
    const Mat sigma0 = scenario->model().initial_set().shape() / (n + 2.0);
    for (double p : {0.5, 0.9, 0.99, 0.999}) {
      auto kf = KfRegistry().Create("kf", scenario->model(), {{"confidence", std::to_string(p)}});
      EXPECT_EQ(kf->belief().guarantee, Guarantee::kConfidence);
      EXPECT_DOUBLE_EQ(kf->belief().level, p);
      const double scale = kf->belief().set.shape()(0, 0) / sigma0(0, 0);
      EXPECT_TRUE(kf->belief().set.shape().isApprox(scale * sigma0, 1e-14));
      // Closed forms of the chi-square distribution function F_n(scale) = p, independent of the
      // quantile routine the filter uses.
      const double half = scale / 2;
      double cdf = 0;
      if (n == 1) cdf = std::erf(std::sqrt(half));
      if (n == 2) cdf = 1 - std::exp(-half);
      if (n == 4) cdf = 1 - std::exp(-half) * (1 + half);
      EXPECT_NEAR(cdf, p, 1e-12) << "n=" << n << " p=" << p;
    }
  }
}

TEST(KalmanFilterTest, AgreesWithTheTextbookFilterOnRandomModels) {
  const auto noise = MakeNoiseGenerator("uniform", {});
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
                                             {"seed", std::to_string(n + 10 * p)}});
          const LinearModel& model = scenario->model().linear;
          Rng rng = MakeRng(99, {static_cast<std::uint64_t>(n), static_cast<std::uint64_t>(p)});
          const Trajectory traj =
              Simulate(*scenario, *noise, {.steps = 60, .missing_probability = 0.2}, rng);
          const double chi2 = Chi2Quantile(n, 0.99);
          for (const bool joseph : {true, false}) {
            auto kf =
                KfRegistry().Create("kf", model, {{"update", joseph ? "joseph" : "standard"}});
            TextbookKf reference(model, joseph);
            double worst = 0;
            for (int t = 0; t < traj.steps(); ++t) {
              if (traj.observed[static_cast<std::size_t>(t)]) {
                ASSERT_EQ(kf->Update(traj.observations.col(t)), StepStatus::kOk);
                reference.Update(traj.observations.col(t));
              } else {
                kf->UpdateMissing();
              }
              worst =
                  std::max(worst, MaxRelativeDifference(kf->belief().set.center(), reference.x));
              worst = std::max(worst,
                               MaxRelativeDifference(kf->belief().set.shape(), chi2 * reference.P));
              kf->Predict(traj.inputs.col(t));
              reference.Predict(traj.inputs.col(t));
            }
            EXPECT_LE(worst, kAgreementTol)
                << "n=" << n << " p=" << p << " m=" << m << " " << shape << " joseph=" << joseph;
            ++checked;
          }
        }
      }
    }
  }
  EXPECT_EQ(checked, 72);
}

TEST(KalmanFilterTest, RegistryEntryAndParameterErrors) {
  ASSERT_TRUE(KfRegistry().Contains("kf"));
  const EstimatorInfo& info = KfRegistry().Info("kf");
  EXPECT_EQ(info.guarantee, Guarantee::kConfidence);
  ASSERT_EQ(info.params.size(), 3u);
  EXPECT_EQ(info.params[0].name, "confidence");
  EXPECT_EQ(info.params[0].default_value, "0.99");
  EXPECT_EQ(info.params[1].name, "update");
  EXPECT_EQ(info.params[2].name, "impl");
  EXPECT_EQ(info.params[2].default_value, "auto");

  const auto scenario = MakeScenario("constant-velocity", {});
  auto kf = KfRegistry().Create("kf", scenario->model(), {{"confidence", "0.95"}});
  EXPECT_EQ(kf->state_dim(), 4);
  EXPECT_EQ(kf->input_dim(), 2);
  EXPECT_EQ(kf->obs_dim(), 2);
  EXPECT_TRUE(kf->allocation_free());

  auto message = [&](const RawParams& raw) -> std::string {
    try {
      KfRegistry().Create("kf", scenario->model(), raw);
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_NE(message({{"confidance", "0.9"}})
                .find("unknown parameter 'confidance' (valid: confidence, update, impl)"),
            std::string::npos);
  EXPECT_NE(message({{"confidence", "1.5"}}).find("confidence"), std::string::npos);
  EXPECT_NE(message({{"confidence", "abc"}}).find("confidence"), std::string::npos);
  EXPECT_NE(message({{"update", "sqrt"}}).find("joseph, standard"), std::string::npos);
}

TEST(KalmanFilterTest, NoHeapAllocationPerStep) {
  const auto noise = MakeNoiseGenerator("uniform", {});
  for (int n : {1, 4, 16, 64}) {
    for (const char* form : {"joseph", "standard"}) {
      const int p = std::max(1, n / 2);
      const auto scenario = MakeScenario(
          "random-stable",
          {{"state_dim", std::to_string(n)}, {"obs_dim", std::to_string(p)}, {"input_dim", "2"}});
      Rng rng = MakeRng(1, {});
      const Trajectory traj = Simulate(*scenario, *noise, {.steps = 100}, rng);
      auto kf = KfRegistry().Create("kf", scenario->model(), {{"update", form}});
      const std::int64_t allocations =
          testing::AllocationsWhileStepping(*kf, scenario->model().initial_set(), traj);
      // Counts operator new and malloc (Eigen's allocator), see support/alloc_counter.h.
      EXPECT_EQ(allocations, 0) << "n=" << n << " " << form;
    }
  }
}

TEST(KalmanFilterTest, SingularInnovationCovarianceIsDegenerateAndKeepsThePrediction) {
  // q = r = 0 and a point initial set: S = C Sigma C^T + R = 0, the gain is undefined.
  const auto scenario =
      MakeScenario("scalar", {{"q", "0"}, {"r", "0"}, {"initial_half_width", "0"}});
  auto kf = KfRegistry().Create("kf", scenario->model());
  const Vec before = kf->belief().set.center();
  EXPECT_EQ(kf->Update(Vec::Constant(1, 3.0)), StepStatus::kDegenerate);
  EXPECT_EQ(kf->status(), StepStatus::kDegenerate);
  EXPECT_TRUE(kf->belief().set.center() == before);
  EXPECT_EQ(kf->belief().set.shape()(0, 0), 0.0);
}

// Normalised estimation error squared, e^T Sigma^-1 e with Sigma = shape / chi2.
double Nees(const Belief& belief, const Vec& truth, double chi2) {
  const Vec e = truth - belief.set.center();
  return chi2 * e.dot(belief.set.shape().ldlt().solve(e));
}

struct NeesResult {
  double mean;  // over trials of the per-trial time average
  double se;    // its standard error, from the spread across (independent) trials
};

NeesResult MonteCarloNees(const Scenario& scenario, const LinearModel& filter_model,
                          const NoiseGenerator& noise, int trials, int steps) {
  const int n = filter_model.state_dim();
  const double chi2 = Chi2Quantile(n, 0.99);
  auto kf = KfRegistry().Create("kf", filter_model);
  double sum = 0;
  double sum2 = 0;
  for (int trial = 0; trial < trials; ++trial) {
    Rng rng = MakeRng(2718, {static_cast<std::uint64_t>(trial)});
    const Trajectory traj = Simulate(scenario, noise, {.steps = steps}, rng);
    kf->Reset(filter_model.initial_set);
    double trial_sum = 0;
    for (int t = 0; t < steps; ++t) {
      kf->Update(traj.observations.col(t));
      trial_sum += Nees(kf->belief(), traj.states.col(t), chi2);
      kf->Predict(traj.inputs.col(t));
    }
    const double average = trial_sum / steps;
    sum += average;
    sum2 += average * average;
  }
  const double mean = sum / trials;
  return {mean, std::sqrt((sum2 / trials - mean * mean) / trials)};
}

// E[NEES_t] = tr(Sigma_t^-1 E[e_t e_t^T]) for a filter whose gains K_t come from its own
// covariances (filter_model) while the truth has covariances Qt, Rt and x_0 ~ (c, P0 / (n + 2)).
// The error obeys e+ = (I - K C) e - K v at an update and e+ = A e + w at a prediction (the input
// cancels), so its covariance follows the same recursions with the true Qt, Rt. Averaged over t.
double ExpectedNees(const LinearModel& model, const LinearModel& filter_model, const Mat& qt,
                    const Mat& rt, int steps) {
  TextbookKf filter(filter_model, /*joseph_form=*/true);
  Mat truth = filter.P;  // the initial error covariance is matched exactly
  const Mat identity = Mat::Identity(model.state_dim(), model.state_dim());
  double total = 0;
  for (int t = 0; t < steps; ++t) {
    const Mat k = filter.Update(Vec::Zero(model.obs_dim()));
    const Mat ikc = identity - k * model.C;
    truth = ikc * truth * ikc.transpose() + k * rt * k.transpose();
    total += (filter.P.ldlt().solve(truth)).trace();
    filter.Predict(Vec::Zero(model.input_dim()));
    truth = model.A * truth * model.A.transpose() + qt;
  }
  return total / steps;
}

// Consistency of kf on a linear model with truncated-Gaussian noise, a stated statistical check.
//
// The KF is moment-matched to the UNIFORM distribution on the bounds, but truncated-Gaussian noise
// (sigma = 0.5 relative to the bound) has the smaller covariance TruncatedGaussianCovariance
// (0.58 of the uniform one per axis). For a linear model the KF's Sigma_t is the exact error
// covariance whenever the noise covariances the filter assumes are the true ones, whatever the
// distribution, so E[NEES] = n exactly. Hence two checks:
//  1. a filter given bounds whose uniform covariance equals the truncated-Gaussian covariance
//     ("matched") has mean NEES n;
//  2. the filter on the declared bounds ("benchmark setting") is conservative: its mean NEES is
//     tr(Sigma^-1 Sigma_true) < n, computed by ExpectedNees, and measurably different from n.
// Test: |mean - reference| <= 4 standard errors (two-sided p ~ 6e-5 under the normal approximation
// of 400 independent trial averages), with the standard error below 5 % of n so that a 20 %
// miscalibration could not pass. Seeds are fixed.
TEST(KalmanFilterTest, NeesMatchesTheReferenceUnderTruncatedGaussianNoise) {
  constexpr int kTrials = 400;
  constexpr int kSteps = 40;
  constexpr double kZ = 4.0;
  const auto scenario = MakeScenario("constant-velocity", {});
  const LinearModel& model = scenario->model().linear;
  const int n = model.state_dim();
  const double sigma = 0.5;
  const auto noise = MakeNoiseGenerator("truncated-gaussian", {{"sigma", "0.5"}});
  const Mat qt = TruncatedGaussianCovariance(model.process_noise, sigma);
  const Mat rt = TruncatedGaussianCovariance(model.observation_noise, sigma);

  LinearModel matched = model;
  matched.process_noise = NoiseBound::MakeBox((3 * qt.diagonal()).cwiseSqrt());
  matched.observation_noise = NoiseBound::MakeBox((3 * rt.diagonal()).cwiseSqrt());
  ASSERT_TRUE(MomentMatched(matched.process_noise).isApprox(qt, 1e-14));
  EXPECT_NEAR(ExpectedNees(model, matched, qt, rt, kSteps), n, 1e-9);
  const NeesResult m = MonteCarloNees(*scenario, matched, *noise, kTrials, kSteps);
  EXPECT_LT(m.se, 0.05 * n);
  EXPECT_NEAR(m.mean, n, kZ * m.se) << "matched filter, se " << m.se;

  const double expected = ExpectedNees(model, model, qt, rt, kSteps);
  const NeesResult b = MonteCarloNees(*scenario, model, *noise, kTrials, kSteps);
  EXPECT_LT(b.se, 0.05 * n);
  EXPECT_NEAR(b.mean, expected, kZ * b.se) << "benchmark filter, se " << b.se;
  EXPECT_GT(std::abs(b.mean - n), kZ * b.se) << "the reference must matter: n is not it";
  EXPECT_LT(expected, n);
}

}  // namespace
}  // namespace bb
