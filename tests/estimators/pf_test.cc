// Tests of `pf` (estimators/src/particle/): systematic resampling, the particle kernel (noise
// sampling, likelihoods), determinism for a seed, convergence of the mean to the exact posterior
// mean as particles grow (a stated statistical test), the belief sets, statuses, and the
// allocation-free steps.
#include "bb/estimators/particle/pf.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <boost/math/distributions/chi_squared.hpp>
#include <boost/math/distributions/fisher_f.hpp>
#include <cmath>
#include <memory>
#include <numbers>
#include <numeric>
#include <string>
#include <vector>

#include "bb/core/error.h"
#include "bb/core/random.h"
#include "bb/envs/noise.h"
#include "bb/envs/scenario.h"
#include "bb/envs/simulate.h"
#include "bb/estimators/particle/particle_kernel.h"
#include "bb/estimators/particle/systematic_resampling.h"
#include "bb/estimators/registry.h"
#include "support/alloc_counter.h"

namespace bb {
namespace {

// ---------------------------------------------------------------------------------------------
// Models.

// x+ = A x + B u + w, y = C x + v on R^4 with two outputs; box or ellipsoidal bounds.
LinearModel Model4(bool box) {
  LinearModel m;
  m.A.resize(4, 4);
  m.A << 0.95, 0.1, 0, 0, -0.1, 0.9, 0.05, 0, 0, 0, 0.8, 0.2, 0, 0, -0.2, 0.85;
  m.B = Mat::Zero(4, 1);
  m.B(1, 0) = 1;
  m.C = Mat::Zero(2, 4);
  m.C(0, 0) = 1;
  m.C(1, 2) = 1;
  if (box) {
    m.process_noise = NoiseBound::MakeBox(Vec::Constant(4, 0.1));
    m.observation_noise = NoiseBound::MakeBox(Vec::Constant(2, 0.2));
  } else {
    m.process_noise = NoiseBound::MakeEllipsoid(0.02 * Mat::Identity(4, 4));
    m.observation_noise = NoiseBound::MakeEllipsoid(0.04 * Mat::Identity(2, 2));
  }
  m.initial_set = Ellipsoid(Vec::Zero(4), Mat::Identity(4, 4));
  return m;
}

// A pendulum-like nonlinear map: x+ = [x1 + dt x2, x2 - dt sin(x1) + dt u].
class PendulumMap final : public SmoothMap {
 public:
  PendulumMap() : SmoothMap(2, 1, 2) {}
  void Evaluate(const VecRef& x, const VecRef& u, Eigen::Ref<Vec> out) const override {
    out(0) = x(0) + kDt * x(1);
    out(1) = x(1) - kDt * std::sin(x(0)) + kDt * u(0);
  }
  void Jacobian(const VecRef& x, const VecRef&, Eigen::Ref<Mat> jac) const override {
    jac << 1, kDt, -kDt * std::cos(x(0)), 1;
  }
  void HessianBound(const VecRef&, const VecRef&, const VecRef&,
                    Eigen::Ref<Mat> bound) const override {
    bound.setZero();
    bound(2, 0) = kDt;  // |d^2 f_2 / dx1^2| = dt |sin x1| <= dt
  }

