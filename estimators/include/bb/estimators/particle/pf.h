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
#include <string_view>
#include <vector>

#include "bb/core/mvee.h"
#include "bb/core/random.h"
#include "bb/core/system_model.h"
#include "bb/estimators/estimator.h"
#include "bb/estimators/particle/particle_kernel.h"
#include "bb/estimators/registry.h"

namespace bb {

enum class PfBelief {
  kCovariance,  // E(mean, chi2_n(confidence) Sigma), weighted mean and covariance
  kMvee,        // the minimum-volume ellipsoid enclosing every particle (Khachiyan)
};
std::string_view ToString(PfBelief belief);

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
