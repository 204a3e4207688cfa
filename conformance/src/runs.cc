#include "runs.h"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cctype>
#include <cstring>
#include <exception>

#include "bb/core/random.h"
#include "bb/envs/noise.h"
#include "bb/envs/scenario.h"
#include "bb/envs/simulate.h"

namespace bb::conformance::internal {
namespace {

const char* PhaseName(Phase phase) { return phase == Phase::kUpdate ? "update" : "predict"; }

// Contract runs are short: they check the interface, not the filter's accuracy.
constexpr int kMissingEvery = 7;

Trajectory ContractTrajectory(int steps, std::uint64_t seed) {
  Rng rng = MakeRng(seed, {Id("contract-observations")});
  Trajectory out;
  out.inputs = Mat::Constant(1, steps, 0.1);
  out.observations.resize(2, steps);
  out.observed.assign(static_cast<std::size_t>(steps), 1);
  out.times.resize(static_cast<std::size_t>(steps));
  for (int t = 0; t < steps; ++t) {
    out.times[static_cast<std::size_t>(t)] = t;
    out.observations(0, t) = Uniform(rng, -1, 1);
    out.observations(1, t) = Uniform(rng, -1, 1);
    if (t % kMissingEvery == 3) out.observed[static_cast<std::size_t>(t)] = 0;
  }
  return out;
}

}  // namespace

SystemModel ContractModel(bool box_noise) {
  LinearModel model;
  model.A.resize(3, 3);
  model.A << 0.9, 0.1, 0.0, -0.1, 0.8, 0.2, 0.0, 0.0, 0.7;
  model.B = Mat::Ones(3, 1);
  model.C.resize(2, 3);
  model.C << 1, 0, 0, 0, 1, 1;
  if (box_noise) {
    model.process_noise = NoiseBound::MakeBox(Vec::Constant(3, 0.05));
    model.observation_noise = NoiseBound::MakeBox(Vec::Constant(2, 0.1));
  } else {
    model.process_noise = NoiseBound::MakeEllipsoid(0.01 * Mat::Identity(3, 3));
    model.observation_noise = NoiseBound::MakeEllipsoid(0.02 * Mat::Identity(2, 2));
  }
  model.initial_set = Ellipsoid(Vec::Zero(3), Mat::Identity(3, 3));
  return model;
}

RunCase ContractRun(bool box_noise, const ConformanceOptions& options) {
  return {box_noise ? "contract/box" : "contract/ellipsoid", ContractModel(box_noise),
          ContractTrajectory(options.steps, options.seed)};
}

std::vector<RunCase> RunCases(const EstimatorInfo& info, const ConformanceOptions& options) {
  std::vector<RunCase> out = {ContractRun(true, options), ContractRun(false, options)};
  const auto noise = MakeNoiseGenerator("uniform", {});
  for (const ScenarioCase& c : ScenarioCases()) {
    if (!c.linear && !info.accepts_nonlinear) continue;
    if (options.known_failures.contains(c.label)) continue;
    const auto scenario = MakeScenario(c.scenario, c.params);
    Rng rng = MakeRng(options.seed, {Id("runs"), Id(c.label)});
    out.push_back(
        {c.label, scenario->model(),
         Simulate(*scenario, *noise,
                  {.steps = options.steps, .missing_probability = options.missing_probability},
                  rng)});
  }
  return out;
}

void StepAudit::Violations::Add(const std::string& message) {
  if (count++ == 0) first = message;
}

StepAudit::StepAudit(const EstimatorInfo& info, int state_dim) : info_(info), n_(state_dim) {}

template <typename At>
void StepAudit::CheckBelief(const Estimator& estimator, const At& at) {
  const Belief& belief = estimator.belief();
  if (belief.set.center().size() != n_ || belief.set.shape().rows() != n_ ||
      belief.set.shape().cols() != n_) {
    size_.Add(fmt::format("{}: belief has centre size {} and shape {} x {}, the state {}", at(),
                          belief.set.center().size(), belief.set.shape().rows(),
                          belief.set.shape().cols(), n_));
    return;
  }
  if (!belief.set.center().allFinite() || !AllFinite(belief.set.shape())) {
    finite_.Add(fmt::format("{}: centre or shape not finite", at()));
  } else if (!IsSymmetricPsd(belief.set.shape())) {
    const Mat& p = belief.set.shape();
    const Eigen::SelfAdjointEigenSolver<Mat> eig((p + p.transpose()) / 2);
    psd_.Add(
        fmt::format("{}: shape not symmetric PSD (asymmetry {:.3g}, eigenvalues in [{:.3g}, "
                    "{:.3g}])",
                    at(), (p - p.transpose()).cwiseAbs().maxCoeff(), eig.eigenvalues().minCoeff(),
                    eig.eigenvalues().maxCoeff()));
  }
  if (belief.guarantee != info_.guarantee) {
    label_.Add(fmt::format("{}: belief guarantee {}, EstimatorInfo says {}", at(),
                           ToString(belief.guarantee), ToString(info_.guarantee)));
  } else if (belief.guarantee == Guarantee::kGuaranteed && belief.level != 1.0) {
    label_.Add(
        fmt::format("{}: a guaranteed belief must have level 1, has {}", at(), belief.level));
  } else if (!(belief.level >= 0 && belief.level <= 1)) {
    label_.Add(fmt::format("{}: level {} outside [0, 1]", at(), belief.level));
  } else if (belief.level != level_) {
    label_.Add(
        fmt::format("{}: level changed from {} (after Reset) to {}", at(), level_, belief.level));
  }
}

void StepAudit::CheckReset(const Estimator& estimator, std::string_view where) {
  level_ = estimator.belief().level;
  CheckBelief(estimator, [&] { return fmt::format("{}, after Reset", where); });
}

void StepAudit::Check(const Estimator& estimator, StepStatus returned, Phase phase, int t,
                      std::string_view where) {
  ++steps_;
  // Formatted only when a violation is recorded: Check runs after every step.
  const auto at = [&] { return fmt::format("{}, {} at t={}", where, PhaseName(phase), t); };
  const int code = static_cast<int>(returned);
  if (code < static_cast<int>(StepStatus::kOk) ||
      code > static_cast<int>(StepStatus::kSolverFailed)) {
    status_.Add(fmt::format("{}: status {} is not a StepStatus", at(), code));
  } else if (returned != estimator.status()) {
    status_.Add(fmt::format("{}: returned {}, status() says {}", at(), ToString(returned),
                            ToString(estimator.status())));
  }
  CheckBelief(estimator, at);
}

void StepAudit::NoteException(const StepException& exception, std::string_view where) {
  exception_.Add(fmt::format("{}, {} at t={}: threw '{}' (expected outcomes are statuses)", where,
                             PhaseName(exception.phase), exception.t, exception.message));
}

void StepAudit::Expect() const {
  EXPECT_EQ(exception_.count, 0) << info_.name << ": " << exception_.first;
  EXPECT_EQ(status_.count, 0) << info_.name << ": invalid statuses, first: " << status_.first;
  EXPECT_EQ(size_.count, 0) << info_.name << ": wrong belief sizes, first: " << size_.first;
  EXPECT_EQ(finite_.count, 0) << info_.name << ": non-finite beliefs, first: " << finite_.first;
  EXPECT_EQ(psd_.count, 0) << info_.name << ": shapes not PSD, first: " << psd_.first;
  EXPECT_EQ(label_.count, 0) << info_.name << ": guarantee or level inconsistent with the "
                             << "EstimatorInfo, first: " << label_.first;
}

RunHistory Run(Estimator& estimator, const RunCase& run, std::uint64_t seed, StepAudit* audit) {
  RunHistory history;
  auto keep = [&](StepStatus status) {
    history.centers.push_back(estimator.belief().set.center());
    history.shapes.push_back(estimator.belief().set.shape());
    history.statuses.push_back(status);
  };
  estimator.SetSeed(seed);
  estimator.Reset(run.model.initial_set());
  if (audit) audit->CheckReset(estimator, run.label);
  keep(estimator.status());
  const std::optional<StepException> exception =
      StepThroughCatching(estimator, run.trajectory, [&](Phase phase, int t, StepStatus status) {
        if (audit) audit->Check(estimator, status, phase, t, run.label);
        keep(status);
        return true;
      });
  if (exception) {
    if (audit) audit->NoteException(*exception, run.label);
    history.completed = false;
  }
  return history;
}

bool BitIdentical(const Mat& a, const Mat& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() &&
         (a.size() == 0 || std::memcmp(a.data(), b.data(),
                                       static_cast<std::size_t>(a.size()) * sizeof(double)) == 0);
}

bool BitIdentical(const Vec& a, const Vec& b) {
  return a.size() == b.size() &&
         (a.size() == 0 || std::memcmp(a.data(), b.data(),
                                       static_cast<std::size_t>(a.size()) * sizeof(double)) == 0);
}

std::string Sanitize(std::string_view text) {
  std::string out(text);
  for (char& c : out) {
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  }
  return out;
}

std::uint64_t Id(std::string_view text) { return StableHash(text); }

TimeBox::TimeBox(double seconds, int min_trials)
    : start_(std::chrono::steady_clock::now()), seconds_(seconds), min_trials_(min_trials) {}

bool TimeBox::MayStart(int trials_done) const {
  return trials_done < min_trials_ || seconds_ <= 0 || elapsed() < seconds_;
}

double TimeBox::elapsed() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

void Record(const std::string& key, double value) {
  ::testing::Test::RecordProperty(key, fmt::format("{:.6g}", value));
}

void Record(const std::string& key, const std::string& value) {
  ::testing::Test::RecordProperty(key, value);
}

}  // namespace bb::conformance::internal
