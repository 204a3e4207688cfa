// truncated-gaussian: a Gaussian in whitened coordinates, truncated to the bound.
//
// Drawn by inverting the truncated distribution function rather than by rejection, so the cost
// per sample is bounded whatever sigma and the dimension (rejection in a ball of dimension r
// accepts with probability P(chi2_r <= 1 / sigma^2), which vanishes as r grows). The result has
// the distribution of the rejection sampler.
#include <algorithm>
#include <boost/math/distributions/chi_squared.hpp>
#include <boost/math/special_functions/erf.hpp>
#include <boost/math/special_functions/gamma.hpp>
#include <cmath>
#include <stdexcept>

#include "noise_generators.h"
#include "sampling.h"

namespace bb {
namespace {

// Boost.Math evaluates a double argument in long double by default (promote_double); the draws
// need double precision only, and the double evaluation is ~3x faster (erf_inv: ~25 ns against
// ~80 ns, within 2 ulp of the long-double result rounded). The truncated-gaussian cells' sampling
// is most of their simulation's cost.
using DoublePrecision = boost::math::policies::policy<boost::math::policies::promote_double<false>>;

// Below this value of the truncated chi-square mass P(chi2_r <= 1 / sigma^2) the incomplete gamma
// function is close to underflow (1e-308) and its inverse loses accuracy. That only happens when
// the Gaussian is wide relative to the ball (beta = 1 / (2 sigma^2) < 0.31 for r <= 256), where the
// radial law differs from the uniform-ball law by a factor exp(-beta rho^2) >= exp(-beta), and
// rejection from the uniform-ball law accepts with probability >= exp(-beta) > 0.7.
constexpr double kMinTruncatedMass = 1e-280;

// |z| of a 1-D N(0, sigma^2) truncated to [-1, 1]: inverse of P(|z| <= s) = erf(s / (sigma sqrt 2))
// / erf(1 / (sigma sqrt 2)). `sigma_sqrt2` = sigma sqrt(2) and `mass` = erf(1 / (sigma sqrt 2))
// depend on sigma alone (the generator forms them once).
double TruncatedHalfNormal(double sigma_sqrt2, double mass, Rng& rng) {
  const double u =
      Uniform(rng, 0.0, 1.0) * mass;  // in [0, mass) with mass <= 1, so erf_inv is finite
  const double s = sigma_sqrt2 * boost::math::erf_inv(u, DoublePrecision());
  return std::min(s, 1.0);
}

// The radius |z| of z ~ N(0, sigma^2 I_r) conditioned on |z| <= 1: |z|^2 / sigma^2 is chi2_r
// truncated to [0, 1 / sigma^2].
double TruncatedChiRadius(int r, double sigma, Rng& rng) {
  const double k = r / 2.0;
  const double beta = 1.0 / (2 * sigma * sigma);
  const double mass = boost::math::gamma_p(k, beta, DoublePrecision());
  if (mass >= kMinTruncatedMass) {
    const double u = Uniform(rng, 0.0, 1.0) * mass;
    const double x = 2 * boost::math::gamma_p_inv(k, u, DoublePrecision());  // chi2_r value
    return std::min(sigma * std::sqrt(x), 1.0);
  }
  // Rejection from the uniform-ball radius rho (density r rho^(r-1)) with acceptance
  // exp(-rho^2 / (2 sigma^2)) >= exp(-beta); here beta is small (see kMinTruncatedMass).
  while (true) {
    const double rho = std::pow(Uniform(rng, 0.0, 1.0), 1.0 / r);
    if (Uniform(rng, 0.0, 1.0) < std::exp(-rho * rho * beta)) return rho;
  }
}

class TruncatedGaussianGenerator final : public NoiseGenerator {
 public:
  explicit TruncatedGaussianGenerator(double sigma)
      : sigma_(sigma),
        sigma_sqrt2_(sigma * std::sqrt(2.0)),
        mass_(std::erf(1.0 / (sigma * std::sqrt(2.0)))) {}

 private:
  void DoSample(const NoiseBound& bound, int /*t*/, Rng& rng, Eigen::Ref<Vec> out) const override {
    if (bound.is_box()) {
      // w_i = q_i z_i, each z_i drawn in turn.
      for (int i = 0; i < bound.dim(); ++i) {
        const double sign = Uniform(rng, 0.0, 1.0) < 0.5 ? -1.0 : 1.0;
        out(i) = bound.half_widths()(i) * (sign * TruncatedHalfNormal(sigma_sqrt2_, mass_, rng));
      }
      return;
    }
    const int r = envs_internal::WhitenedDim(bound);
    if (r == 0) {
      out.setZero();
      return;
    }
    // The direction first, then the radius, scaling the direction in place.
    Vec& z = envs_internal::ScratchUniformOnSphere(rng, r);
    z *= TruncatedChiRadius(r, sigma_, rng);
    envs_internal::FromWhitenedInto(bound, z, out);
  }

  double sigma_;
  double sigma_sqrt2_;  // sigma sqrt(2)
  double mass_;         // erf(1 / (sigma sqrt 2)), the box's truncated mass per axis
};

}  // namespace

Mat TruncatedGaussianCovariance(const NoiseBound& bound, double sigma) {
  if (!(sigma > 0) || !std::isfinite(sigma)) {
    throw std::invalid_argument("TruncatedGaussianCovariance: sigma must be positive and finite");
  }
  // For z ~ N(0, sigma^2 I_r) given |z| <= 1: E[z z^T] = E[|z|^2] / r I and
  // E[|z|^2] = sigma^2 E[X | X <= b] = sigma^2 r F_{r+2}(b) / F_r(b), X ~ chi2_r, b = 1 / sigma^2
  // (the chi2_r density times x is r times the chi2_{r+2} density).
  auto second_moment_per_axis = [sigma](int r) {
    const double b = 1.0 / (sigma * sigma);
    const double num = boost::math::gamma_p((r + 2) / 2.0, b / 2);
    const double den = boost::math::gamma_p(r / 2.0, b / 2);
    // Both underflow together for a very wide Gaussian; the law is then uniform in the ball.
    if (den < kMinTruncatedMass) return 1.0 / (r + 2);
    return sigma * sigma * num / den;
  };
  if (bound.is_box()) {
    const Vec q2 = bound.half_widths().array().square();
    return (second_moment_per_axis(1) * q2).asDiagonal();
  }
  const int r = envs_internal::WhitenedDim(bound);
  if (r == 0) return Mat::Zero(bound.dim(), bound.dim());
  const auto axes = envs_internal::PrincipalAxes(bound.ellipsoid_shape());
  return second_moment_per_axis(r) * *axes * axes->transpose();
}

namespace envs_internal {

NoiseGeneratorDef TruncatedGaussianNoise() {
  return {{"truncated-gaussian",
           "N(0, sigma^2) per whitened axis (box: w_i / q_i; ellipsoid: Q^-1/2 w) conditioned on "
           "lying in the bound",
           {ParamSpec::Double("sigma", 0.5, 1e-3, 1e3,
                              "standard deviation relative to the bound (per half-width or "
                              "semi-axis)")}},
          [](const ParamValues& params) -> std::unique_ptr<NoiseGenerator> {
            return std::make_unique<TruncatedGaussianGenerator>(params.GetDouble("sigma"));
          }};
}

}  // namespace envs_internal
}  // namespace bb
