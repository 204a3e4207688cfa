// pf: the bootstrap particle filter (see pf.h and docs/estimators/pf.md).
#include "bb/estimators/particle/pf.h"

#include <fmt/format.h>

#include <algorithm>
#include <boost/math/distributions/chi_squared.hpp>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>

#include "bb/core/error.h"
#include "bb/core/number_text.h"
#include "bb/core/psd_factor.h"
#include "bb/core/random.h"
#include "bb/estimators/particle/systematic_resampling.h"

namespace bb {
namespace {

std::uint64_t StreamId() {
  static const std::uint64_t id = StableHash("pf");
  return id;
}

double Chi2Quantile(int n, double p) {
  return boost::math::quantile(boost::math::chi_squared(n), p);
}

}  // namespace

std::string_view ToString(PfBelief belief) {
  return belief == PfBelief::kCovariance ? "covariance" : "mvee";
}

void PfOptions::Validate() const {
  auto fail = [](const char* field, double value, const char* range) {
    throw std::invalid_argument(
        fmt::format("PfOptions: {} = {} is not in {}", field, value, range));
  };
  if (particles < 1) fail("particles", particles, "[1, inf)");
  if (!(resample_threshold >= 0 && resample_threshold <= 1)) {
    fail("resample_threshold", resample_threshold, "[0, 1]");
  }
  if (!(floor >= 0 && floor < 1)) fail("floor", floor, "[0, 1)");
  if (!(roughening >= 0) || !std::isfinite(roughening)) fail("roughening", roughening, "[0, inf)");
  if (!(confidence > 0 && confidence < 1)) fail("confidence", confidence, "(0, 1)");
  if (!(mvee_tolerance > 0) || !std::isfinite(mvee_tolerance)) {
    fail("mvee_tolerance", mvee_tolerance, "(0, inf)");
  }
}

ParticleFilter::ParticleFilter(const SystemModel& model, const PfOptions& options)
    : Estimator(model.state_dim(), model.input_dim(), model.obs_dim()),
      options_((options.Validate(), options)),
      kernel_(model, options.likelihood, options.floor),
      seed_(options.seed),
      rng_(MakeRng(options.seed, {StreamId()})),
      count_(options.particles),
      chi2_(Chi2Quantile(model.state_dim(), options.confidence)),
      particles_(model.state_dim(), options.particles),
      next_(model.state_dim(), options.particles),
      weights_(options.particles),
      log_likelihoods_(options.particles),
      indices_(static_cast<std::size_t>(options.particles)),
      mean_(model.state_dim()),
      centered_(model.state_dim(), options.particles),
      scaled_(model.state_dim(), options.particles),
      covariance_(model.state_dim(), model.state_dim()),
      mvee_(model.state_dim(), options.belief == PfBelief::kMvee ? options.particles : 1) {
  belief_.set = Ellipsoid(state_dim());
  belief_.guarantee = Guarantee::kConfidence;
  belief_.level = options.belief == PfBelief::kMvee ? MveeLevel() : options.confidence;
  belief_.has_moments = true;
  belief_.mean = Vec::Zero(state_dim());
  belief_.covariance = Mat::Zero(state_dim(), state_dim());
  Reset(model.initial_set());
}

double ParticleFilter::MveeLevel() const {
  const double n = state_dim();
  return std::max(0.0, 1 - n * (n + 3) / (2 * (count_ + 1.0)));
}

void ParticleFilter::DoSetSeed(std::uint64_t seed) {
  seed_ = seed;
  rng_ = MakeRng(seed_, {StreamId()});
}

void ParticleFilter::DoReset(const Ellipsoid& initial_set) {
  rng_ = MakeRng(seed_, {StreamId()});
  // Uniform in E(c, P0): c + F z, z uniform in the unit ball of R^k, F F^T = P0 on its range
  // (the flat ellipsoid when P0 is singular). Reset may allocate; the steps do not.
  // Smallest semi-axis first: the column order the published pf streams were drawn with.
  const Mat factor = PsdRangeFactor(initial_set.shape()).rowwise().reverse();
  Vec z(factor.cols());
  for (int i = 0; i < count_; ++i) {
    particles_.col(i) = initial_set.center();
    if (z.size() == 0) continue;
    FillUniformInBall(rng_, z);
    particles_.col(i).noalias() += factor * z;
  }
  weights_.setConstant(1.0 / count_);
  ess_ = count_;
  resampled_ = false;
  Publish();
}

StepStatus ParticleFilter::DoPredict(const VecRef& u) {
  for (int i = 0; i < count_; ++i) kernel_.Propagate(particles_.col(i), u, rng_, next_.col(i));
  particles_.swap(next_);
  return Publish();
}

StepStatus ParticleFilter::DoUpdate(const VecRef& y) {
  resampled_ = false;
  stages_ = 0;
  const bool bounded = options_.likelihood == PfLikelihood::kBounded;
  constexpr double kMinusInf = -std::numeric_limits<double>::infinity();
  // Weighs every particle and returns the largest log-likelihood among those with positive weight.
  auto weigh = [&] {
    double l_max = kMinusInf;
    for (int i = 0; i < count_; ++i) {
      const double l = kernel_.LogLikelihood(particles_.col(i), y);
      log_likelihoods_(i) = l;
      if (weights_(i) > 0 && l > l_max) l_max = l;
    }
    return l_max;
  };
  double l_max = weigh();
  if (!(l_max > kMinusInf)) {
    // Every weighted particle has likelihood zero: no reweighting is possible, keep the weights.
    ess_ = 1 / weights_.squaredNorm();
    return StepStatus::kDegenerate;
  }
  // The exponent of the likelihood still to apply (progressive correction, see pf.h).
  double left = 1;
  const double target = options_.resample_threshold * count_;
  const bool progressive =
      options_.progressive && options_.resample_threshold > 0 && options_.resample_threshold < 1;
  while (progressive && stages_ < kPfMaxStages && EssAt(left, l_max) < target) {
    // ESS(a) is non-increasing (pf.h): keep the largest a in (0, left) with ESS(a) >= target.
    double lo = 0, hi = left;
    for (int k = 0; k < kPfStageBisections; ++k) {
      const double mid = 0.5 * (lo + hi);
      (EssAt(mid, l_max) >= target ? lo : hi) = mid;
    }
    // ESS falls below the target within 2^-kPfStageBisections of `left`: take that step.
    const double a = lo > 0 ? lo : hi;
    double total = 0;
    for (int i = 0; i < count_; ++i) {
      weights_(i) *= std::exp(a * (log_likelihoods_(i) - l_max));
      total += weights_(i);
    }
    weights_ /= total;
    Resample();
    ++stages_;
    left -= a;
    // The particles moved (roughening): weigh them again for the rest of the likelihood.
    l_max = weigh();
    if (!(l_max > kMinusInf)) {
      ess_ = 1 / weights_.squaredNorm();
      return Worst(StepStatus::kDegenerate, Publish());
    }
  }
  // Under `bounded` a consistent particle has log-likelihood exactly 0, the maximum possible.
  const StepStatus status = bounded && l_max < 0 ? StepStatus::kInconsistent : StepStatus::kOk;
  // w_i <- w_i exp(left (l_i - l_max)): the largest factor is 1, so the sum cannot underflow to
  // zero.
  double total = 0;
  for (int i = 0; i < count_; ++i) {
    const double l = log_likelihoods_(i);
    const double w = l == l_max ? weights_(i) : weights_(i) * std::exp(left * (l - l_max));
    weights_(i) = w;
    total += w;
  }
  weights_ /= total;
  ess_ = 1 / weights_.squaredNorm();
  if (ess_ < target) Resample();
  return Worst(status, Publish());
}

double ParticleFilter::EssAt(double a, double l_max) const {
  double sum = 0, sum_sq = 0;
  for (int i = 0; i < count_; ++i) {
    const double w = weights_(i) * std::exp(a * (log_likelihoods_(i) - l_max));
    sum += w;
    sum_sq += w * w;
  }
  return sum * sum / sum_sq;
}

void ParticleFilter::Resample() {
  SystematicResample(std::span<const double>(weights_.data(), static_cast<std::size_t>(count_)),
                     Uniform(rng_, 0.0, 1.0), indices_);
  for (int k = 0; k < count_; ++k) {
    next_.col(k) = particles_.col(indices_[static_cast<std::size_t>(k)]);
  }
  particles_.swap(next_);
  weights_.setConstant(1.0 / count_);
  resampled_ = true;
  if (options_.roughening > 0) Roughen();
}

void ParticleFilter::Roughen() {
  // Gordon, Salmond and Smith (1993), section 4: add N(0, sigma_j^2) to coordinate j of every
  // particle, sigma_j = K E_j N^(-1/n), E_j the range of coordinate j over the particles. It
  // counters sample impoverishment (many copies of a few particles after resampling).
  const double scale =
      options_.roughening * std::pow(static_cast<double>(count_), -1.0 / state_dim());
  for (int j = 0; j < state_dim(); ++j) {
    const double range = particles_.row(j).maxCoeff() - particles_.row(j).minCoeff();
    mean_(j) = scale * range;  // sigma_j (mean_ is free until Publish)
  }
  // One deviate per entry, drawn for the whole (contiguous) particle matrix at once.
  FillStandardNormals(rng_, Eigen::Map<Vec>(next_.data(), next_.size()));
  particles_.noalias() += mean_.asDiagonal() * next_;
}

StepStatus ParticleFilter::Publish() {
  if (!particles_.allFinite()) return StepStatus::kDegenerate;  // keep the last belief
  // Weighted mean and covariance (weights normalised): Sigma = sum_i w_i d_i d_i^T with
  // d_i = x_i - mean, computed from the centred particles (no cancellation for large offsets).
  // Published as the belief's moments whatever the set is (the belief features read them).
  mean_.noalias() = particles_ * weights_;
  centered_ = particles_.colwise() - mean_;
  scaled_.noalias() = centered_ * weights_.asDiagonal();
  covariance_.noalias() = scaled_ * centered_.transpose();
  Symmetrize(covariance_);
  belief_.mean = mean_;
  belief_.covariance = covariance_;
  if (options_.belief == PfBelief::kMvee) {
    mvee_report_ = mvee_.Compute(particles_, {.tolerance = options_.mvee_tolerance}, &belief_.set);
    return StepStatus::kOk;
  }
  belief_.set.mutable_center() = mean_;
  belief_.set.mutable_shape() = chi2_ * covariance_;
  return StepStatus::kOk;
}

void RegisterParticleFilter(Registry& registry) {
  EstimatorInfo info;
  info.name = "pf";
  info.description =
      "bootstrap particle filter, noise uniform in its bounds, systematic resampling; belief = "
      "weighted-covariance chi-square ellipsoid or the particles' minimum-volume ellipsoid";
  info.guarantee = Guarantee::kConfidence;
  info.belief_form = BeliefForm::kParticle;
  info.accepts_nonlinear = true;
  info.params = {
      ParamSpec::Int("particles", 1000, 1, 1000000, "number of particles N"),
      ParamSpec::Double("resample_threshold", 0.5, 0.0, 1.0,
                        "systematic resampling when the effective sample size < threshold N"),
      ParamSpec::Choice("likelihood", "gaussian", {"gaussian", "bounded"},
                        "observation likelihood: the moment-matched Gaussian, or uniform on the "
                        "bound (with a floor; flags inconsistent data)"),
      ParamSpec::Double("floor", kPfDefaultFloor, 0.0, 0.5,
                        "bounded likelihood outside the bound, relative (times a Gaussian tail "
                        "in the gauge)"),
      ParamSpec::Double("roughening", 0.2, 0.0, 10.0,
                        "Gordon et al. jitter K after resampling (sigma = K range N^(-1/n)); 0 "
                        "= off"),
      ParamSpec::Bool("progressive", false,
                      "progressive correction: apply the likelihood in stages that each keep "
                      "ESS >= resample_threshold N, resampling and roughening in between"),
      ParamSpec::Choice("belief", "covariance", {"covariance", "mvee"},
                        "belief set: weighted-covariance chi-square ellipsoid, or the "
                        "minimum-volume ellipsoid enclosing the particles"),
      ParamSpec::Double("confidence", 0.99, 0.5, 0.999999,
                        "covariance belief: chi-square ellipsoid at this level"),
      ParamSpec::Double("mvee_tolerance", 1e-3, 1e-12, 1.0,
                        "mvee belief: volume within (1 + tol)^(n/2) of the particles' MVEE"),
      ParamSpec::Int("seed", 0, 0, static_cast<long long>(kMaxSeed),
                     "random stream seed (the runner overrides it per trial with SetSeed)"),
  };
  info.factory = [](const SystemModel& model,
                    const ParamValues& params) -> std::unique_ptr<Estimator> {
    PfOptions options;
    options.particles = static_cast<int>(params.GetInt("particles"));
    options.resample_threshold = params.GetDouble("resample_threshold");
    options.likelihood = params.GetString("likelihood") == "bounded" ? PfLikelihood::kBounded
                                                                     : PfLikelihood::kGaussian;
    options.floor = params.GetDouble("floor");
    options.roughening = params.GetDouble("roughening");
    options.progressive = params.GetBool("progressive");
    options.belief = params.GetString("belief") == "mvee" ? PfBelief::kMvee : PfBelief::kCovariance;
    options.confidence = params.GetDouble("confidence");
    options.mvee_tolerance = params.GetDouble("mvee_tolerance");
    options.seed = static_cast<std::uint64_t>(params.GetInt("seed"));
    return std::make_unique<ParticleFilter>(model, options);
  };
  registry.Add(std::move(info));
}

}  // namespace bb
