// pf: the bootstrap particle filter (Gordon, Salmond and Smith 1993) on the UBB model, with
// systematic resampling (Kitagawa 1996) and a belief set that is either the weighted-covariance
// chi-square ellipsoid or the minimum-volume ellipsoid enclosing the particles (core/mvee.h).
// See docs/estimators/pf.md.
//
// The particle filter's noise model: x_0 uniform in the initial set, w uniform in its bound
// (the box or the ellipsoid), v uniform in its bound (`bounded` likelihood) or Gaussian with the
// moment-matched covariance (`gaussian`). Its belief is a confidence set under that model, never
// a guarantee: a finite cloud of samples can miss any state of positive posterior probability.
#pragma once

#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

#include "bb/core/mvee.h"
#include "bb/core/random.h"
#include "bb/core/system_model.h"
#include "bb/estimators/estimator.h"
#include "bb/estimators/registry.h"

namespace bb {

enum class PfLikelihood {
  kBounded,   // uniform on the observation bound, with a floor outside it
  kGaussian,  // N(0, Rc), Rc the covariance of the uniform distribution on the bound
};
enum class PfBelief {
  kCovariance,  // E(mean, chi2_n(confidence) Sigma), weighted mean and covariance
  kMvee,        // the minimum-volume ellipsoid enclosing every particle (Khachiyan)
};

std::string_view ToString(PfLikelihood likelihood);
std::string_view ToString(PfBelief belief);

// The default `floor` of the bounded likelihood: a particle whose predicted observation misses
// the bound by a gauge g > 1 gets the relative likelihood floor * exp(-(g^2 - 1) / 2) instead of
// 0. With 1e-6, one consistent particle outweighs 10^4 inconsistent ones by a factor 100 or more
// (so the floor barely biases a consistent step), and when no particle is consistent the nearest
// ones (smallest gauge) dominate, so the filter moves towards the data instead of dying.
inline constexpr double kPfDefaultFloor = 1e-6;

// Progressive correction (ParticleFilter): at most this many stages per Update. Each stage keeps
// ESS >= resample_threshold N, so 16 stages at the default threshold 0.5 cover an update whose
// single-stage ESS would be about 0.5^16 N, fewer than one particle in 60 000 (the first update on
// constant-velocity needs about 6). Each stage costs one more likelihood pass over the particles.
inline constexpr int kPfMaxStages = 16;
// Bisection steps for a stage exponent: 2^-10 of the exponent left, ample since ESS(a) is smooth
// and the stage only needs ESS near resample_threshold N; each step is one pass of N exps.
inline constexpr int kPfStageBisections = 10;

struct PfOptions {
  int particles = 1000;             // N >= 1
  double resample_threshold = 0.5;  // resample when ESS < threshold N; in [0, 1]
  // The default is gaussian: see docs/estimators/pf.md for the measured containment rates that
  // decided it (the bounded likelihood loses most particles at its sharp edges).
  PfLikelihood likelihood = PfLikelihood::kGaussian;
  double floor = kPfDefaultFloor;  // bounded likelihood floor; in [0, 1)
  // Gordon et al.'s K (jitter after resampling); >= 0, 0 = off. The default 0.2 is their value;
  // docs/estimators/pf.md shows what it buys against sample impoverishment.
  double roughening = 0.2;
  // Progressive correction (Oudjane and Musso 2000): when the update would leave the effective
  // sample size below resample_threshold N, the likelihood is applied in stages (see
  // ParticleFilter). Without it the first update on a wide initial set keeps a handful of
  // particles, and the covariance belief under-covers for tens of steps (docs/estimators/pf.md).
  // Off by default: each stage roughens the cloud again, which fixes that transient at n = 4 but
  // diffuses the cloud where updates are informative in more dimensions (random-stable n = 8:
  // RMSE 0.89 staged vs 0.19 single-stage, and 10x the cost), see docs/estimators/pf.md.
  bool progressive = false;
  PfBelief belief = PfBelief::kCovariance;
  double confidence = 0.99;      // covariance belief level; in (0, 1)
  double mvee_tolerance = 1e-3;  // Khachiyan's epsilon for the mvee belief; > 0
  std::uint64_t seed = 0;        // used until SetSeed is called
  // Throws std::invalid_argument naming the first invalid field.
  void Validate() const;
};

// The per-particle work of the filter: the noise sampler for w and the observation likelihood,
// bound to a model. Allocation-free after construction (it owns its small workspaces, so one
// kernel serves one thread).
class ParticleKernel {
 public:
  // Throws std::invalid_argument for floor outside [0, 1).
  ParticleKernel(const SystemModel& model, PfLikelihood likelihood, double floor = kPfDefaultFloor);

