// The per-particle work of the bootstrap filter: process-noise sampling inside its bound and the
// observation likelihood (see particle_kernel.h and docs/estimators/pf.md).
#include "bb/estimators/particle/particle_kernel.h"

#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "bb/core/psd_factor.h"
#include "bb/core/random.h"

namespace bb {
namespace {

// W with |W v|^2 = v^T S_f^-1 v, S_f the shape S with its eigenvalues floored at kRankTol times
// the largest (a degenerate direction gets a tiny but nonzero semi-axis, see pf.h).
Mat FlooredWhitening(const Mat& shape) {
  Eigen::SelfAdjointEigenSolver<Mat> eig(shape);
  const double l_max = eig.eigenvalues().maxCoeff();
  const Vec floored = eig.eigenvalues().cwiseMax(kRankTol * l_max);
  return floored.cwiseSqrt().cwiseInverse().asDiagonal() * eig.eigenvectors().transpose();
}

}  // namespace

std::string_view ToString(PfLikelihood likelihood) {
  return likelihood == PfLikelihood::kBounded ? "bounded" : "gaussian";
}

ParticleKernel::ParticleKernel(const SystemModel& model, PfLikelihood likelihood, double floor)
    : model_(model),
      likelihood_(likelihood),
      log_floor_(std::log(floor)),
      process_box_(model.process_noise().is_box()),
      obs_box_(model.observation_noise().is_box()),
      obs_exact_(false),
      gaussian_factor_(1.0),
      predicted_(model.obs_dim()),
      innovation_(model.obs_dim()),
      whitened_(model.obs_dim()) {
  if (!(floor >= 0 && floor < 1)) {
    throw std::invalid_argument(fmt::format("ParticleKernel: floor {} is not in [0, 1)", floor));
  }
  const NoiseBound& w = model.process_noise();
  if (process_box_) {
    process_half_widths_ = w.half_widths();
  } else {
    // Smallest semi-axis first: the column order the published pf streams were drawn with.
    process_factor_ = PsdRangeFactor(w.ellipsoid_shape()).rowwise().reverse();
    ball_.resize(process_factor_.cols());
  }

  // Observation: the gauge of the bound (bounded) or the whitened innovation of the
  // moment-matched covariance (gaussian), as |scale v|^2 times gaussian_factor_.
  const NoiseBound& v = model.observation_noise();
  const int p = model.obs_dim();
  if (obs_box_) {
    const Vec& r = v.half_widths();
    const double r_max = p > 0 ? r.maxCoeff() : 0.0;
    obs_exact_ = !(r_max > 0);
    obs_inverse_scale_.resize(p);
    // A zero half-width gets sqrt(kRankTol) r_max (see pf.h).
    const double r_min = std::sqrt(kRankTol) * r_max;
    for (int i = 0; i < p; ++i) obs_inverse_scale_(i) = 1 / std::max(r(i), r_min);
    // Uniform on [-r, r] has variance r^2 / 3: |v_i|^2 / (r_i^2 / 3) = 3 (v_i / r_i)^2.
    if (likelihood_ == PfLikelihood::kGaussian) gaussian_factor_ = 3.0;
  } else {
    const Mat& r = v.ellipsoid_shape();
    obs_exact_ = p == 0 || !(r.cwiseAbs().maxCoeff() > 0);
    obs_whitening_ = obs_exact_ ? Mat::Zero(p, p) : FlooredWhitening(r);
    // Uniform in E(0, R) in R^p has covariance R / (p + 2).
    if (likelihood_ == PfLikelihood::kGaussian) gaussian_factor_ = p + 2.0;
  }
}

void ParticleKernel::Propagate(const VecRef& x, const VecRef& u, Rng& rng, Eigen::Ref<Vec> out) {
  model_.Propagate(x, u, out);
  if (process_box_) {
    const Eigen::Index n = out.size();
    for (Eigen::Index i = 0; i < n; ++i) {
      const double q = process_half_widths_(i);
      out(i) += Uniform(rng, -q, q);
    }
  } else if (ball_.size() > 0) {
    FillUniformInBall(rng, ball_);
    out.noalias() += process_factor_ * ball_;
  }
}

double ParticleKernel::LogLikelihood(const VecRef& x, const VecRef& y) {
  model_.Observe(x, predicted_);
  innovation_ = y - predicted_;
  double sq = 0;
  if (obs_exact_) {
    sq = innovation_.isZero(0) ? 0.0 : std::numeric_limits<double>::infinity();
  } else if (obs_box_) {
    if (likelihood_ == PfLikelihood::kBounded) {
      // The box gauge is the largest normalised coordinate; squared for the tail below.
      double g = 0;
      for (Eigen::Index i = 0; i < innovation_.size(); ++i) {
        g = std::max(g, std::abs(innovation_(i)) * obs_inverse_scale_(i));
      }
      sq = g * g;
    } else {
      sq = innovation_.cwiseProduct(obs_inverse_scale_).squaredNorm();
    }
  } else {
    whitened_.noalias() = obs_whitening_ * innovation_;
    sq = whitened_.squaredNorm();
  }
  if (!(sq == sq)) return -std::numeric_limits<double>::infinity();  // NaN: a non-finite particle
  if (likelihood_ == PfLikelihood::kGaussian) return -0.5 * gaussian_factor_ * sq;
  // Inside the bound (gauge <= 1 + kContainmentTol): exactly 0.
  constexpr double kInsideSq = (1 + kContainmentTol) * (1 + kContainmentTol);
  if (sq <= kInsideSq) return 0.0;
  return log_floor_ - 0.5 * (sq - 1);
}

// x_out is an Eigen::Ref, a view passed by value as Eigen recommends (tidy takes it for a copy).
double PropagateAndWeigh(ParticleKernel& kernel, const VecRef& x, const VecRef& u, const VecRef& y,
                         // NOLINTNEXTLINE(performance-unnecessary-value-param)
                         Rng& rng, Eigen::Ref<Vec> x_out) {
  kernel.Propagate(x, u, rng, x_out);
  return kernel.LogLikelihood(x_out, y);
}

}  // namespace bb
