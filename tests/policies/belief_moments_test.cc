// The moments kf, ekf, ukf and pf publish with their belief (what the gaussian and particle
// feature maps read), against independent computations.
#include <gtest/gtest.h>

#include <boost/math/distributions/chi_squared.hpp>
#include <string>

#include "bb/estimators/particle/pf.h"
#include "bb/estimators/registry.h"
#include "planar_models.h"
#include "support/alloc_counter.h"

namespace bb {
namespace {

// 4-D double integrator, dt = 0.1, box noise; the initial set a ball of radius 0.5 at c0.
LinearModel Model() {
  LinearModel m = testing::DoubleIntegratorModel(0.1, Vec::Constant(4, 0.02), 0.05);
  Vec c0(4);
  c0 << 0.3, -0.2, 0.1, 0.05;
  m.initial_set = Ellipsoid::Ball(c0, 0.5);
  return m;
}

// The textbook Kalman filter with the moment-matched noise (uniform in the bounds), written out
// with explicit inverses.
struct TextbookKalman {
  Vec x;
  Mat sigma;
  void Reset(const LinearModel& m) {
    x = m.initial_set.center();
    sigma = m.initial_set.shape() / (m.state_dim() + 2.0);
  }
  void Update(const LinearModel& m, const Vec& y) {
    const Mat r = m.observation_noise.UniformCovariance();
    const Mat s = m.C * sigma * m.C.transpose() + r;
    const Mat k = sigma * m.C.transpose() * s.inverse();
    x += k * (y - m.C * x);
    const Mat ikc = Mat::Identity(m.state_dim(), m.state_dim()) - k * m.C;
    sigma = ikc * sigma * ikc.transpose() + k * r * k.transpose();
  }
  void Predict(const LinearModel& m, const Vec& u) {
    x = m.A * x + m.B * u;
    sigma = m.A * sigma * m.A.transpose() + m.process_noise.UniformCovariance();
  }
};

double MaxAbs(const Mat& a) { return a.cwiseAbs().maxCoeff(); }

TEST(BeliefMomentsTest, GaussianFiltersPublishTheirMeanAndCovarianceBeforeScaling) {
  const LinearModel model = Model();
  const double chi2 = boost::math::quantile(boost::math::chi_squared(4), 0.99);
  Vec y(4), u(2);
  y << 0.25, -0.1, 0.2, 0.0;
  u << 0.4, -0.3;
  for (const std::string name : {"kf", "ekf", "ukf"}) {
    auto filter = BuiltinRegistry().Create(name, model);
    TextbookKalman reference;
    reference.Reset(model);
    // Tolerance: the filters and the textbook differ in the order of O(n) operations per entry
    // (and the unscented transform is exact on a linear model only up to round-off); entries
    // are O(1), so 1e-12 is a few hundred ulps.
    auto check = [&](const char* when) {
      const Belief& b = filter->belief();
      ASSERT_TRUE(b.has_moments) << name;
      EXPECT_LT((b.mean - reference.x).cwiseAbs().maxCoeff(), 1e-12) << name << " " << when;
      EXPECT_LT(MaxAbs(b.covariance - reference.sigma), 1e-12) << name << " " << when;
      EXPECT_EQ(b.mean, b.set.center()) << name;
      EXPECT_LT(MaxAbs(b.set.shape() - chi2 * b.covariance), 1e-12 * chi2) << name;
    };
    check("reset");
    filter->Update(y);
    reference.Update(model, y);
    check("update");
    filter->Predict(u);
    reference.Predict(model, u);
    check("predict");
    filter->UpdateMissing();
    check("missing");
    // Publishing the moments allocates nothing.
    testing::AllocationScope scope;
    filter->Update(y);
    filter->Predict(u);
    if (filter->allocation_free()) {
      EXPECT_EQ(scope.count(), 0) << name;
    }
  }
}

TEST(BeliefMomentsTest, ParticleFilterPublishesTheWeightedMomentsInBothBeliefModes) {
  const LinearModel model = Model();
  Vec y(4), u(2);
  y << 0.25, -0.1, 0.2, 0.0;
  u << 0.4, -0.3;
  for (const char* mode : {"covariance", "mvee"}) {
    PfOptions options;
    options.particles = 200;
    options.belief = std::string(mode) == "mvee" ? PfBelief::kMvee : PfBelief::kCovariance;
    options.resample_threshold = 0;  // keep unequal weights after the update
    ParticleFilter pf(model, options);
    for (int step = 0; step < 3; ++step) {
      if (step > 0) pf.Predict(u);
      pf.Update(y);
      // The weighted mean and covariance, summed particle by particle.
      const Mat& x = pf.particles();
      const Vec& w = pf.weights();
      Vec mean = Vec::Zero(4);
      for (Eigen::Index i = 0; i < x.cols(); ++i) mean += w(i) * x.col(i);
      Mat cov = Mat::Zero(4, 4);
      for (Eigen::Index i = 0; i < x.cols(); ++i) {
        cov += w(i) * (x.col(i) - mean) * (x.col(i) - mean).transpose();
      }
      const Belief& b = pf.belief();
      ASSERT_TRUE(b.has_moments);
      // Sums of 200 O(1) terms in another order: 1e-12 is ~ 200 * 20 ulps.
      EXPECT_LT((b.mean - mean).cwiseAbs().maxCoeff(), 1e-12) << mode << " step " << step;
      EXPECT_LT(MaxAbs(b.covariance - cov), 1e-12) << mode << " step " << step;
      EXPECT_GT(w.maxCoeff() / w.minCoeff(), 1.0) << "the weights should differ";
    }
  }
}

TEST(BeliefMomentsTest, SetMembershipBeliefsCarryNoMoments) {
  auto filter = BuiltinRegistry().Create("sm-ellipsoid", Model());
  EXPECT_FALSE(filter->belief().has_moments);
}

}  // namespace
}  // namespace bb
