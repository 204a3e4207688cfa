// kf-sparse: the exact Kalman filter while the window holds every state, a conservative one
// after it slides, its containment query against the dense ellipsoid, the Hutchinson size figure,
// and coverage under its own Gaussian model.
#include "bb/sparse/kf_sparse.h"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <boost/math/distributions/chi_squared.hpp>

#include "bb/core/error.h"
#include "bb/estimators/registry.h"
#include "sparse_test_support.h"

namespace bb {
namespace {

// The dense kf on the same model, with the initial ellipsoid whose uniform covariance
// (P / (n + 2), docs/estimators/kf.md) is kf-sparse's P_0 = diag(h_0^2 / 3).
std::unique_ptr<Estimator> DenseKalman(const SparseGrid& grid, double confidence) {
  LinearModel dense = grid.model.ToDense();
  const int n = grid.model.state_dim();
  const Vec h0 = grid.model.initial_box.HalfWidths();
  dense.initial_set = Ellipsoid(grid.model.initial_box.Center(),
                                Mat(((n + 2) / 3.0) * h0.cwiseAbs2().asDiagonal()));
  return BuiltinRegistry().Create(
      "kf", dense, {{"confidence", fmt::format("{}", confidence)}, {"update", "standard"}});
}

struct Stepper {
  const SparseGrid& grid;
  Rng rng;
  Vec x;
  Vec y;
  Vec u;
  Vec w;

