// Tests of `ekf` on nonlinear models (estimators/src/gaussian/ekf.cc): it must be the extended
// Kalman filter with the Jacobians taken at the estimate, checked against a plain EKF that
// linearises by central finite differences of f and h (never calling the analytic Jacobians).
// Agreement with kf on linear models, ANEES and allocations: gaussian_filters_test.cc.
#include <gtest/gtest.h>

#include <algorithm>
#include <boost/math/distributions/chi_squared.hpp>
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "bb/envs/noise.h"
#include "bb/envs/scenario.h"
#include "bb/envs/simulate.h"
#include "bb/estimators/registry.h"
#include "gaussian_test_support.h"

namespace bb {
namespace {

// Central-difference step, relative to 1 + |x_j|: the truncation error h^2 |g'''| / 6 and the
// round-off eps |g| / h balance near h = eps^(1/3) ~ 6e-6; at 1e-5 each Jacobian entry is good to
// ~1e-11 for these maps (|g'''| and |g| of order 10).
constexpr double kFdStep = 1e-5;
// Relative agreement (testing::BeliefError) of ekf and the finite-difference EKF over a run:
// the ~1e-11 Jacobian errors pass through ~60 contracting filter steps, so 1e-7 is ample; a
// Jacobian taken at the wrong point moves the result by > 1e-4 (asserted below).
constexpr double kFdAgreementTol = 1e-7;

enum class Linearize { kAtEstimate, kAfterPropagation };

// A textbook EKF with explicit inverses and finite-difference Jacobians of the model's f and h.
struct FiniteDifferenceEkf {
  FiniteDifferenceEkf(const SystemModel& m, Linearize where)
      : model(m),
        q(m.process_noise().UniformCovariance()),
        r(m.observation_noise().UniformCovariance()),
        linearize(where),
        x(m.initial_set().center()),
        p(m.initial_set().shape() / (m.state_dim() + 2.0)) {}

  Vec F(const Vec& at, const Vec& u) const {
    Vec out(model.state_dim());
    model.Propagate(at, u, out);
    return out;
  }
  Vec H(const Vec& at) const {
    Vec out(model.obs_dim());
    model.Observe(at, out);
    return out;
  }
  template <typename Map>
  Mat Jacobian(const Map& g, const Vec& at, int rows) const {
    Mat jac(rows, at.size());
    for (Eigen::Index j = 0; j < at.size(); ++j) {
      const double h = kFdStep * (1 + std::abs(at(j)));
      Vec plus = at;
      Vec minus = at;
      plus(j) += h;
      minus(j) -= h;
      jac.col(j) = (g(plus) - g(minus)) / (plus(j) - minus(j));
    }
    return jac;
  }

  void Predict(const Vec& u) {
    const Vec next = F(x, u);
    const Vec& at = linearize == Linearize::kAtEstimate ? x : next;
    const Mat fj = Jacobian([&](const Vec& v) { return F(v, u); }, at, model.state_dim());
    x = next;
    p = fj * p * fj.transpose() + q;
  }
  void Update(const Vec& y) {
    const Mat hj = Jacobian([&](const Vec& v) { return H(v); }, x, model.obs_dim());
    const Mat s = hj * p * hj.transpose() + r;
    const Mat k = p * hj.transpose() * s.inverse();
    x = x + k * (y - H(x));
    const Mat ikh = Mat::Identity(p.rows(), p.cols()) - k * hj;
    p = ikh * p * ikh.transpose() + k * r * k.transpose();
  }

  const SystemModel& model;
  Mat q, r;
  Linearize linearize;
  Vec x;
  Mat p;
};

// Runs ekf and the reference on one simulated trajectory; returns the worst relative difference.
double RunAgainstReference(const Scenario& scenario, Linearize where, const RawParams& params,
                           std::uint64_t seed) {
  const SystemModel& model = scenario.model();
  const auto noise = MakeNoiseGenerator("uniform", {});
  Rng rng = MakeRng(seed, {});
  const Trajectory traj =
      Simulate(scenario, *noise, {.steps = 60, .missing_probability = 0.2}, rng);
  auto ekf = BuiltinRegistry().Create("ekf", model, params);
  FiniteDifferenceEkf reference(model, where);
  const double chi2 =
      boost::math::quantile(boost::math::chi_squared(model.state_dim()), ekf->belief().level);
  double worst = 0;
  auto compare = [&] {
    worst = std::max(
        {worst, testing::CenterError(ekf->belief().set.center(), reference.x, chi2 * reference.p),
         testing::ShapeError(ekf->belief().set.shape(), chi2 * reference.p)});
  };
  for (int t = 0; t < traj.steps(); ++t) {
    if (traj.observed[static_cast<std::size_t>(t)]) {
      EXPECT_EQ(ekf->Update(traj.observations.col(t)), StepStatus::kOk);
      reference.Update(traj.observations.col(t));
    } else {
      ekf->UpdateMissing();
    }
    compare();
    EXPECT_EQ(ekf->Predict(traj.inputs.col(t)), StepStatus::kOk);
    reference.Predict(traj.inputs.col(t));
    compare();
  }
  return worst;
}

TEST(ExtendedKalmanFilterTest, MatchesAFiniteDifferenceEkfOnNonlinearModels) {
  const auto scenarios = testing::NonlinearScenarios({"horizontal", "position"});
  double overall = 0;
  for (std::size_t k = 0; k < scenarios.size(); ++k) {
    for (const char* form : {"joseph", "standard"}) {
      const double err =
          RunAgainstReference(*scenarios[k], Linearize::kAtEstimate, {{"update", form}}, 10 + k);
      EXPECT_LE(err, kFdAgreementTol) << "scenario #" << k << " " << form;
      overall = std::max(overall, err);
    }
  }
  std::printf("[ ekf ] worst relative difference to the finite-difference EKF: %.2e\n", overall);
}

// The reference has teeth: linearising f after the propagation instead of at the estimate moves
// the result far beyond kFdAgreementTol on every nonlinear model.
TEST(ExtendedKalmanFilterTest, ReferenceDetectsAJacobianAtTheWrongPoint) {
  const auto scenarios = testing::NonlinearScenarios({"horizontal", "position"});
  for (std::size_t k = 0; k < scenarios.size(); ++k) {
    EXPECT_GT(RunAgainstReference(*scenarios[k], Linearize::kAfterPropagation, {}, 10 + k), 1e-4)
        << "scenario #" << k;
  }
}

}  // namespace
}  // namespace bb