  const SystemModel& model() const { return model_; }
  PfLikelihood likelihood() const { return likelihood_; }

  // out = f(x, u) + w with w uniform in the process-noise bound: independent U(-q_i, q_i) for a
  // box, uniform in E(0, Q) (a uniform point of the unit ball mapped by a factor of Q, in its
  // range when Q is singular) for an ellipsoid.
  void Propagate(const VecRef& x, const VecRef& u, Rng& rng, Eigen::Ref<Vec> out);

  // log p(y | x) up to an additive constant, with v = y - h(x):
  //  bounded:  0 when the gauge g(v) of the observation bound is <= 1 + kContainmentTol (v inside
  //            the bound; exactly 0, so callers can test consistency by `== 0`), else
  //            log(floor) - (g^2 - 1) / 2 (-infinity for floor = 0).
  //  gaussian: -v^T Rc^-1 v / 2 with Rc the moment-matched covariance.
  // A degenerate bound direction (a zero half-width or a singular R) is given a semi-axis of
  // sqrt(kRankTol) times the largest one instead of zero, so the gauge stays finite; a bound that
  // is exactly {0} gives 0 for v = 0 and -infinity otherwise.
  double LogLikelihood(const VecRef& x, const VecRef& y);

 private:
  void SampleUnitBall(Rng& rng, Eigen::Ref<Vec> z);

  SystemModel model_;
  PfLikelihood likelihood_;
  double log_floor_;
  // Process noise: box half-widths, or a factor F (n x k) of the ellipsoid with F F^T = Q.
  bool process_box_;
  Vec process_half_widths_;
  Mat process_factor_;
  Vec ball_;  // k
  // Observation: per-coordinate inverse scales (box) or a whitening matrix (ellipsoid) such that
  // the gauge (bounded) or the Mahalanobis norm (gaussian) of v is |scale v|.
  bool obs_box_;
  bool obs_exact_;  // the bound is {0}
  Vec obs_inverse_scale_;
  Mat obs_whitening_;
  double gaussian_factor_;  // 1 (bounded) or the moment-matching factor (gaussian) on |scale v|^2
  Vec predicted_;           // h(x), p
  Vec innovation_;          // p
  Vec whitened_;            // p
};

// One particle's propagate-and-weigh, the unit against which the filter's per-step cost is
// measured (the benchmark target: pf with N particles within 10x of N of these): x_out = f(x, u)
// + w, then LogLikelihood(x_out, y). The filter's Predict calls kernel.Propagate and its Update
// calls kernel.LogLikelihood once per particle, exactly as here; everything else it does per step
// (weight normalisation, resampling, the belief) is the overhead the ratio measures.
double PropagateAndWeigh(ParticleKernel& kernel, const VecRef& x, const VecRef& u, const VecRef& y,
                         Rng& rng, Eigen::Ref<Vec> x_out);

// Systematic resampling (Kitagawa 1996; Douc, Cappe and Moulines 2005): with T = sum_i w_i,
// output k (k = 0 .. K-1, K = indices.size()) is the particle whose cumulative-weight interval
// [W_{i-1}, W_i) contains (k + offset) T / K. Each particle is drawn floor(K w_i / T) or
// ceil(K w_i / T) times (in exact arithmetic), in increasing order, and never when w_i = 0; over
// offset ~ U[0, 1) the expected count is K w_i / T. Requires w_i >= 0 with T > 0 and offset in
// [0, 1) (std::invalid_argument otherwise; the weights are not checked, O(1)). Allocation-free.
void SystematicResample(std::span<const double> weights, double offset, std::span<int> indices);

// The filter. Exposed (rather than only through the registry) so tests and tools can look at the
// particles; construct it through the registry ("pf") in ordinary use.
//
// Step order (estimator.h): Update(y) weighs the particles by LogLikelihood, normalises, and
// resamples (systematic, then optional roughening) when the effective sample size 1 / sum w_i^2
// falls below resample_threshold N; Predict(u) propagates every particle through f with a fresh
// noise sample. The belief is recomputed after each call.
//
// Progressive correction (options.progressive, 0 < resample_threshold < 1; Oudjane and Musso
// 2000; Musso, Oudjane and Le Gland 2001, sec. 12.5): when weighing by the whole likelihood L
// would give ESS < resample_threshold N, Update applies L^a_1, L^a_2, ... (sum a_k = 1) instead:
// each a_k is the largest exponent (bisection, to 2^-kPfStageBisections of what is left) whose
// weights keep ESS >= resample_threshold N; after each stage the particles are resampled and
// roughened, and their log-likelihoods recomputed. ESS(a) is non-increasing in a, since
// d log ESS / da = 2 (E_a[l] - E_2a[l]) <= 0 (E_b the mean of l under weights w exp(b l)). At most
// kPfMaxStages stages; what is left then is applied at once. The product of the stages is L, so
// the target posterior is unchanged; what changes is that the particles move (roughening) towards
// the likelihood between stages instead of all but a few being discarded at once.
//
// Determinism: all randomness comes from one stream MakeRng(seed, {StableHash("pf")}); Reset and
// SetSeed restart it, so two runs from the same seed and data are bit-identical.
//
// Statuses: Update returns kInconsistent under the bounded likelihood when no particle with
// positive weight is consistent with y (every likelihood is on the floor); the floored weights are
// used anyway and the filter keeps going. It returns kDegenerate when every weight vanishes
// (floor 0 or a -infinity log-likelihood everywhere; the weights are then left unchanged) or when
// the particles are no longer finite (the belief is then left as it was).
//
// Allocation-free per step after construction: particles, weights, resampling indices and the
// belief's workspaces (including the MVEE solver) are sized once.
class ParticleFilter final : public Estimator {
 public:
  // Throws std::invalid_argument for invalid options.
  ParticleFilter(const SystemModel& model, const PfOptions& options);

