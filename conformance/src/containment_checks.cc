// The claim checks: zero misses for guaranteed estimators; containment rate and ANEES for
// confidence sets.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <boost/math/distributions/chi_squared.hpp>
#include <cmath>
#include <iostream>
#include <limits>

#include "bb/conformance/estimator_conformance.h"
#include "bb/core/containment.h"
#include "bb/core/random.h"
#include "bb/envs/noise.h"
#include "bb/envs/scenario.h"
#include "bb/envs/simulate.h"
#include "bb/verify/clopper_pearson.h"
#include "bb/verify/step_record.h"
#include "runs.h"

namespace bb::conformance {
namespace {

using internal::Id;
using internal::Phase;

// Steps of the short run that tells whether a belief depends on SetSeed. A sampling estimator
// differs from the first step on; 10 steps leave room for one that samples only when resampling.
constexpr int kSeedProbeSteps = 10;

// The matched bounds of AneesInsideChiSquareBand agree with the truncated-Gaussian covariance up
// to the round-off of a square root and a product (a few ulps); 1e-12 relative catches a changed
// convention in NoiseBound::UniformCovariance, which would make the check meaningless.
constexpr double kMatchTol = 1e-12;

// A bound whose uniform-distribution covariance is the covariance of the truncated-gaussian
// generator with this sigma on `bound` (box: diag(q_i^2 / 3); ellipsoid in R^d: Q / (d + 2)).
NoiseBound MatchedBound(const NoiseBound& bound, double sigma) {
  const Mat cov = TruncatedGaussianCovariance(bound, sigma);
  if (bound.is_box()) return NoiseBound::MakeBox((3 * cov.diagonal()).cwiseSqrt());
  return NoiseBound::MakeEllipsoid((bound.dim() + 2.0) * cov);
}

// True when two seeds give different beliefs on the same data: a sampling estimator.
bool DependsOnSeed(Estimator& estimator, const Scenario& scenario, const SystemModel& model,
                   const ConformanceOptions& options) {
  const auto noise = MakeNoiseGenerator("uniform", {});
  Rng rng = MakeRng(options.seed, {Id("seed-probe")});
  const internal::RunCase run{"seed probe", model,
                              Simulate(scenario, *noise, {.steps = kSeedProbeSteps}, rng)};
  const internal::RunHistory a = internal::Run(estimator, run, 1, nullptr);
  const internal::RunHistory b = internal::Run(estimator, run, 2, nullptr);
  for (std::size_t k = 0; k < std::min(a.centers.size(), b.centers.size()); ++k) {
    if (!internal::BitIdentical(a.centers[k], b.centers[k]) ||
        !internal::BitIdentical(a.shapes[k], b.shapes[k])) {
      return true;
    }
  }
  return false;
}

struct StatusCounts {
  std::int64_t inconsistent = 0;
  std::int64_t degenerate = 0;
  std::int64_t solver_failed = 0;
  void Add(StepStatus status) {
    inconsistent += status == StepStatus::kInconsistent ? 1 : 0;
    degenerate += status == StepStatus::kDegenerate ? 1 : 0;
    solver_failed += status == StepStatus::kSolverFailed ? 1 : 0;
  }
};

}  // namespace

void CheckGuarantee(const Registry& registry, std::string_view estimator, const ScenarioCase& c,
                    const ConformanceOptions& raw_options) {
  const ConformanceOptions options = raw_options.ResolvedFor(estimator);
  const EstimatorInfo& info = registry.Info(estimator);
  if (info.guarantee != Guarantee::kGuaranteed) {
    GTEST_SKIP() << estimator << " declares " << ToString(info.guarantee)
                 << ": no containment guarantee to check";
  }
  if (!c.linear && !info.accepts_nonlinear) {
    GTEST_SKIP() << estimator << " does not accept nonlinear models "
                 << "(EstimatorInfo::accepts_nonlinear is false) and " << c.label
                 << " is nonlinear";
  }
  if (const auto known = options.known_failures.find(c.label);
      known != options.known_failures.end()) {
    GTEST_SKIP() << "known failure of " << estimator << " on " << c.label << ": " << known->second;
  }
  const auto scenario = MakeScenario(c.scenario, c.params);
  const SystemModel& model = scenario->model();
  const auto e = registry.Create(estimator, model, options.params);
  internal::StepAudit audit(info, model.state_dim());
  ContainmentChecker checker(model.state_dim());  // the checks of every step, allocation-free
  for (const char* noise_name : {"boundary", "vertex"}) {
    SCOPED_TRACE(noise_name);
    const auto noise = MakeNoiseGenerator(noise_name, {});
    const internal::TimeBox time_box(options.seconds_per_case / 2, options.min_trials);
    std::int64_t steps = 0, update_misses = 0, predict_misses = 0;
    double max_distance = 0;
    std::string first_miss;
    StatusCounts statuses;
    auto miss = [&](const char* phase, int trial, int t, double distance) {
      if (update_misses + predict_misses == 0) {
        first_miss = fmt::format("trial {}, {} at t={}: normalised distance {:.9g}", trial, phase,
                                 t, distance);
      }
    };
    int trial = 0;
    for (; trial < options.trials && time_box.MayStart(trial); ++trial) {
      Rng rng = MakeRng(options.seed, {Id("guarantee"), Id(c.label), Id(noise_name),
                                       static_cast<std::uint64_t>(trial)});
      const Trajectory traj = Simulate(
          *scenario, *noise,
          {.steps = options.steps, .missing_probability = options.missing_probability}, rng);
      const std::string where = fmt::format("{} {} trial {}", c.label, noise_name, trial);
      e->SetSeed(rng());
      e->Reset(model.initial_set());
      audit.CheckReset(*e, where);
      const auto exception =
          internal::StepThroughCatching(*e, traj, [&](Phase phase, int t, StepStatus status) {
            audit.Check(*e, status, phase, t, where);
            statuses.Add(status);
            if (phase == Phase::kUpdate) {
              const StepRecord record =
                  MakeRecord(e->belief(), traj.states.col(t), status, 0, t, checker);
              ++steps;
              max_distance = std::max(max_distance, record.distance);
              if (!record.contained) {
                miss("update", trial, t, record.distance);
                ++update_misses;
              }
              return true;
            }
            // The predicted set is the claim for x_{t+1}, before y_{t+1} is seen.
            const ContainmentCheck check = checker.Check(e->belief().set, traj.states.col(t + 1));
            max_distance = std::max(max_distance, check.distance);
            if (check.verdict != Containment::kContained) {
              miss("predict", trial, t, check.distance);
              ++predict_misses;
            }
            return true;
          });
      if (exception) audit.NoteException(*exception, where);
    }
    const std::string key = std::string(noise_name) + "_";
    internal::Record(key + "trials", trial);
    internal::Record(key + "steps", static_cast<double>(steps));
    internal::Record(key + "misses", static_cast<double>(update_misses + predict_misses));
    internal::Record(key + "max_distance", max_distance);
    internal::Record(key + "seconds", time_box.elapsed());
    std::cout << fmt::format(
        "[ conformance ] {} on {} under {}: {} trials{} x {} steps, {} + {} misses (update + "
        "predict), max distance {:.6f}, {} inconsistent, {} degenerate, {} solver-failed, {:.2f} "
        "s\n",
        estimator, c.label, noise_name, trial, trial < options.trials ? " (time-boxed)" : "",
        options.steps, update_misses, predict_misses, max_distance, statuses.inconsistent,
        statuses.degenerate, statuses.solver_failed, time_box.elapsed());
    EXPECT_EQ(update_misses, 0) << estimator << " declares kGuaranteed but its updated set missed "
                                << "the truth on " << c.label << " under " << noise_name << " in "
                                << update_misses << " of " << steps
                                << " steps; first: " << first_miss;
    EXPECT_EQ(predict_misses, 0) << estimator << " declares kGuaranteed but its predicted set "
                                 << "missed the next state on " << c.label << " under "
                                 << noise_name << " " << predict_misses
                                 << " times; first: " << first_miss;
    EXPECT_EQ(statuses.inconsistent, 0)
        << estimator << " reported kInconsistent on data that respect the bounds (" << c.label
        << ", " << noise_name << ")";
  }
  audit.Expect();
}

void CheckConfidenceRate(const Registry& registry, std::string_view estimator,
                         const ScenarioCase& c, const ConformanceOptions& raw_options) {
  const ConformanceOptions options = raw_options.ResolvedFor(estimator);
  const EstimatorInfo& info = registry.Info(estimator);
  if (info.guarantee != Guarantee::kConfidence) {
    GTEST_SKIP() << estimator << " declares kGuaranteed: see EstimatorGuarantee";
  }
  if (!c.linear) GTEST_SKIP() << "containment rates are checked on linear scenarios";
  const auto scenario = MakeScenario(c.scenario, c.params);
  const SystemModel& model = scenario->model();
  const auto e = registry.Create(estimator, model, options.params);
  const auto noise = MakeNoiseGenerator("uniform", {});
  internal::StepAudit audit(info, model.state_dim());
  ContainmentChecker checker(model.state_dim());  // the checks of every step, allocation-free
  const internal::TimeBox time_box(options.seconds_per_case, options.min_trials);
  std::int64_t steps = 0, contained = 0;
  double level = 0;
  int trial = 0;
  for (; trial < options.trials && time_box.MayStart(trial); ++trial) {
    Rng rng = MakeRng(options.seed,
                      {Id("confidence-rate"), Id(c.label), static_cast<std::uint64_t>(trial)});
    const Trajectory traj =
        Simulate(*scenario, *noise,
                 {.steps = options.steps, .missing_probability = options.missing_probability}, rng);
    const std::string where = fmt::format("{} uniform trial {}", c.label, trial);
    e->SetSeed(rng());
    e->Reset(model.initial_set());
    audit.CheckReset(*e, where);
    level = e->belief().level;
    const auto exception =
        internal::StepThroughCatching(*e, traj, [&](Phase phase, int t, StepStatus status) {
          audit.Check(*e, status, phase, t, where);
          if (phase == Phase::kUpdate) {
            ++steps;
            const StepRecord record =
                MakeRecord(e->belief(), traj.states.col(t), status, 0, t, checker);
            contained += record.contained ? 1 : 0;
          }
          return true;
        });
    if (exception) audit.NoteException(*exception, where);
  }
  const double rate = steps > 0 ? static_cast<double>(contained) / static_cast<double>(steps) : 0;
  const ProportionInterval ci = ClopperPearson(contained, steps);
  const double floor = options.confidence_floor * level;
  internal::Record("containment_rate", rate);
  internal::Record("ci_low", ci.low);
  internal::Record("ci_high", ci.high);
  internal::Record("level", level);
  internal::Record("floor", floor);
  internal::Record("trials", trial);
  internal::Record("steps", static_cast<double>(steps));
  std::cout << fmt::format(
      "[ conformance ] {} on {} under uniform: containment {:.4f} [{:.4f}, {:.4f}] over {} steps "
      "({} trials{}), level {}, floor {:.4f}\n",
      estimator, c.label, rate, ci.low, ci.high, steps, trial,
      trial < options.trials ? ", time-boxed" : "", level, floor);
  EXPECT_GE(rate, floor) << estimator << " on " << c.label << ": containment rate " << rate
                         << " (95% CI [" << ci.low << ", " << ci.high << "]) is below "
                         << options.confidence_floor << " x its level " << level;
  audit.Expect();
}

void CheckAnees(const Registry& registry, std::string_view estimator, const ScenarioCase& c,
                const ConformanceOptions& raw_options) {
  const ConformanceOptions options = raw_options.ResolvedFor(estimator);
  const EstimatorInfo& info = registry.Info(estimator);
  if (info.guarantee != Guarantee::kConfidence) {
    GTEST_SKIP() << estimator << " declares kGuaranteed: ANEES needs a Gaussian belief";
  }
  if (!c.linear) GTEST_SKIP() << "ANEES is checked on linear scenarios";
  if (options.anees == AneesMode::kOff) GTEST_SKIP() << "ANEES disabled by the options";
  const auto scenario = MakeScenario(c.scenario, c.params);
  const SystemModel& truth_model = scenario->model();
  SystemModel model = truth_model;
  model.linear.process_noise = MatchedBound(truth_model.process_noise(), options.anees_sigma);
  model.linear.observation_noise =
      MatchedBound(truth_model.observation_noise(), options.anees_sigma);
  const auto expect_matched = [&](const NoiseBound& matched, const NoiseBound& truth) {
    const Mat expected = TruncatedGaussianCovariance(truth, options.anees_sigma);
    return (matched.UniformCovariance() - expected).cwiseAbs().maxCoeff() <=
           kMatchTol * expected.cwiseAbs().maxCoeff();
  };
  ASSERT_TRUE(expect_matched(model.process_noise(), truth_model.process_noise()) &&
              expect_matched(model.observation_noise(), truth_model.observation_noise()))
      << "the matched bounds' uniform covariance differs from the truncated-Gaussian covariance";
  const auto e = registry.Create(estimator, model, options.params);
  e->SetSeed(options.seed);
  e->Reset(model.initial_set());
  const double level = e->belief().level;
  if (!(level > 0 && level < 1)) {
    GTEST_SKIP() << estimator << " has level " << level
                 << ": no chi-square ellipsoid, ANEES undefined";
  }
  if (options.anees == AneesMode::kAuto && DependsOnSeed(*e, *scenario, model, options)) {
    GTEST_SKIP() << estimator << "'s belief depends on SetSeed (a sampling estimator): its NEES "
                 << "is not chi-square distributed; force the check with "
                 << "EstimatorOverrides::anees = AneesMode::kOn";
  }
  const int n = model.state_dim();
  const int trials = options.anees_trials;
  const int steps = options.anees_steps;
  const double chi2_level = boost::math::quantile(boost::math::chi_squared(n), level);
  const auto noise =
      MakeNoiseGenerator("truncated-gaussian", {{"sigma", fmt::format("{}", options.anees_sigma)}});
  internal::StepAudit audit(info, n);
  std::vector<double> sums(static_cast<std::size_t>(steps), 0.0);
  for (int trial = 0; trial < trials; ++trial) {
    Rng rng = MakeRng(options.seed, {Id("anees"), Id(c.label), static_cast<std::uint64_t>(trial)});
    const Trajectory traj = Simulate(*scenario, *noise, {.steps = steps}, rng);
    const std::string where = fmt::format("{} truncated-gaussian trial {}", c.label, trial);
    e->SetSeed(rng());
    e->Reset(model.initial_set());
    audit.CheckReset(*e, where);
    const auto exception =
        internal::StepThroughCatching(*e, traj, [&](Phase phase, int t, StepStatus status) {
          audit.Check(*e, status, phase, t, where);
          if (phase == Phase::kUpdate) {
            // NEES = e^T Sigma^-1 e with Sigma = shape / chi2_n(level).
            const Vec err = traj.states.col(t) - e->belief().set.center();
            const double nees = chi2_level * err.dot(e->belief().set.shape().ldlt().solve(err));
            sums[static_cast<std::size_t>(t)] +=
                std::isfinite(nees) ? nees : std::numeric_limits<double>::infinity();
          }
          return true;
        });
    if (exception) audit.NoteException(*exception, where);
  }
  // N ANEES_t ~ chi2(N n) for a consistent Gaussian filter; Bonferroni over the T steps.
  const boost::math::chi_squared band_distribution(static_cast<double>(trials) * n);
  const double alpha_step = options.anees_alpha / steps;
  const double low = boost::math::quantile(band_distribution, alpha_step / 2) / trials;
  const double high = boost::math::quantile(band_distribution, 1 - alpha_step / 2) / trials;
  int outside = 0;
  double anees_min = std::numeric_limits<double>::infinity(), anees_max = 0, anees_sum = 0;
  std::string first_outside;
  for (int t = 0; t < steps; ++t) {
    const double anees = sums[static_cast<std::size_t>(t)] / trials;
    anees_min = std::min(anees_min, anees);
    anees_max = std::max(anees_max, anees);
    anees_sum += anees;
    if (!(anees >= low && anees <= high)) {
      if (outside++ == 0) first_outside = fmt::format("t={}: ANEES {:.4f}", t, anees);
    }
  }
  internal::Record("anees_mean", anees_sum / steps);
  internal::Record("anees_min", anees_min);
  internal::Record("anees_max", anees_max);
  internal::Record("band_low", low);
  internal::Record("band_high", high);
  std::cout << fmt::format(
      "[ conformance ] {} on {} under truncated-gaussian (sigma {}): ANEES in [{:.4f}, {:.4f}], "
      "mean {:.4f}, n = {}, band [{:.4f}, {:.4f}] ({} trials, {} steps, family-wise alpha {})\n",
      estimator, c.label, options.anees_sigma, anees_min, anees_max, anees_sum / steps, n, low,
      high, trials, steps, options.anees_alpha);
  EXPECT_EQ(outside, 0) << estimator << " on " << c.label << ": ANEES outside its chi-square band ["
                        << low << ", " << high << "] (n = " << n << ") at " << outside << " of "
                        << steps << " steps; first " << first_outside;
  audit.Expect();
}

}  // namespace bb::conformance