  explicit Stepper(const SparseGrid& g, std::uint64_t seed)
      : grid(g),
        rng(MakeRng(seed, {2})),
        x(g.model.state_dim()),
        y(g.model.obs_dim()),
        u(1),
        w(g.model.state_dim()) {
    SampleInitialInBox(BoxNoiseKind::kUniform, g.model.initial_box.Center(),
                       g.model.initial_box.HalfWidths(), rng, x);
  }
  void Observe() {
    SampleBoxNoise(BoxNoiseKind::kUniform, grid.model.observation_half_widths, rng, y);
    y += grid.model.C * x;
  }
  void Advance(int t) {
    grid.InputInto(t, u);
    SampleBoxNoise(BoxNoiseKind::kUniform, grid.model.process_half_widths, rng, w);
    x = Vec(grid.model.A * x) + Vec(grid.model.B * u) + w;
  }
};

void ExpectEqualsDenseKalman(int side, int window, int steps) {
  const SparseGrid grid = MakeSparseGrid(RawParams{{"side", std::to_string(side)}});
  const int n = grid.model.state_dim();
  KfSparseOptions options;
  options.window = window;
  options.confidence = 0.9;
  KfSparse sparse(grid.model, options);
  const auto dense = DenseKalman(grid, 0.9);
  Stepper truth(grid, 11);
  for (int t = 0; t < steps; ++t) {
    truth.Observe();
    if (t % 4 == 2) {
      sparse.UpdateMissing();
      dense->UpdateMissing();
    } else {
      sparse.Update(truth.y);
      dense->Update(truth.y);
    }
    ASSERT_EQ(sparse.window_states(), std::min(t + 1, window));
    const Vec& mean = dense->belief().mean;
    const Mat& sigma = dense->belief().covariance;
    // Tolerances: both are double-precision solutions of well-conditioned systems (the
    // information matrix's condition number stays below 1e4 here).
    EXPECT_LT((sparse.Center() - mean).cwiseAbs().maxCoeff(), 1e-10 * (1 + mean.norm())) << t;
    const Mat sparse_sigma = sparse.MarginalCovariance();
    EXPECT_LT((sparse_sigma - sigma).cwiseAbs().maxCoeff(), 1e-10 * sigma.cwiseAbs().maxCoeff())
        << t;
    // The confidence set: chi2 Sigma, and the same normalised distance of the truth and of a
    // far point (squared in Ellipsoid's convention).
    const double chi2 = boost::math::quantile(boost::math::chi_squared(n), 0.9);
    EXPECT_NEAR(sparse.Size(), chi2 * sigma.trace(), 1e-9 * chi2 * sigma.trace());
    for (const Vec& point : {truth.x, Vec(truth.x + Vec::Constant(n, 0.3))}) {
      const double d = sparse.NormalisedDistance(point);
      const double dense_d = dense->belief().set.NormalizedDistance(point);
      EXPECT_NEAR(d * d, dense_d, 1e-8 * (1 + dense_d)) << t;
    }
    truth.Advance(t);
    sparse.Predict(truth.u);
    dense->Predict(truth.u);
  }
}

TEST(KfSparseTest, EqualsDenseKalmanWhileTheWindowHoldsEveryState) {
  ExpectEqualsDenseKalman(/*side=*/6, /*window=*/8, /*steps=*/8);
}

TEST(KfSparseTest, EqualsDenseKalmanAtNOneHundred) {
  ExpectEqualsDenseKalman(/*side=*/10, /*window=*/6, /*steps=*/6);
}

TEST(KfSparseTest, ConservativeAfterTheWindowSlides) {
  // Sigma_sparse >= Sigma_kf in the Loewner order: kf's covariance is the least error covariance
  // of any linear estimator, and kf-sparse's is an upper bound on its own error covariance.
  const SparseGrid grid = MakeSparseGrid(RawParams{{"side", "5"}, {"measured", "0.3"}});
  for (int window : {1, 2, 4}) {
    KfSparseOptions options;
    options.window = window;
    KfSparse sparse(grid.model, options);
    const auto dense = DenseKalman(grid, 0.99);
    Stepper truth(grid, 3);
    for (int t = 0; t < 20; ++t) {
      truth.Observe();
      sparse.Update(truth.y);
      dense->Update(truth.y);
      const Mat gap = sparse.MarginalCovariance() - dense->belief().covariance;
      const double min_eig = Eigen::SelfAdjointEigenSolver<Mat>(gap).eigenvalues().minCoeff();
      EXPECT_GE(min_eig, -1e-10 * dense->belief().covariance.norm())
          << "window " << window << ", t " << t;
      truth.Advance(t);
      sparse.Predict(truth.u);
      dense->Predict(truth.u);
    }
    EXPECT_EQ(sparse.window_states(), window);
  }
}

TEST(KfSparseTest, CoversItsLevelUnderItsGaussianModel) {
  // Truth simulated with Gaussian noise of the filter's covariances (Q, R, P_0): the chi-square
  // ellipsoid must contain it at least at the level (it is conservative once the window slides).
  const SparseGrid grid = MakeSparseGrid(RawParams{{"side", "5"}, {"measured", "0.2"}});
  const SparseLinearModel& model = grid.model;
  const int n = model.state_dim();
  KfSparseOptions options;
  options.window = 3;
  options.confidence = 0.9;
  KfSparse sparse(model, options);
  const Vec sd_q = model.process_half_widths / std::sqrt(3.0);
  const Vec sd_r = model.observation_half_widths / std::sqrt(3.0);
  const Vec sd_0 = model.initial_box.HalfWidths() / std::sqrt(3.0);
  long long checks = 0;
  long long inside = 0;
  Vec u(1);
  for (int trial = 0; trial < 40; ++trial) {
    Rng rng = MakeRng(17, {static_cast<std::uint64_t>(trial)});
    Vec x(n);
    for (int i = 0; i < n; ++i) x(i) = sd_0(i) * StandardNormal(rng);
    sparse.Reset(model.initial_box);
    for (int t = 0; t < 30; ++t) {
      Vec y = model.C * x;
      for (int j = 0; j < y.size(); ++j) y(j) += sd_r(j) * StandardNormal(rng);
      sparse.Update(y);
      ++checks;
      if (sparse.NormalisedDistance(x) <= 1) ++inside;
      grid.InputInto(t, u);
      sparse.Predict(u);
      Vec next = Vec(model.A * x) + Vec(model.B * u);
      for (int i = 0; i < n; ++i) next(i) += sd_q(i) * StandardNormal(rng);
      x = next;
    }
  }
  // 1200 checks at 0.9: a binomial 3-sigma margin is 0.026.
  EXPECT_GE(static_cast<double>(inside) / static_cast<double>(checks), 0.9 - 0.026);
}

TEST(KfSparseTest, HutchinsonSizeIsCloseToTheExactTrace) {
  const SparseGrid grid = MakeSparseGrid(RawParams{{"side", "6"}});
  KfSparseOptions exact_options;
  KfSparseOptions probe_options;
  probe_options.exact_trace_max = 0;
  probe_options.probes = 64;
  KfSparse exact(grid.model, exact_options);
  KfSparse probed(grid.model, probe_options);
  Stepper truth(grid, 5);
  for (int t = 0; t < 12; ++t) {
    truth.Observe();
    exact.Update(truth.y);
    probed.Update(truth.y);
    EXPECT_NEAR(probed.Size(), exact.Size(), 0.1 * exact.Size()) << t;
    EXPECT_EQ(probed.Size(), probed.Size());  // one estimate per step, not a new draw per query
    truth.Advance(t);
    exact.Predict(truth.u);
    probed.Predict(truth.u);
  }
}

TEST(KfSparseTest, QueriesAfterPredictDescribeThePrediction) {
  const SparseGrid grid = MakeSparseGrid(RawParams{{"side", "4"}});
  KfSparse sparse(grid.model, KfSparseOptions{});
  const auto dense = DenseKalman(grid, 0.99);
  Stepper truth(grid, 9);
  truth.Observe();
  sparse.Update(truth.y);
  dense->Update(truth.y);
  truth.Advance(0);
  sparse.Predict(truth.u);
  dense->Predict(truth.u);
  EXPECT_LT((sparse.Center() - dense->belief().mean).cwiseAbs().maxCoeff(), 1e-10);
  EXPECT_LT((sparse.MarginalCovariance() - dense->belief().covariance).cwiseAbs().maxCoeff(),
            1e-10);
}

TEST(KfSparseTest, RejectsZeroHalfWidths) {
  const SparseGrid grid = MakeSparseGrid(RawParams{{"side", "3"}, {"process_scale", "0"}});
  try {
    KfSparse sparse(grid.model, KfSparseOptions{});
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("kf-sparse: process noise half-widths"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace bb
