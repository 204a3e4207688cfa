// random-stable: a random linear model, generated deterministically from a seed, with a chosen
// spectral radius.
#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "bb/core/ellipsoid.h"
#include "bb/core/noise_bound.h"
#include "bb/core/number_text.h"
#include "bb/core/random.h"
#include "scenario_impl.h"

namespace bb::envs_internal {
namespace {

// A Gaussian C has full rank with probability 1; resampling guards against an unlucky draw with a
// relative rank threshold far above round-off (1e-8 of the largest singular value).
constexpr double kRankThreshold = 1e-8;
constexpr int kMaxRankAttempts = 100;

Mat Gaussian(Eigen::Index rows, Eigen::Index cols, Rng& rng) {
  Mat m(rows, cols);
  // Column-major fill order, written out so the model does not depend on Eigen's NullaryExpr
  // evaluation order.
  for (Eigen::Index j = 0; j < cols; ++j) {
    for (Eigen::Index i = 0; i < rows; ++i) m(i, j) = StandardNormal(rng);
  }
  return m;
}

double SpectralRadius(const Mat& m) {
  Eigen::EigenSolver<Mat> eig(m, /*computeEigenvectors=*/false);
  if (eig.info() != Eigen::Success) throw std::runtime_error("random-stable: eigensolver failed");
  return eig.eigenvalues().cwiseAbs().maxCoeff();
}

Mat RandomOrthogonal(int n, Rng& rng) {
  Eigen::HouseholderQR<Mat> qr(Gaussian(n, n, rng));
  Mat q = qr.householderQ() * Mat::Identity(n, n);
  // Sign fix (Mezzadri 2007) so the distribution is Haar and the result does not depend on the
  // QR implementation's sign convention.
  const Mat& r = qr.matrixQR();
  for (int i = 0; i < n; ++i) {
    if (r(i, i) < 0) q.col(i) *= -1;
  }
  return q;
}

NoiseBound RandomBound(int dim, double scale, bool box, Rng& rng) {
  if (box) {
    Vec q(dim);
    for (int i = 0; i < dim; ++i) q(i) = scale * Uniform(rng, 0.5, 1.0);
    return NoiseBound::MakeBox(q);
  }
  // Semi-axes between scale / 2 and scale (eigenvalues of Q in [scale^2 / 4, scale^2]) along
  // random orthogonal directions: well conditioned, so containment checks stay accurate.
  const Mat u = RandomOrthogonal(dim, rng);
  Vec lambda(dim);
  for (int i = 0; i < dim; ++i) lambda(i) = scale * scale * Uniform(rng, 0.25, 1.0);
  Mat q = u * lambda.asDiagonal() * u.transpose();
  q = (q + q.transpose()) / 2;
  return NoiseBound::MakeEllipsoid(q);
}

std::unique_ptr<Scenario> Make(const ParamValues& params) {
  const int n = static_cast<int>(params.GetInt("state_dim"));
  const int m = static_cast<int>(params.GetInt("input_dim"));
  const int p = static_cast<int>(params.GetInt("obs_dim"));
  const double rho = params.GetDouble("spectral_radius");
  const bool box = params.GetString("noise_shape") == "box";
  const auto seed = static_cast<std::uint64_t>(params.GetInt("seed"));
  Rng rng = MakeRng(seed, {StableHash("random-stable")});

  LinearModel model;
  const Mat a = Gaussian(n, n, rng);
  const double radius = SpectralRadius(a);
  model.A = radius > 0 ? Mat(a * (rho / radius)) : Mat(Mat::Zero(n, n));
  model.B = Gaussian(n, m, rng);
  const int full_rank = std::min(n, p);
  for (int attempt = 0;; ++attempt) {
    if (attempt == kMaxRankAttempts) throw std::runtime_error("random-stable: C keeps losing rank");
    model.C = Gaussian(p, n, rng);
    Eigen::ColPivHouseholderQR<Mat> qr(model.C);
    qr.setThreshold(kRankThreshold);
    if (qr.rank() == full_rank) break;
  }
  model.process_noise = RandomBound(n, params.GetDouble("process_scale"), box, rng);
  model.observation_noise = RandomBound(p, params.GetDouble("obs_scale"), box, rng);
  const double r0 = params.GetDouble("initial_radius");
  model.initial_set = Ellipsoid(Vec::Zero(n), r0 * r0 * Mat::Identity(n, n));

  std::vector<double> phases(static_cast<std::size_t>(m));
  for (int j = 0; j < m; ++j) phases[static_cast<std::size_t>(j)] = 2 * std::numbers::pi * j / m;
  return std::make_unique<SinusoidInputScenario>(std::move(model),
                                                 params.GetDouble("input_amplitude"),
                                                 params.GetDouble("input_period"), phases);
}

}  // namespace

ScenarioDef RandomStableScenario() {
  return {{"random-stable",
           "random A (Gaussian, scaled to the spectral radius), B, C (full rank), random box or "
           "ellipsoid bounds, all from the seed; u_j = amplitude sin(2 pi t / period + 2 pi j / m)",
           {
               ParamSpec::Int("state_dim", 4, 1, 256, "state dimension n"),
               ParamSpec::Int("input_dim", 1, 0, 64, "input dimension m"),
               ParamSpec::Int("obs_dim", 2, 1, 256, "observation dimension p"),
               ParamSpec::Double("spectral_radius", 0.95, 0, 1.5,
                                 "largest |eigenvalue| of A (>= 1: not stable)"),
               ParamSpec::Int("seed", 1, 0, static_cast<long long>(kMaxSeed),
                              "seed of the model (not of the noise)"),
               ParamSpec::Choice("noise_shape", "box", {"box", "ellipsoid"},
                                 "kind of the process and observation bounds"),
               ParamSpec::Double("process_scale", 0.1, 0, 1e6,
                                 "box half-widths in [s/2, s]; ellipsoid semi-axes in [s/2, s]"),
               ParamSpec::Double("obs_scale", 0.1, 0, 1e6,
                                 "as process_scale, for the observation bound"),
               ParamSpec::Double("initial_radius", 1.0, 0, 1e6,
                                 "initial set: the ball of this radius around 0"),
               ParamSpec::Double("input_amplitude", 1.0, 0, 1e6,
                                 "amplitude of the known input (0: no input)"),
               ParamSpec::Double("input_period", 25, 1e-3, 1e9, "period of the input, in steps"),
           }},
          &Make};
}

}  // namespace bb::envs_internal
