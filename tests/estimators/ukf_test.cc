// Tests of `ukf` on nonlinear models (estimators/src/gaussian/ukf.cc): against the Merwe scaled
// sigma-point recursion written out plainly, against Gaussian moments computed by numerical
// integration (1-D), and its documented fallbacks. Agreement with kf on linear models, ANEES and
// allocations: gaussian_filters_test.cc.
#include <gtest/gtest.h>

#include <algorithm>
#include <boost/math/distributions/chi_squared.hpp>
#include <cmath>
#include <cstddef>
#include <functional>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "bb/core/error.h"
#include "bb/envs/noise.h"
#include "bb/envs/scenario.h"
#include "bb/envs/simulate.h"
#include "bb/estimators/registry.h"
#include "gaussian_test_support.h"

namespace bb {
namespace {

struct UtParams {
  double alpha = 1;
  double beta = 2;
  double kappa = 0;
  RawParams Raw() const {
    return {{"alpha", std::to_string(alpha)},
            {"beta", std::to_string(beta)},
            {"kappa", std::to_string(kappa)}};
  }
};

double Chi2(int n, double p) { return boost::math::quantile(boost::math::chi_squared(n), p); }

// The unscented Kalman filter exactly as Wan and van der Merwe (2000) write it (additive noise,
// sigma points redrawn from the predicted moments at the update), with raw weighted sums,
// explicit loops and an explicit inverse: no deviations, no fast paths.
struct PlainUkf {
  PlainUkf(const SystemModel& m, const UtParams& ut)
      : model(m),
        n(m.state_dim()),
        q(m.process_noise().UniformCovariance()),
        r(m.observation_noise().UniformCovariance()),
        x(m.initial_set().center()),
        p(m.initial_set().shape() / (m.state_dim() + 2.0)) {
    lambda = ut.alpha * ut.alpha * (n + ut.kappa) - n;
    wm.assign(static_cast<std::size_t>(2 * n + 1), 1 / (2 * (n + lambda)));
    wc = wm;
    wm[0] = lambda / (n + lambda);
    wc[0] = wm[0] + 1 - ut.alpha * ut.alpha + ut.beta;
  }

  std::vector<Vec> Points() const {
    const Mat l = Mat((n + lambda) * p).llt().matrixL();
    std::vector<Vec> pts = {x};
    for (int i = 0; i < n; ++i) pts.push_back(x + l.col(i));
    for (int i = 0; i < n; ++i) pts.push_back(x - l.col(i));
    return pts;
  }

  void Predict(const Vec& u) {
    const std::vector<Vec> pts = Points();
    std::vector<Vec> ys;
    for (const Vec& pt : pts) {
      Vec y(n);
      model.Propagate(pt, u, y);
      ys.push_back(y);
    }
    x = Vec::Zero(n);
    for (std::size_t i = 0; i < ys.size(); ++i) x += wm[i] * ys[i];
    p = q;
    for (std::size_t i = 0; i < ys.size(); ++i) p += wc[i] * (ys[i] - x) * (ys[i] - x).transpose();
  }

  void Update(const Vec& y) {
    const int obs = model.obs_dim();
    const std::vector<Vec> pts = Points();
    std::vector<Vec> zs;
    for (const Vec& pt : pts) {
      Vec z(obs);
      model.Observe(pt, z);
      zs.push_back(z);
    }
    Vec z_mean = Vec::Zero(obs);
    for (std::size_t i = 0; i < zs.size(); ++i) z_mean += wm[i] * zs[i];
    Mat pzz = r;
    Mat pxz = Mat::Zero(n, obs);
    for (std::size_t i = 0; i < zs.size(); ++i) {
      pzz += wc[i] * (zs[i] - z_mean) * (zs[i] - z_mean).transpose();
      pxz += wc[i] * (pts[i] - x) * (zs[i] - z_mean).transpose();
    }
    const Mat k = pxz * pzz.inverse();
    x += k * (y - z_mean);
    p -= k * pzz * k.transpose();
  }