  const PfOptions& options() const { return options_; }
  // n x N, one particle per column, and their normalised weights.
  const Mat& particles() const { return particles_; }
  const Vec& weights() const { return weights_; }
  // 1 / sum w_i^2 after the most recent Update (after its last progressive-correction stage,
  // before the final resampling decision), N after Reset.
  double effective_sample_size() const { return ess_; }
  // Whether the most recent Update resampled (in a progressive-correction stage or at the end).
  bool resampled() const { return resampled_; }
  // Progressive-correction stages of the most recent Update that were followed by a resampling
  // (0 when the whole likelihood was applied at once; at most kPfMaxStages).
  int correction_stages() const { return stages_; }
  // The level reported with the mvee belief: 1 - n (n + 3) / (2 (N + 1)), clipped at 0. An
  // ellipsoid in R^n has d = n (n + 3) / 2 parameters, so the MVEE of N exchangeable draws has at
  // most d support points and a further draw falls outside it with probability at most
  // d / (N + 1) (the scenario approach, Calafiore and Campi 2006). It is nominal: the particles
  // are weighted and resampled, not exchangeable draws from the true posterior.
  double MveeLevel() const;
  // The most recent MVEE report (mvee belief only).
  const MveeReport& mvee_report() const { return mvee_report_; }

 private:
  void DoReset(const Ellipsoid& initial_set) override;
  StepStatus DoPredict(const VecRef& u) override;
  StepStatus DoUpdate(const VecRef& y) override;
  StepStatus DoUpdateMissing() override { return StepStatus::kOk; }
  void DoSetSeed(std::uint64_t seed) override;

  // 1 / sum_i (w_i exp(a (l_i - l_max)))^2 after normalisation, from log_likelihoods_.
  double EssAt(double a, double l_max) const;
  void Resample();
  void Roughen();
  StepStatus Publish();

  PfOptions options_;
  ParticleKernel kernel_;
  std::uint64_t seed_;
  Rng rng_;
  int count_;    // N
  double chi2_;  // chi2_n quantile at the confidence level
  Mat particles_;
  Mat next_;
  Vec weights_;
  Vec log_likelihoods_;
  std::vector<int> indices_;
  double ess_ = 0;
  bool resampled_ = false;
  int stages_ = 0;
  // Belief workspaces.
  Vec mean_;
  Mat centered_;
  Mat scaled_;
  Mat covariance_;
  MveeSolver mvee_;
  MveeReport mvee_report_;
};

// Adds "pf" with its parameters to the registry (accepts nonlinear models).
void RegisterParticleFilter(Registry& registry);

}  // namespace bb