 private:
  static constexpr double kDt = 0.1;
};

SystemModel PendulumModel() {
  LinearModel lin;
  lin.A = Mat::Identity(2, 2);
  lin.B = Mat::Zero(2, 1);
  lin.C = Mat::Zero(1, 2);
  lin.C(0, 0) = 1;
  lin.process_noise = NoiseBound::MakeBox(Eigen::Vector2d(0.005, 0.05));
  lin.observation_noise = NoiseBound::MakeBox(Vec::Constant(1, 0.05));
  lin.initial_set =
      Ellipsoid(Eigen::Vector2d(0.5, 0), Mat(Eigen::Vector2d(0.04, 0.04).asDiagonal()));
  SystemModel model(lin);
  model.dynamics = std::make_shared<PendulumMap>();
  return model;
}

std::unique_ptr<ParticleFilter> MakePf(const SystemModel& model, PfOptions options) {
  return std::make_unique<ParticleFilter>(model, options);
}

// Steps the filter along a trajectory; calls check() after every Update/UpdateMissing and
// Predict.
template <typename Check>
void RunTrajectory(Estimator& e, const Trajectory& t, Check check) {
  for (int k = 0; k < t.inputs.cols(); ++k) {
    if (t.observed[static_cast<std::size_t>(k)] != 0) {
      e.Update(t.observations.col(k));
    } else {
      e.UpdateMissing();
    }
    check(k, false);
    e.Predict(t.inputs.col(k));
    check(k, true);
  }
}

// ---------------------------------------------------------------------------------------------
// Systematic resampling.

TEST(SystematicResampleTest, CountsAreFloorOrCeilOfTheExpectedCounts) {
  Rng rng = MakeRng(1, {});
  for (int trial = 0; trial < 200; ++trial) {
    const int n = 1 + static_cast<int>(Uniform(rng, 0, 50));
    const int k = trial % 3 == 0 ? n : 1 + static_cast<int>(Uniform(rng, 0, 200));
    std::vector<double> w(static_cast<std::size_t>(n));
    for (double& x : w) {
      const double draw = Uniform(rng, 0, 1);
      x = draw < 0.2 ? 0.0 : std::pow(draw, 4);  // zeros and a wide spread of weights
    }
    w[static_cast<std::size_t>(Uniform(rng, 0, n))] += 1e-3;  // at least one positive
    const double total = std::accumulate(w.begin(), w.end(), 0.0);
    std::vector<int> idx(static_cast<std::size_t>(k));
    const double offset = Uniform(rng, 0, 1);
    SystematicResample(w, offset, idx);
    std::vector<int> count(static_cast<std::size_t>(n), 0);
    for (std::size_t j = 0; j < idx.size(); ++j) {
      ASSERT_GE(idx[j], 0);
      ASSERT_LT(idx[j], n);
      if (j > 0) {
        ASSERT_GE(idx[j], idx[j - 1]);  // in increasing order
      }
      ++count[static_cast<std::size_t>(idx[j])];
    }
    for (int i = 0; i < n; ++i) {
      const double expected = k * w[static_cast<std::size_t>(i)] / total;
      const int c = count[static_cast<std::size_t>(i)];
      if (w[static_cast<std::size_t>(i)] == 0) {
        EXPECT_EQ(c, 0) << "a zero-weight particle was drawn";
        continue;
      }
      // floor / ceil of the expected count; 1e-9 absorbs the round-off of the cumulative sums.
      EXPECT_GE(c, std::floor(expected - 1e-9)) << "trial " << trial << " i " << i;
      EXPECT_LE(c, std::ceil(expected + 1e-9)) << "trial " << trial << " i " << i;
    }
  }
}

TEST(SystematicResampleTest, MeanCountOverTheOffsetIsTheExpectedCount) {
  // Averaging over an even grid of J offsets integrates the count over U[0, 1) to within 1 / J.
  const std::vector<double> w = {0.05, 0.0, 0.4, 0.123, 0.3, 0.127};
  const int k = 7;
  const int grid = 1000;
  std::vector<double> mean(w.size(), 0);
  std::vector<int> idx(k);
  for (int j = 0; j < grid; ++j) {
    SystematicResample(w, (j + 0.5) / grid, idx);
    for (int i : idx) mean[static_cast<std::size_t>(i)] += 1.0 / grid;
  }
  for (std::size_t i = 0; i < w.size(); ++i) EXPECT_NEAR(mean[i], k * w[i], 2.0 / grid) << i;
}

TEST(SystematicResampleTest, MisuseThrows) {
  std::vector<int> idx(3);
  const std::vector<double> w = {0.5, 0.5};
  EXPECT_THROW(SystematicResample(w, 1.0, idx), std::invalid_argument);
  EXPECT_THROW(SystematicResample(w, -0.1, idx), std::invalid_argument);
  EXPECT_THROW(SystematicResample({}, 0.5, idx), std::invalid_argument);
  std::vector<int> none;
  EXPECT_THROW(SystematicResample(w, 0.5, none), std::invalid_argument);
}

// ---------------------------------------------------------------------------------------------
// The kernel.

TEST(ParticleKernelTest, ProcessNoiseIsUniformInsideItsBound) {
  // f = 0, so Propagate returns the noise sample itself.
  for (int kind = 0; kind < 3; ++kind) {
    LinearModel m = Model4(kind == 0);
    m.A.setZero();
    if (kind == 2) {  // a singular (flat) ellipsoid: rank 2 in R^4
      Mat f = Mat::Zero(4, 2);
      f << 0.3, 0, 0.1, 0.2, 0, 0.1, -0.2, 0.05;
      m.process_noise = NoiseBound::MakeEllipsoid(f * f.transpose());
    }
    ParticleKernel kernel(m, PfLikelihood::kBounded);
    Rng rng = MakeRng(2, {static_cast<std::uint64_t>(kind)});
    const int samples = 20000;
    Vec out(4);
    Vec mean = Vec::Zero(4);
    Mat second = Mat::Zero(4, 4);
    double max_gauge = 0;
    const Ellipsoid bound_set(Vec::Zero(4), m.process_noise.is_box()
                                                ? Mat(Mat::Identity(4, 4))
                                                : m.process_noise.ellipsoid_shape());
    for (int s = 0; s < samples; ++s) {
      kernel.Propagate(Vec::Zero(4), Vec::Zero(1), rng, out);
      const double g =
          m.process_noise.is_box() ? m.process_noise.Gauge(out) : bound_set.NormalizedDistance(out);
      ASSERT_LE(g, 1 + kContainmentTol) << "kind " << kind;
      max_gauge = std::max(max_gauge, g);
      mean += out / samples;
      second += out * out.transpose() / samples;
    }
    // It fills the bound (uniform: P(gauge > 0.99) is >= 1 - 0.99^4 per sample) ...
    EXPECT_GT(max_gauge, 0.99) << kind;
    // ... with the uniform distribution's moments: mean 0 and covariance UniformCovariance()
    // (rank-2 ellipsoid: Q / (2 + 2)). Standard errors are ~sigma / sqrt(20000) < 1% of sigma;
    // 5 % of the largest variance is > 5 standard errors.
    const Mat expected = kind == 2 ? Mat(m.process_noise.ellipsoid_shape() / 4.0)
                                   : m.process_noise.UniformCovariance();
    const double scale = expected.diagonal().maxCoeff();
    EXPECT_LT(mean.norm(), 0.05 * std::sqrt(scale)) << kind;
    EXPECT_LT((second - expected).cwiseAbs().maxCoeff(), 0.05 * scale) << kind;
  }
}

TEST(ParticleKernelTest, LikelihoodsMatchTheirDefinitions) {
  Rng rng = MakeRng(3, {});
  for (bool box : {true, false}) {
    const LinearModel m = Model4(box);
    ParticleKernel bounded(m, PfLikelihood::kBounded, 1e-3);
    ParticleKernel gaussian(m, PfLikelihood::kGaussian);
    const Mat rc_inv = m.observation_noise.UniformCovariance().inverse();
    for (int s = 0; s < 200; ++s) {
      Vec x(4);
      for (int i = 0; i < 4; ++i) x(i) = Uniform(rng, -1, 1);
      Vec v(2);
      for (int i = 0; i < 2; ++i) v(i) = Uniform(rng, -0.6, 0.6);
      const Vec y = m.C * x + v;
      const double g = m.observation_noise.Gauge(v);
      const double lb = bounded.LogLikelihood(x, y);
      if (g <= 1) {
        EXPECT_EQ(lb, 0.0);
      } else {
        EXPECT_NEAR(lb, std::log(1e-3) - 0.5 * (g * g - 1), 1e-9 * std::abs(lb));
      }
      const double lg = gaussian.LogLikelihood(x, y);
      // Fixed-size arithmetic (GCC 12 warns falsely on dynamic 2-vectors here).
      const Eigen::Vector2d v2 = v;
      const Eigen::Matrix2d r2 = rc_inv;
      const double expected = -0.5 * v2.dot(r2 * v2);
      EXPECT_NEAR(lg, expected, 1e-9 * (1 + std::abs(lg)));
    }
  }
}

TEST(ParticleKernelTest, PropagateAndWeighIsPropagateThenLogLikelihood) {
  const LinearModel m = Model4(true);
  ParticleKernel a(m, PfLikelihood::kBounded);
  ParticleKernel b(m, PfLikelihood::kBounded);
  Rng ra = MakeRng(4, {});
  Rng rb = MakeRng(4, {});
  const Vec x = Vec::Constant(4, 0.3);
  const Vec u = Vec::Constant(1, -0.2);
  const Vec y = Vec::Constant(2, 0.25);
  Vec xa(4), xb(4);
  const double la = PropagateAndWeigh(a, x, u, y, ra, xa);
  b.Propagate(x, u, rb, xb);
  EXPECT_EQ(xa, xb);
  EXPECT_EQ(la, b.LogLikelihood(xb, y));
}

// ---------------------------------------------------------------------------------------------
// Determinism.

TEST(ParticleFilterTest, RunsAreBitIdenticalForASeedAndDifferAcrossSeeds) {
  const auto scenario = MakeScenario("random-stable", {{"state_dim", "4"}});
  const SystemModel& model = scenario->model();
  auto noise = MakeNoiseGenerator("uniform", {});
  Rng rng = MakeRng(5, {});
  const Trajectory t = Simulate(*scenario, *noise, {.steps = 30, .missing_probability = 0.2}, rng);
  for (PfBelief belief : {PfBelief::kCovariance, PfBelief::kMvee}) {
    PfOptions options{.particles = 300, .roughening = 0.2, .belief = belief, .seed = 17};
    auto run = [&](Estimator& e) {
      std::vector<Mat> shapes;
      e.Reset(model.initial_set());
      RunTrajectory(e, t, [&](int, bool) {
        shapes.push_back(e.belief().set.shape());
        shapes.push_back(e.belief().set.center());
      });
      return shapes;
    };
    auto a = MakePf(model, options);
    const auto first = run(*a);
    const Mat particles_first = a->particles();
    const auto second = run(*a);  // Reset restarts the stream
    EXPECT_EQ(first, second);
    EXPECT_EQ(particles_first, a->particles());

    auto b = MakePf(model, options);  // a fresh instance, same seed
    EXPECT_EQ(run(*b), first);

    options.seed = 18;
    auto c = MakePf(model, options);
    const auto other = run(*c);
    EXPECT_NE(other, first);

    // SetSeed(17) on the seed-18 instance gives the seed-17 run: the runner's hook is honoured.
    c->SetSeed(17);
    EXPECT_EQ(run(*c), first);
  }
}

TEST(ParticleFilterTest, RegistryParametersReachTheFilter) {
  const LinearModel m = Model4(true);
  auto e = BuiltinRegistry().Create("pf", m, {{"particles", "123"}, {"seed", "9"}});
  const auto& pf = dynamic_cast<const ParticleFilter&>(*e);
  EXPECT_EQ(pf.particles().cols(), 123);
  EXPECT_EQ(pf.options().seed, 9u);
  EXPECT_EQ(pf.options().likelihood, PfLikelihood::kGaussian);
  EXPECT_TRUE(BuiltinRegistry().Info("pf").accepts_nonlinear);
  EXPECT_EQ(BuiltinRegistry().Info("pf").guarantee, Guarantee::kConfidence);
  EXPECT_THROW(BuiltinRegistry().Create("pf", m, {{"particles", "0"}}), InputError);
  EXPECT_THROW(BuiltinRegistry().Create("pf", m, {{"likelihood", "uniform"}}), InputError);
  EXPECT_THROW(ParticleFilter(m, PfOptions{.resample_threshold = 1.5}), std::invalid_argument);
  EXPECT_THROW(ParticleFilter(m, PfOptions{.confidence = 1}), std::invalid_argument);
}

// ---------------------------------------------------------------------------------------------
// Convergence to the exact posterior mean: a stated statistical test.
//
// Model (the filter's own): x_{t+1} = x_t + B u_t + w_t in R^2, y = x + v, x_0 = c exactly, w and
// v uniform in the SAME box |.|_i <= q_i. Four predictions, then one update: the prior of each
// coordinate is c_i + (B u)_i + a sum of four iid U(-q_i, q_i), the observation adds a fifth, so
// by exchangeability E[x | y] = prior mean + (4/5)(y - prior mean), which is linear in y and hence
// exactly the Kalman mean of the moment-matched model (prior variance 4 q^2 / 3, noise q^2 / 3,
// gain 4/5). The bounded likelihood with floor 0 is this model's exact likelihood, so the filter's
// mean converges to the Kalman mean; its Monte Carlo error has variance ~ V / N.
//
// Statistic: D_N = mean over K trials of |pf mean - kf mean|^2 at N = 100, 1000, 10000 (one
// particle stream per N and trial, the same trajectories). Hypothesis: D_N = V / N up to
// chi-square fluctuations, with the Satterthwaite effective degrees of freedom nu_N = 2 K D_N^2 /
// var_trials(squared error) (the trials differ in difficulty, so nu_N < K). Then D_N / D_10N is
// 10 F with F ~ F(nu_N, nu_10N), and the test requires each of the two ratios inside
// 10 [F_0.005, F_0.995] (a 1 % two-sided test per ratio). A biased mean (a wrong likelihood, a
// biased resampler) makes D_N level off at the squared bias and fails the second ratio; an error
// that shrinks like 1 / sqrt(N) (ratio 3.2) or not at all (ratio 1) fails both.
//
// Trials whose observation is extreme (|y_i - prior mean_i| > 1.5 q_i) are redrawn: conditioning
// on y leaves E[x | y] equal to the Kalman mean, and it keeps at least ~10 % of the prior's mass
// consistent with y, so even 100 particles always keep a consistent one (the bounded likelihood
// with floor 0 would otherwise leave no weight at all, about once in 10^4 trials).

double FQuantile(double dof1, double dof2, double p) {
  return boost::math::quantile(boost::math::fisher_f(dof1, dof2), p);
}

// errors: K x 3, the squared error per trial at N = 100, 1000, 10000.
void ExpectOneOverN(const Mat& errors, const std::string& what) {
  const double k = static_cast<double>(errors.rows());
  Eigen::RowVector3d d = errors.colwise().mean();
  Eigen::RowVector3d dof;
  for (int j = 0; j < 3; ++j) {
    // Satterthwaite: D_N is a mean of K heterogeneous squared errors; matching its first two
    // moments to a scaled chi-square gives dof = 2 K D^2 / var(s).
    const double var = (errors.col(j).array() - d(j)).square().sum() / (k - 1);
    dof(j) = 2 * k * d(j) * d(j) / var;
  }
  for (int j = 0; j < 2; ++j) {
    const double ratio = d(j) / d(j + 1);
    const double lo = 10 * FQuantile(dof(j), dof(j + 1), 0.005);
    const double hi = 10 * FQuantile(dof(j), dof(j + 1), 0.995);
    const std::string pair = j == 0 ? "D100/D1000" : "D1000/D10000";
    ::testing::Test::RecordProperty(what + "_" + pair, std::to_string(ratio));
    std::printf("[ pf ] %s: %s = %.4g / %.4g = %.2f (dof %.0f, %.0f; band [%.2f, %.2f])\n",
                what.c_str(), pair.c_str(), d(j), d(j + 1), ratio, dof(j), dof(j + 1), lo, hi);
    EXPECT_GT(ratio, lo) << what << " " << pair;
    EXPECT_LT(ratio, hi) << what << " " << pair;
  }
}

TEST(ParticleFilterConvergenceTest, MeanApproachesTheKalmanMeanLikeOneOverN) {
  LinearModel m;
  m.A = Mat::Identity(2, 2);
  m.B = Eigen::Vector2d(1.0, 0.5);
  m.C = Mat::Identity(2, 2);
  const Vec q = Eigen::Vector2d(0.5, 2.0);
  m.process_noise = NoiseBound::MakeBox(q);
  m.observation_noise = NoiseBound::MakeBox(q);
  const Vec c = Eigen::Vector2d(1.0, -3.0);
  m.initial_set = Ellipsoid(c, Mat::Zero(2, 2));
  constexpr int kTrials = 100;
  constexpr int kPredictions = 4;
  const std::vector<int> counts = {100, 1000, 10000};
  auto kf = BuiltinRegistry().Create("kf", m);
  std::vector<std::unique_ptr<ParticleFilter>> pfs;
  for (int n : counts) {
    pfs.push_back(MakePf(
        m, {.particles = n, .likelihood = PfLikelihood::kBounded, .floor = 0, .roughening = 0}));
  }
  Rng truth_rng = MakeRng(6, {});
  Mat errors(kTrials, 3);
  for (int trial = 0; trial < kTrials; ++trial) {
    Vec x = c;
    std::vector<Vec> inputs;
    for (int t = 0; t < kPredictions; ++t) {
      inputs.push_back(Vec::Constant(1, std::sin(0.7 * t + trial)));
      x = x + m.B * inputs.back();
      for (int i = 0; i < 2; ++i) x(i) += Uniform(truth_rng, -q(i), q(i));
    }
    Vec y = x;
    for (int i = 0; i < 2; ++i) y(i) += Uniform(truth_rng, -q(i), q(i));
    Vec prior_mean = c;
    for (const Vec& u : inputs) prior_mean += m.B * u;
    if (((y - prior_mean).cwiseAbs().array() > 1.5 * q.array()).any()) {
      --trial;  // redraw (see above)
      continue;
    }
    kf->Reset(m.initial_set);
    for (const Vec& u : inputs) {
      kf->UpdateMissing();
      kf->Predict(u);
    }
    ASSERT_EQ(kf->Update(y), StepStatus::kOk);
    for (std::size_t j = 0; j < counts.size(); ++j) {
      ParticleFilter& pf = *pfs[j];
      pf.SetSeed(1000003ULL * static_cast<std::uint64_t>(trial) + j);
      pf.Reset(m.initial_set);
      for (const Vec& u : inputs) {
        pf.UpdateMissing();
        pf.Predict(u);
      }
      ASSERT_EQ(pf.Update(y), StepStatus::kOk) << "trial " << trial << " N " << counts[j];
      errors(trial, static_cast<Eigen::Index>(j)) =
          (pf.belief().set.center() - kf->belief().set.center()).squaredNorm();
    }
  }
  ExpectOneOverN(errors, "bounded_vs_kf");
}

// The same test for the gaussian likelihood, against the exact posterior mean of the filter's own
// model by quadrature: scalar x_0 = c, three predictions with U(-q, q) noise (prior c + Irwin-Hall
// sum of three uniforms, standard deviation q), then y with the Gaussian likelihood N(0, r^2 / 3).
// That posterior is not Gaussian, so its mean is not the Kalman mean: the exact mean is the
// target here.
double IrwinHallDensity(int k, double s) {  // density of a sum of k U(0, 1)
  if (s <= 0 || s >= k) return 0;
  double sum = 0;
  double factorial = 1;
  for (int i = 2; i < k; ++i) factorial *= i;
  double binom = 1;
  for (int j = 0; j <= static_cast<int>(std::floor(s)); ++j) {
    sum += (j % 2 == 0 ? 1 : -1) * binom * std::pow(s - j, k - 1);
    binom = binom * (k - j) / (j + 1);
  }
  return sum / factorial;
}

double ExactPosteriorMean(double prior_center, double q, int k, double y, double r) {
  // Simpson's rule on the prior's support [c - k q, c + k q]; the integrand is C^(k-2) with kinks
  // at the knots, and 2e4 panels put the error far below the Monte Carlo error at N = 10000.
  const int panels = 20000;
  const double a = prior_center - k * q;
  const double h = 2 * k * q / panels;
  const double var = r * r / 3;
  double num = 0;
  double den = 0;
  for (int i = 0; i <= panels; ++i) {
    const double x = a + i * h;
    const double s = (x - a) / (2 * q);  // sum of k U(0, 1)
    const double wgt = (i == 0 || i == panels) ? 1 : (i % 2 == 1 ? 4 : 2);
    const double f = IrwinHallDensity(k, s) * std::exp(-0.5 * (y - x) * (y - x) / var);
    num += wgt * x * f;
    den += wgt * f;
  }
  return num / den;
}

TEST(ParticleFilterConvergenceTest, GaussianLikelihoodMeanApproachesTheExactPosteriorMean) {
  LinearModel m;
  m.A = Mat::Identity(1, 1);
  m.B = Mat::Ones(1, 1);
  m.C = Mat::Identity(1, 1);
  const double q = 1.0;
  const double r = 0.8;
  m.process_noise = NoiseBound::MakeBox(Vec::Constant(1, q));
  m.observation_noise = NoiseBound::MakeBox(Vec::Constant(1, r));
  const double c = 0.5;
  m.initial_set = Ellipsoid(Vec::Constant(1, c), Mat::Zero(1, 1));
  constexpr int kTrials = 100;
  constexpr int kPredictions = 3;
  const std::vector<int> counts = {100, 1000, 10000};
  std::vector<std::unique_ptr<ParticleFilter>> pfs;
  for (int n : counts) pfs.push_back(MakePf(m, {.particles = n, .roughening = 0}));
  Rng truth_rng = MakeRng(7, {});
  Mat errors(kTrials, 3);
  for (int trial = 0; trial < kTrials; ++trial) {
    double x = c;
    double shift = 0;
    std::vector<Vec> inputs;
    for (int t = 0; t < kPredictions; ++t) {
      inputs.push_back(Vec::Constant(1, 0.3 * std::cos(t + trial)));
      shift += inputs.back()(0);
      x += inputs.back()(0) + Uniform(truth_rng, -q, q);
    }
    const double y = x + Uniform(truth_rng, -r, r);
    // As above: redraw extreme observations (beyond 1.5 prior standard deviations), where few
    // particles carry the weight; this evens out the trials' Monte Carlo variance.
    if (std::abs(y - (c + shift)) > 1.5 * q) {
      --trial;
      continue;
    }
    const double exact = ExactPosteriorMean(c + shift, q, kPredictions, y, r);
    for (std::size_t j = 0; j < counts.size(); ++j) {
      ParticleFilter& pf = *pfs[j];
      pf.SetSeed(7000001ULL * static_cast<std::uint64_t>(trial) + j);
      pf.Reset(m.initial_set);
      for (const Vec& u : inputs) {
        pf.UpdateMissing();
        pf.Predict(u);
      }
      ASSERT_EQ(pf.Update(Vec::Constant(1, y)), StepStatus::kOk);
      const double e = pf.belief().set.center()(0) - exact;
      errors(trial, static_cast<Eigen::Index>(j)) = e * e;
    }
  }
  ExpectOneOverN(errors, "gaussian_vs_exact");
}

// ---------------------------------------------------------------------------------------------
// Belief sets.

TEST(ParticleFilterTest, MveeBeliefContainsEveryParticle) {
  const auto scenario = MakeScenario("random-stable", {{"state_dim", "4"}});
  auto noise = MakeNoiseGenerator("uniform", {});
  Rng rng = MakeRng(8, {});
  const Trajectory t = Simulate(*scenario, *noise, {.steps = 25, .missing_probability = 0.2}, rng);
  const SystemModel pendulum = PendulumModel();
  Rng prng = MakeRng(9, {});
  // The pendulum's truth, simulated by hand.
  Trajectory tp = t;
  tp.inputs = Mat::Zero(1, 25);
  tp.observations = Mat::Zero(1, 25);
  {
    Vec x = SampleInitialState(pendulum.initial_set(), false, prng);
    Vec next(2), y(1);
    for (int k = 0; k < 25; ++k) {
      tp.inputs(0, k) = 0.2 * std::sin(0.3 * k);
      pendulum.Observe(x, y);
      tp.observations(0, k) = y(0) + Uniform(prng, -0.05, 0.05);
      pendulum.Propagate(x, tp.inputs.col(k), next);
      x = next + Eigen::Vector2d(Uniform(prng, -0.005, 0.005), Uniform(prng, -0.05, 0.05));
    }
  }
  for (int which = 0; which < 2; ++which) {
    const SystemModel& model = which == 0 ? scenario->model() : pendulum;
    const Trajectory& traj = which == 0 ? t : tp;
    for (int n : {10, 500}) {
      auto pf = MakePf(model, {.particles = n, .roughening = 0.2, .belief = PfBelief::kMvee});
      EXPECT_EQ(pf->belief().guarantee, Guarantee::kConfidence);
      const double dim = model.state_dim();
      EXPECT_DOUBLE_EQ(pf->belief().level, std::max(0.0, 1 - dim * (dim + 3) / (2 * (n + 1.0))));
      int checked = 0;
      auto check = [&](int k, bool predicted) {
        const Ellipsoid& set = pf->belief().set;
        double farthest = 0;
        for (int i = 0; i < pf->particles().cols(); ++i) {
          const double d = set.NormalizedDistance(pf->particles().col(i));
          ASSERT_LE(d, 1 + kContainmentTol)
              << "model " << which << " N " << n << " step " << k << " predicted " << predicted;
          farthest = std::max(farthest, d);
        }
        // The scaling is exact: some particle is on the boundary (unless resampling left a
        // single distinct particle: then the set is that point).
        if (pf->mvee_report().rank > 0) {
          EXPECT_GT(farthest, 1 - 1e-6);
        }
        ++checked;
      };
      pf->Reset(model.initial_set());
      check(-1, false);
      RunTrajectory(*pf, traj, check);
      EXPECT_EQ(checked, 51);
    }
  }
}

// Containment rate of the covariance belief under uniform noise: over 24 trials x 60 steps on
// random-stable (n = 4) and constant-velocity, with progressive correction on (it is off by
// default). Measured at this seed: 0.9993 and 0.9986; without progressive correction
// constant-velocity falls to about 0.92 (the first update keeps a few particles and the set
// under-covers for ~20 steps, docs/estimators/pf.md). The floor 0.97 sits between the two; without
// the chi-square scaling (chi2_4(0.99) = 13.3, semi-axes 3.6x too small) the rate falls to about
// 0.3.
TEST(ParticleFilterTest, CovarianceBeliefContainmentRateUnderUniformNoise) {
  for (const std::string name : {"random-stable", "constant-velocity"}) {
    const auto scenario =
        MakeScenario(name, name == "random-stable" ? RawParams{{"state_dim", "4"}} : RawParams{});
    const SystemModel& model = scenario->model();
    auto noise = MakeNoiseGenerator("uniform", {});
    auto pf = BuiltinRegistry().Create("pf", model, {{"progressive", "true"}});
    int inside = 0, total = 0;
    for (int trial = 0; trial < 24; ++trial) {
      Rng rng = MakeRng(10, {StableHash(name), static_cast<std::uint64_t>(trial)});
      const Trajectory t =
          Simulate(*scenario, *noise, {.steps = 60, .missing_probability = 0.1}, rng);
      pf->SetSeed(static_cast<std::uint64_t>(trial));
      pf->Reset(model.initial_set());
      RunTrajectory(*pf, t, [&](int k, bool predicted) {
        if (predicted) return;
        inside += pf->belief().set.Contains(t.states.col(k)) ? 1 : 0;
        ++total;
      });
    }
    const double rate = static_cast<double>(inside) / total;
    ::testing::Test::RecordProperty(name + "_containment_rate", std::to_string(rate));
    std::printf("[ pf ] %s: covariance belief containment %.4f over %d steps\n", name.c_str(), rate,
                total);
    EXPECT_GT(rate, 0.97) << name;
  }
}

// ---------------------------------------------------------------------------------------------
// Statuses and resampling.

TEST(ParticleFilterTest, InconsistentDataAreFlaggedAndTheFilterKeepsGoing) {
  const LinearModel m = Model4(true);
  auto pf = MakePf(m, {.particles = 500, .likelihood = PfLikelihood::kBounded});
  // An observation far outside anything the model allows.
  EXPECT_EQ(pf->Update(Vec::Constant(2, 50.0)), StepStatus::kInconsistent);
  EXPECT_TRUE(pf->belief().set.center().allFinite());
  EXPECT_TRUE(IsSymmetricPsd(pf->belief().set.shape()));
  // The floored weights favour the particles nearest the data (the mean moves towards them).
  EXPECT_GT(pf->belief().set.center()(0), 0.1);
  EXPECT_GT(pf->belief().set.center()(2), 0.1);
  // Data from a consistent trajectory again: the filter recovers.
  pf->Reset(m.initial_set);
  Rng rng = MakeRng(11, {});
  Vec x = Vec::Zero(4);
  int last_inconsistent = -1;
  for (int k = 0; k < 40; ++k) {
    Vec y = m.C * x;
    for (int i = 0; i < 2; ++i) y(i) += Uniform(rng, -0.2, 0.2);
    if (k == 5) y = Vec::Constant(2, 5.0);  // one outlier
    if (pf->Update(y) == StepStatus::kInconsistent) last_inconsistent = k;
    pf->Predict(Vec::Zero(1));
    x = m.A * x;
    for (int i = 0; i < 4; ++i) x(i) += Uniform(rng, -0.1, 0.1);
  }
  EXPECT_GE(last_inconsistent, 5);
  EXPECT_LT(last_inconsistent, 30) << "the filter did not recover from the outlier";
  // The gaussian likelihood never reports an inconsistency.
  auto g = MakePf(m, {.particles = 200});
  EXPECT_EQ(g->Update(Vec::Constant(2, 50.0)), StepStatus::kOk);
}

TEST(ParticleFilterTest, ZeroFloorWithNoConsistentParticleIsDegenerate) {
  const LinearModel m = Model4(true);
  auto pf = MakePf(m, {.particles = 200, .likelihood = PfLikelihood::kBounded, .floor = 0});
  const Vec before = pf->weights();
  EXPECT_EQ(pf->Update(Vec::Constant(2, 50.0)), StepStatus::kDegenerate);
  EXPECT_EQ(pf->weights(), before);
  EXPECT_TRUE(pf->belief().set.center().allFinite());
}

TEST(ParticleFilterTest, ResamplesExactlyWhenTheEffectiveSampleSizeIsLow) {
  const LinearModel m = Model4(true);
  const Vec y = Eigen::Vector2d(0.3, -0.2);
  for (double threshold : {0.0, 0.5, 1.0}) {
    auto pf = MakePf(m, {.particles = 400, .resample_threshold = threshold, .progressive = false});
    for (int k = 0; k < 10; ++k) {
      pf->Update(y);
      const double ess = pf->effective_sample_size();
      EXPECT_EQ(pf->resampled(), ess < threshold * 400) << threshold << " " << k;
      if (pf->resampled()) {
        EXPECT_TRUE((pf->weights().array() == 1.0 / 400).all());
      }
      EXPECT_NEAR(pf->weights().sum(), 1, 1e-12);
      pf->Predict(Vec::Zero(1));
    }
  }
}

// With progressive correction, every stage keeps ESS >= threshold N, so the update ends with
// ESS >= threshold N unless the stage cap was reached; it resamples exactly when a stage ran or
// the final ESS is low; and it never runs at thresholds 0 and 1 (no stage could keep ESS >= N).
TEST(ParticleFilterTest, ProgressiveCorrectionStagesKeepTheEffectiveSampleSize) {
  const LinearModel m = Model4(true);
  const Vec y = Eigen::Vector2d(0.3, -0.2);
  int staged_updates = 0;
  for (double threshold : {0.0, 0.3, 0.5, 0.8, 1.0}) {
    auto pf = MakePf(m, {.particles = 400, .resample_threshold = threshold, .progressive = true});
    for (int k = 0; k < 10; ++k) {
      pf->Update(y);
      const int stages = pf->correction_stages();
      const double ess = pf->effective_sample_size();
      SCOPED_TRACE(::testing::Message() << threshold << " " << k);
      EXPECT_LE(stages, kPfMaxStages);
      if (threshold == 0.0 || threshold == 1.0) {
        EXPECT_EQ(stages, 0);
      }
      if (threshold > 0 && threshold < 1 && stages < kPfMaxStages) {
        EXPECT_GE(ess, threshold * 400 * (1 - 1e-12));
      }
      EXPECT_EQ(pf->resampled(), stages > 0 || ess < threshold * 400);
      EXPECT_NEAR(pf->weights().sum(), 1, 1e-12);
      staged_updates += stages > 0 ? 1 : 0;
      pf->Predict(Vec::Zero(1));
    }
  }
  // The first update on the unit ball against a 0.2-wide box keeps few particles: stages run.
  EXPECT_GT(staged_updates, 0);
}

// Progressive correction keeps the first update's covariance belief consistent when the
// likelihood is much narrower than the prior: constant-velocity (x_0 uniform in
// E(0, diag(1, 1, 1/4, 1/4)), position observed) with x_0 drawn from the initial set and
// y = position + N(0, s^2 I), s = 0.1 / sqrt(3): exactly the filter's own model with the gaussian
// likelihood. For the exact posterior mean m and covariance S, E[(x - m)^T S^-1 (x - m)] = n = 4
// whatever the posterior's shape; a belief from a few effective particles is too small and its
// NEES too large. Over K = 200 trials the average NEES must lie in the two-sided 1 % band of
// chi2(K n) / K ([3.50, 4.54]); the posterior is lighter-tailed than a Gaussian (uniform
// velocity), so the band is conservative. The single-stage update keeps a median of 18 of 1000
// particles (ESS) and fails it (measured: see the printout).
TEST(ParticleFilterConvergenceTest, ProgressiveCorrectionKeepsTheFirstUpdateConsistent) {
  const auto scenario = MakeScenario("constant-velocity", {});
  const SystemModel& model = scenario->model();
  const int n = model.state_dim();
  const double s = 0.1 / std::sqrt(3.0);
  constexpr int kTrials = 200;
  const double chi2 = boost::math::quantile(boost::math::chi_squared(n), 0.99);
  const boost::math::chi_squared sum_dist(kTrials * n);
  const double low = boost::math::quantile(sum_dist, 0.005) / kTrials;
  const double high = boost::math::quantile(sum_dist, 0.995) / kTrials;
  for (const bool progressive : {true, false}) {
    auto pf =
        BuiltinRegistry().Create("pf", model, {{"progressive", progressive ? "true" : "false"}});
    Rng rng = MakeRng(11, {});
    double anees = 0;
    for (int trial = 0; trial < kTrials; ++trial) {
      const Ellipsoid& x0_set = model.initial_set();
      // The shape is diagonal: its entrywise square root is its square root.
      const Vec x = x0_set.center() + x0_set.shape().cwiseSqrt() * UniformInBall(rng, n);
      const Vec y = x.head(2) + s * Eigen::Vector2d(StandardNormal(rng), StandardNormal(rng));
      pf->SetSeed(static_cast<std::uint64_t>(trial));
      pf->Reset(x0_set);
      ASSERT_EQ(pf->Update(y), StepStatus::kOk);
      const Mat cov = pf->belief().set.shape() / chi2;
      const Vec d = x - pf->belief().set.center();
      anees += d.dot(cov.ldlt().solve(d)) / kTrials;
    }
    ::testing::Test::RecordProperty(progressive ? "anees_staged" : "anees_single",
                                    std::to_string(anees));
    std::printf("[ pf ] first-update ANEES, progressive %d: %.3f (band [%.3f, %.3f])\n",
                progressive ? 1 : 0, anees, low, high);
    if (progressive) {
      EXPECT_GE(anees, low);
      EXPECT_LE(anees, high);
    }
  }
}

TEST(ParticleFilterTest, InitialParticlesAreUniformInTheInitialSet) {
  LinearModel m = Model4(true);
  Mat f(4, 4);
  f << 1, 0.2, 0, 0, 0, 0.5, 0.1, 0, 0, 0, 0.3, 0, 0.1, 0, 0, 2;
  m.initial_set = Ellipsoid(Eigen::Vector4d(1, -2, 3, 0.5), f * f.transpose());
  auto pf = MakePf(m, {.particles = 20000});
  const Mat& p = pf->particles();
  for (int i = 0; i < p.cols(); ++i) ASSERT_TRUE(m.initial_set.Contains(p.col(i))) << i;
  // Uniform in an ellipsoid of R^4: mean c, covariance P0 / (n + 2).
  const Vec mean = p.rowwise().mean();
  const Mat centered = p.colwise() - mean;
  const Mat cov = centered * centered.transpose() / p.cols();
  const Mat expected = m.initial_set.shape() / 6.0;
  EXPECT_LT((mean - m.initial_set.center()).norm(), 0.05);
  EXPECT_LT((cov - expected).cwiseAbs().maxCoeff(), 0.05 * expected.diagonal().maxCoeff());
}

TEST(ParticleFilterTest, NonlinearModelIsTracked) {
  const SystemModel model = PendulumModel();
  auto pf = BuiltinRegistry().Create("pf", model, {{"particles", "500"}, {"roughening", "0.2"}});
  Rng rng = MakeRng(12, {});
  Vec x = model.initial_set().center();
  Vec next(2), y(1);
  double error_sq = 0;
  for (int k = 0; k < 50; ++k) {
    model.Observe(x, y);
    y(0) += Uniform(rng, -0.05, 0.05);
    EXPECT_EQ(pf->Update(y), StepStatus::kOk);
    error_sq += (pf->belief().set.center() - x).squaredNorm() / 50;
    const Vec u = Vec::Constant(1, 0.2 * std::sin(0.3 * k));
    pf->Predict(u);
    model.Propagate(x, u, next);
    x = next + Eigen::Vector2d(Uniform(rng, -0.005, 0.005), Uniform(rng, -0.05, 0.05));
  }
  // The initial spread is 0.2 per axis; tracking keeps the RMS error well below it.
  EXPECT_LT(std::sqrt(error_sq), 0.1);
}

// ---------------------------------------------------------------------------------------------
// No allocation per step.

TEST(ParticleFilterTest, StepsDoNotAllocate) {
  for (bool box : {true, false}) {
    const LinearModel m = Model4(box);
    for (PfBelief belief : {PfBelief::kCovariance, PfBelief::kMvee}) {
      for (PfLikelihood likelihood : {PfLikelihood::kBounded, PfLikelihood::kGaussian}) {
        for (int n : {1000, 10000}) {
          if (n == 10000 && (!box || likelihood == PfLikelihood::kBounded)) continue;
          auto pf = MakePf(
              m, {.particles = n, .likelihood = likelihood, .roughening = 0.2, .belief = belief});
          const Vec u = Vec::Constant(1, 0.1);
          Rng rng = MakeRng(13, {});
          std::vector<Vec> ys;
          for (int k = 0; k < 20; ++k) {
            ys.push_back(Eigen::Vector2d(Uniform(rng, -0.3, 0.3), Uniform(rng, -0.3, 0.3)));
          }
          ys[7] = Vec::Constant(2, 40.0);  // an inconsistent step too
          testing::AllocationScope scope;
          for (int k = 0; k < 20; ++k) {
            if (k % 6 == 5) {
              pf->UpdateMissing();
            } else {
              pf->Update(ys[static_cast<std::size_t>(k)]);
            }
            pf->Predict(u);
          }
          EXPECT_EQ(scope.count(), 0) << "box " << box << " belief " << ToString(belief)
                                      << " likelihood " << ToString(likelihood) << " N " << n;
        }
      }
    }
  }
}

}  // namespace
}  // namespace bb