  const SystemModel& model;
  int n;
  Mat q, r;
  Vec x;
  Mat p;
  double lambda = 0;
  std::vector<double> wm, wc;
};

// Relative agreement (testing::BeliefError) with PlainUkf over 60 steps. The filter forms the
// moments from deviations g(X_i) - g(X_0); the plain recursion sums raw images with weights of
// size 1 / (alpha^2 n) and so loses log10(1 / alpha^2) digits of the mean, and both evaluate g at
// m +- L_i with |L_i| ~ alpha standard deviations, which costs eps |m| / (alpha sd) of the
// deviations. Measured (test output): ~1e-13 at alpha >= 0.5, ~8e-9 at alpha = 1e-3.
// Tolerances: 1e-10 for alpha >= 0.5 (round-off of O(1)-weighted sums over 60 steps) and 1e-7 for
// alpha = 1e-3 (eps / alpha^2 = 2e-10 per step, accumulated over 60 steps, with margin).
struct Setting {
  UtParams ut;
  double tol;
};

TEST(UnscentedKalmanFilterTest, MatchesPlainSigmaPointsOnNonlinearModels) {
  const std::vector<Setting> settings = {
      {{1, 2, 0}, 1e-10}, {{0.5, 0, 1}, 1e-10}, {{1, 0, 2}, 1e-10}, {{1e-3, 2, 0}, 1e-7}};
  const auto scenarios = testing::NonlinearScenarios({"angle", "horizontal", "position"});
  const auto noise = MakeNoiseGenerator("uniform", {});
  for (const Setting& setting : settings) {
    double worst = 0;
    for (std::size_t k = 0; k < scenarios.size(); ++k) {
      const SystemModel& model = scenarios[k]->model();
      Rng rng = MakeRng(31, {k});
      const Trajectory traj =
          Simulate(*scenarios[k], *noise, {.steps = 60, .missing_probability = 0.2}, rng);
      auto ukf = BuiltinRegistry().Create("ukf", model, setting.ut.Raw());
      PlainUkf reference(model, setting.ut);
      const double chi2 = Chi2(model.state_dim(), 0.99);
      double err = 0;
      auto compare = [&] {
        err = std::max(
            {err, testing::CenterError(ukf->belief().set.center(), reference.x, chi2 * reference.p),
             testing::ShapeError(ukf->belief().set.shape(), chi2 * reference.p)});
      };
      for (int t = 0; t < traj.steps(); ++t) {
        if (traj.observed[static_cast<std::size_t>(t)]) {
          ASSERT_EQ(ukf->Update(traj.observations.col(t)), StepStatus::kOk);
          reference.Update(traj.observations.col(t));
        } else {
          ukf->UpdateMissing();
        }
        compare();
        ASSERT_EQ(ukf->Predict(traj.inputs.col(t)), StepStatus::kOk);
        reference.Predict(traj.inputs.col(t));
        compare();
      }
      EXPECT_LE(err, setting.tol) << "alpha=" << setting.ut.alpha << " scenario #" << k;
      worst = std::max(worst, err);
    }
    std::printf("[ ukf ] alpha=%g beta=%g kappa=%g: worst relative difference to plain UKF %.2e\n",
                setting.ut.alpha, setting.ut.beta, setting.ut.kappa, worst);
  }
}

// Gaussian moments by the trapezoid rule on [m - 12 s, m + 12 s] with 6001 nodes: for an analytic
// integrand times a Gaussian the rule converges geometrically (node spacing s / 250), so the
// quadrature error is far below 1e-14 relative; the truncated tails weigh exp(-72) ~ 1e-31.
struct GaussianQuadrature {
  GaussianQuadrature(double m, double s) {
    constexpr int kNodes = 6001;
    const double lo = m - 12 * s;
    const double h = 24 * s / (kNodes - 1);
    for (int i = 0; i < kNodes; ++i) {
      const double x = lo + i * h;
      const double z = (x - m) / s;
      const double end = (i == 0 || i == kNodes - 1) ? 0.5 : 1.0;
      nodes.push_back(x);
      weights.push_back(end * h * std::exp(-z * z / 2) / (s * std::sqrt(2 * std::numbers::pi)));
    }
  }
  double Expect(const std::function<double(double)>& g) const {
    double sum = 0;
    for (std::size_t i = 0; i < nodes.size(); ++i) sum += weights[i] * g(nodes[i]);
    return sum;
  }
  std::vector<double> nodes, weights;
};

// One predict and one update of a 1-D ukf from x ~ N(m, s^2), returning the belief's mean and
// variance after each.
struct OneStep {
  double predicted_mean, predicted_var, updated_mean, updated_var;
};

OneStep UkfOneStep(const SystemModel& model, const RawParams& params, double m, double s, double u,
                   double y) {
  auto ukf = BuiltinRegistry().Create("ukf", model, params);
  const double chi2 = Chi2(1, 0.99);
  // Sigma_0 = P0 / (n + 2) = P0 / 3.
  ukf->Reset(Ellipsoid(Vec::Constant(1, m), Mat::Constant(1, 1, 3 * s * s)));
  OneStep out{};
  EXPECT_EQ(ukf->Predict(Vec::Constant(1, u)), StepStatus::kOk);
  out.predicted_mean = ukf->belief().set.center()(0);
  out.predicted_var = ukf->belief().set.shape()(0, 0) / chi2;
  EXPECT_EQ(ukf->Update(Vec::Constant(1, y)), StepStatus::kOk);
  out.updated_mean = ukf->belief().set.center()(0);
  out.updated_var = ukf->belief().set.shape()(0, 0) / chi2;
  return out;
}

// The Gaussian assumed-density filter step the UKF approximates, by quadrature: predicted moments
// of f(x, u) + w for x ~ N(m, s^2), then the linear-MMSE update with the exact moments of
// (x, h(x) + v) under N(predicted mean, predicted variance).
OneStep ExactOneStep(const std::function<double(double)>& f, const std::function<double(double)>& h,
                     double qc, double rc, double m, double s, double y) {
  OneStep out{};
  const GaussianQuadrature prior(m, s);
  const double fm = prior.Expect(f);
  out.predicted_mean = fm;
  out.predicted_var = prior.Expect([&](double x) { return (f(x) - fm) * (f(x) - fm); }) + qc;
  const GaussianQuadrature pred(out.predicted_mean, std::sqrt(out.predicted_var));
  const double hm = pred.Expect(h);
  const double pzz = pred.Expect([&](double x) { return (h(x) - hm) * (h(x) - hm); }) + rc;
  const double pxz = pred.Expect([&](double x) { return (x - out.predicted_mean) * (h(x) - hm); });
  const double k = pxz / pzz;
  out.updated_mean = out.predicted_mean + k * (y - hm);
  out.updated_var = out.predicted_var - k * k * pzz;
  return out;
}

double MaxRelative(const OneStep& a, const OneStep& b) {
  auto rel = [](double x, double ref, double scale) { return std::abs(x - ref) / scale; };
  return std::max({rel(a.predicted_mean, b.predicted_mean,
                       std::max(std::abs(b.predicted_mean), std::sqrt(b.predicted_var))),
                   rel(a.predicted_var, b.predicted_var, b.predicted_var),
                   rel(a.updated_mean, b.updated_mean,
                       std::max(std::abs(b.updated_mean), std::sqrt(b.updated_var))),
                   rel(a.updated_var, b.updated_var, b.updated_var)});
}

SystemModel QuadraticModel(double c) {
  LinearModel linear = testing::Bounds(1, 1, 1, true);
  linear.initial_set = Ellipsoid(Vec::Zero(1), Mat::Identity(1, 1));
  SystemModel model(linear);
  model.dynamics = std::make_shared<testing::QuadraticDynamics1D>(c);
  model.observation = std::make_shared<testing::SquareObservation1D>();
  return model;
}

// For a 1-D quadratic g the unscented transform reproduces the Gaussian mean of g for any
// symmetric sigma points, and its variance exactly when alpha^2 kappa + beta = 2 (the UT variance
// of c (x - m)^2 is c^2 s^4 (alpha^2 kappa + beta), the Gaussian one 2 c^2 s^4): so with such
// parameters one ukf step must equal the Gaussian assumed-density step computed by quadrature, to
// round-off (1e-11 relative: both sides are sums of O(1) terms, the quadrature is exact to 1e-14).
// With beta = kappa = 0 it must miss by 2 c^2 s^4 in the predicted variance, which the check sees.
TEST(UnscentedKalmanFilterTest, QuadraticMapsMatchGaussianMomentsByQuadrature) {
  constexpr double kQuadratureTol = 1e-11;
  const double c = 0.4;
  const SystemModel model = QuadraticModel(c);
  const double qc = model.process_noise().UniformCovariance()(0, 0);
  const double rc = model.observation_noise().UniformCovariance()(0, 0);
  const std::vector<UtParams> exact = {{1, 2, 0}, {1, 0, 2}, {0.5, 1, 4}, {0.8, 1.36, 1}};
  double worst = 0;
  for (const double m : {-1.3, 0.2, 0.9}) {
    for (const double s : {0.05, 0.3, 0.7}) {
      const double u = 0.1;
      const double y = (m + 0.2) * (m + 0.2);
      const auto f = [&](double x) { return x + c * x * x + u; };
      const auto h = [](double x) { return x * x; };
      const OneStep ref = ExactOneStep(f, h, qc, rc, m, s, y);
      for (const UtParams& ut : exact) {
        const double err = MaxRelative(UkfOneStep(model, ut.Raw(), m, s, u, y), ref);
        EXPECT_LE(err, kQuadratureTol) << "m=" << m << " s=" << s << " alpha=" << ut.alpha;
        worst = std::max(worst, err);
      }
      const OneStep off = UkfOneStep(model, UtParams{1, 0, 0}.Raw(), m, s, u, y);
      EXPECT_NEAR(ref.predicted_var - off.predicted_var, 2 * c * c * std::pow(s, 4),
                  1e-12 + kQuadratureTol * ref.predicted_var)
          << "m=" << m << " s=" << s;
    }
  }
  std::printf("[ ukf ] worst relative difference to quadrature (quadratic maps): %.2e\n", worst);
}

// On a non-polynomial map the UKF is not exact, but its predicted mean is correct to a higher
// order than the EKF's (Julier and Uhlmann 2004): for f = x + dt sin x the EKF's mean f(m) misses
// E f by ~ dt sin(m) s^2 / 2, the UKF's by O(s^4). Checked at s = 0.3: at least 10x closer
// (measured 50-70x). The variances are both off at O(s^4) (printed, no order claimed).
TEST(UnscentedKalmanFilterTest, SineMapMeanIsCloserThanTheEkfs) {
  const double dt = 0.5;
  LinearModel linear = testing::Bounds(1, 1, 1, true);
  linear.initial_set = Ellipsoid(Vec::Zero(1), Mat::Identity(1, 1));
  SystemModel model(linear);
  model.dynamics = std::make_shared<testing::SineDynamics1D>(dt);
  const double qc = model.process_noise().UniformCovariance()(0, 0);
  const double chi2 = Chi2(1, 0.99);
  for (const double m : {0.7, 1.2, 2.0}) {
    const double s = 0.3;
    const GaussianQuadrature prior(m, s);
    const auto f = [&](double x) { return x + dt * std::sin(x); };
    const double mean = prior.Expect(f);
    const double var = prior.Expect([&](double x) { return (f(x) - mean) * (f(x) - mean); }) + qc;
    double err_mean[2];
    double err_var[2];
    int i = 0;
    for (const char* name : {"ukf", "ekf"}) {
      auto est = BuiltinRegistry().Create(name, model);
      est->Reset(Ellipsoid(Vec::Constant(1, m), Mat::Constant(1, 1, 3 * s * s)));
      est->Predict(Vec::Zero(1));
      err_mean[i] = std::abs(est->belief().set.center()(0) - mean);
      err_var[i] = std::abs(est->belief().set.shape()(0, 0) / chi2 - var);
      ++i;
    }
    EXPECT_LT(10 * err_mean[0], err_mean[1]) << "m=" << m;
    std::printf(
        "[ ukf ] sine map m=%.1f: |mean error| ukf %.1e ekf %.1e, |var error| ukf %.1e "
        "ekf %.1e\n",
        m, err_mean[0], err_mean[1], err_var[0], err_var[1]);
  }
}

// A point initial set (Sigma = 0, PSD but not PD) has no Cholesky factor: the LDL^T square root
// (zero) is used, the step reported kDegenerate, and the result is kf's (equal to round-off).
TEST(UnscentedKalmanFilterTest, PointInitialSetUsesTheSemidefiniteSquareRoot) {
  const auto scenario = MakeScenario("scalar", {{"initial_half_width", "0"}});
  auto ukf = BuiltinRegistry().Create("ukf", scenario->model());
  auto kf = BuiltinRegistry().Create("kf", scenario->model());
  const std::vector<double> ys = {0.7, -0.1, 0.4};
  for (int t = 0; t < static_cast<int>(ys.size()); ++t) {
    const Vec y = Vec::Constant(1, ys[static_cast<std::size_t>(t)]);
    kf->Update(y);
    EXPECT_EQ(ukf->Update(y), t == 0 ? StepStatus::kDegenerate : StepStatus::kOk) << t;
    EXPECT_LE(testing::BeliefError(ukf->belief(), kf->belief()), 1e-12) << t;
    kf->Predict(scenario->Input(t));
    EXPECT_EQ(ukf->Predict(scenario->Input(t)), t == 0 ? StepStatus::kDegenerate : StepStatus::kOk)
        << t;
    EXPECT_LE(testing::BeliefError(ukf->belief(), kf->belief()), 1e-12) << t;
  }
}

// A flat initial set in R^3 (rank 2): the first update and predict use the LDL^T square root
// (kDegenerate), and the run equals kf to the agreement tolerance of gaussian_filters_test.cc.
TEST(UnscentedKalmanFilterTest, FlatInitialSetAgreesWithKf) {
  const auto scenario = MakeScenario("random-stable", {{"state_dim", "3"}, {"obs_dim", "1"}});
  LinearModel model = scenario->model().linear;
  Mat flat = model.initial_set.shape();
  flat.col(1).setZero();
  flat.row(1).setZero();
  model.initial_set = Ellipsoid(model.initial_set.center(), flat);
  auto ukf = BuiltinRegistry().Create("ukf", model);
  auto kf = BuiltinRegistry().Create("kf", model);
  const auto noise = MakeNoiseGenerator("uniform", {});
  Rng rng = MakeRng(4, {});
  const Trajectory traj = Simulate(*scenario, *noise, {.steps = 20}, rng);
  double worst = 0;
  for (int t = 0; t < traj.steps(); ++t) {
    kf->Update(traj.observations.col(t));
    EXPECT_EQ(ukf->Update(traj.observations.col(t)),
              t == 0 ? StepStatus::kDegenerate : StepStatus::kOk)
        << t;
    worst = std::max(worst, testing::BeliefError(ukf->belief(), kf->belief()));
    kf->Predict(traj.inputs.col(t));
    EXPECT_EQ(ukf->Predict(traj.inputs.col(t)), t == 0 ? StepStatus::kDegenerate : StepStatus::kOk)
        << t;
    worst = std::max(worst, testing::BeliefError(ukf->belief(), kf->belief()));
  }
  EXPECT_LE(worst, 1e-9);
}

// q = r = 0 and a point: S = 0, so the update keeps the prediction (kDegenerate, as kf); the
// prediction still moves the centre by the dynamics.
TEST(UnscentedKalmanFilterTest, SingularInnovationCovarianceKeepsThePrediction) {
  const auto scenario =
      MakeScenario("scalar", {{"q", "0"}, {"r", "0"}, {"initial_half_width", "0"}});
  auto ukf = BuiltinRegistry().Create("ukf", scenario->model());
  const Vec before = ukf->belief().set.center();
  EXPECT_EQ(ukf->Update(Vec::Constant(1, 3.0)), StepStatus::kDegenerate);
  EXPECT_TRUE(ukf->belief().set.center() == before);
  EXPECT_EQ(ukf->belief().set.shape()(0, 0), 0.0);
  EXPECT_EQ(ukf->Predict(scenario->Input(0)), StepStatus::kDegenerate);
  const LinearModel& lin = scenario->model().linear;
  EXPECT_NEAR(ukf->belief().set.center()(0), (lin.A * before + lin.B * scenario->Input(0))(0),
              1e-15);
  EXPECT_EQ(ukf->belief().set.shape()(0, 0), 0.0);
}

// A negative centre weight can make the transformed covariance indefinite: with n = 1,
// alpha = 1, beta = 0, kappa = -0.5 (Wc_0 = -1), f = x + c x^2 at m = -1 / (2 c) (no linear part)
// the UT variance is c^2 s^4 (alpha^2 kappa + beta) = -0.5 c^2 s^4 < 0, plus a tiny Qc. The step
// must be skipped (kDegenerate) with the belief kept; with the default parameters it is fine.
// ukf's factory under a copy of its registry entry whose kappa may be negative: the declared range
// starts at 0, where n + kappa > 0 for every n; the test below needs kappa = -0.5 to make the
// transformed covariance indefinite.
const Registry& NegativeKappaRegistry() {
  static const Registry registry = [] {
    Registry r;
    EstimatorInfo info = BuiltinRegistry().Info("ukf");
    for (ParamSpec& spec : info.params) {
      if (spec.name == "kappa") spec.min = -1000;
    }
    r.Add(std::move(info));
    return r;
  }();
  return registry;
}

TEST(UnscentedKalmanFilterTest, IndefiniteTransformedCovarianceKeepsTheBelief) {
  const double c = 1.0;
  LinearModel linear = testing::Bounds(1, 1, 1, true);
  linear.process_noise = NoiseBound::MakeBox(Vec::Constant(1, 1e-6));
  linear.initial_set = Ellipsoid(Vec::Constant(1, -0.5 / c), Mat::Constant(1, 1, 0.03));
  SystemModel model(linear);
  model.dynamics = std::make_shared<testing::QuadraticDynamics1D>(c);
  EXPECT_THROW(BuiltinRegistry().Create("ukf", model, UtParams{1, 0, -0.5}.Raw()), InputError);
  auto bad = NegativeKappaRegistry().Create("ukf", model, UtParams{1, 0, -0.5}.Raw());
  const Belief before = bad->belief();
  EXPECT_EQ(bad->Predict(Vec::Zero(1)), StepStatus::kDegenerate);
  EXPECT_EQ(bad->belief().set.center(), before.set.center());
  EXPECT_EQ(bad->belief().set.shape(), before.set.shape());
  auto good = BuiltinRegistry().Create("ukf", model);
  EXPECT_EQ(good->Predict(Vec::Zero(1)), StepStatus::kOk);
  EXPECT_GT(good->belief().set.shape()(0, 0), 0.0);
}

}  // namespace
}  // namespace bb
