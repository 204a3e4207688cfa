// The interface checks: API contract, missing observations, determinism, shapes, allocations.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <iostream>
#include <limits>
#include <stdexcept>

#include "bb/conformance/alloc_counter.h"
#include "bb/conformance/estimator_conformance.h"
#include "bb/core/random.h"
#include "runs.h"

namespace bb::conformance {
namespace {

using internal::Phase;
using internal::RunCase;

// The initial set's centre and the ends of its principal semi-axes: points x_0 may be.
std::vector<Vec> InitialSetPoints(const Ellipsoid& set) {
  std::vector<Vec> points = {set.center()};
  const Eigen::SelfAdjointEigenSolver<Mat> eig(set.shape());
  for (int i = 0; i < set.dim(); ++i) {
    const double radius = std::sqrt(std::max(0.0, eig.eigenvalues()(i)));
    for (const double sign : {-1.0, 1.0}) {
      points.push_back(set.center() + sign * radius * eig.eigenvectors().col(i));
    }
  }
  return points;
}

// After Reset: a guaranteed set must hold every possible x_0; a confidence set is centred in it.
void ExpectInitialSetCovered(const Belief& belief, const Ellipsoid& initial,
                             std::string_view name) {
  if (belief.set.dim() != initial.dim()) return;  // reported by the audit
  if (belief.guarantee == Guarantee::kGuaranteed) {
    for (const Vec& x : InitialSetPoints(initial)) {
      EXPECT_TRUE(belief.set.Contains(x))
          << name << ": after Reset the guaranteed belief misses the initial-set point "
          << x.transpose() << " (normalised distance " << belief.set.NormalizedDistance(x) << ")";
    }
  } else {
    EXPECT_TRUE(initial.Contains(belief.set.center()))
        << name << ": after Reset the belief centre " << belief.set.center().transpose()
        << " lies outside the initial set";
  }
}

std::string Describe(const internal::RunHistory& a, const internal::RunHistory& b) {
  const std::size_t n = std::min(a.centers.size(), b.centers.size());
  for (std::size_t k = 0; k < n; ++k) {
    const bool same = internal::BitIdentical(a.centers[k], b.centers[k]) &&
                      internal::BitIdentical(a.shapes[k], b.shapes[k]) &&
                      a.statuses[k] == b.statuses[k];
    if (!same) {
      // Entry 0 is the belief after Reset; then update, predict, update, ...
      return fmt::format(
          "first difference at belief {} (0 = after Reset, then update and predict "
          "alternately): centre difference {:.3g}, shape difference {:.3g}",
          k,
          a.centers[k].size() == b.centers[k].size()
              ? (a.centers[k] - b.centers[k]).cwiseAbs().maxCoeff()
              : std::numeric_limits<double>::infinity(),
          a.shapes[k].size() == b.shapes[k].size()
              ? (a.shapes[k] - b.shapes[k]).cwiseAbs().maxCoeff()
              : std::numeric_limits<double>::infinity());
    }
  }
  if (a.centers.size() != b.centers.size()) {
    return fmt::format("runs of different lengths ({} and {} beliefs)", a.centers.size(),
                       b.centers.size());
  }
  return "";
}

}  // namespace

void CheckApiContract(const Registry& registry, std::string_view estimator,
                      const ConformanceOptions& raw_options) {
  const ConformanceOptions options = raw_options.ResolvedFor(estimator);
  const EstimatorInfo& info = registry.Info(estimator);
  for (const bool box : {true, false}) {
    const RunCase run = internal::ContractRun(box, options);
    SCOPED_TRACE(run.label);
    auto e = registry.Create(estimator, run.model, options.params);
    ASSERT_NE(e, nullptr) << estimator << ": the factory returned null";
    EXPECT_EQ(e->state_dim(), 3) << estimator;
    EXPECT_EQ(e->input_dim(), 1) << estimator;
    EXPECT_EQ(e->obs_dim(), 2) << estimator;
    ASSERT_TRUE(e->state_dim() == 3 && e->input_dim() == 1 && e->obs_dim() == 2);
    EXPECT_THROW(e->Reset(Ellipsoid(2)), std::invalid_argument) << estimator;
    EXPECT_THROW(e->Reset(Ellipsoid(4)), std::invalid_argument) << estimator;

    internal::StepAudit audit(info, 3);
    e->SetSeed(options.seed);
    e->Reset(run.model.initial_set());
    audit.CheckReset(*e, run.label);
    EXPECT_EQ(e->status(), StepStatus::kOk) << estimator << ": status after Reset";
    ExpectInitialSetCovered(e->belief(), run.model.initial_set(), estimator);

    EXPECT_THROW(e->Predict(Vec::Zero(2)), std::invalid_argument) << estimator;
    EXPECT_THROW(e->Predict(Vec::Zero(0)), std::invalid_argument) << estimator;
    EXPECT_THROW(e->Update(Vec::Zero(3)), std::invalid_argument) << estimator;
    EXPECT_THROW(e->Update(Vec::Zero(1)), std::invalid_argument) << estimator;
    for (const double bad :
         {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
      Vec y = Vec::Zero(2);
      y(1) = bad;
      EXPECT_THROW(e->Update(y), std::invalid_argument) << estimator << ": y = " << y.transpose();
    }

    // A whole run (data that may contradict the bounds): statuses, no exception.
    internal::Run(*e, run, options.seed, &audit);
    audit.Expect();
  }
}

void CheckMissingObservation(const Registry& registry, std::string_view estimator,
                             const ConformanceOptions& raw_options) {
  const ConformanceOptions options = raw_options.ResolvedFor(estimator);
  for (const bool box : {true, false}) {
    const SystemModel model = internal::ContractModel(box);
    SCOPED_TRACE(box ? "contract/box" : "contract/ellipsoid");
    auto e = registry.Create(estimator, model, options.params);
    e->SetSeed(options.seed);
    e->Reset(model.initial_set());
    const Vec y = Vec::Constant(2, 0.05);  // consistent with the bounds: C x = y for x = 0.05 e_1
    for (int t = 0; t < 4; ++t) {
      if (t == 2) e->Update(y);
      e->Predict(Vec::Constant(1, 0.3));
      const Vec center = e->belief().set.center();
      const Mat shape = e->belief().set.shape();
      // Several missing observations in a row must all leave the prediction.
      for (int k = 0; k < 3; ++k) {
        EXPECT_EQ(e->UpdateMissing(), StepStatus::kOk) << estimator << " t=" << t << " k=" << k;
        EXPECT_EQ(e->status(), StepStatus::kOk) << estimator;
        EXPECT_TRUE(internal::BitIdentical(e->belief().set.center(), center))
            << estimator << ": UpdateMissing moved the centre (t=" << t << ", k=" << k << ")";
        EXPECT_TRUE(internal::BitIdentical(e->belief().set.shape(), shape))
            << estimator << ": UpdateMissing changed the shape (t=" << t << ", k=" << k << ")";
      }
    }
  }
}

void CheckDeterminism(const Registry& registry, std::string_view estimator,
                      const ConformanceOptions& raw_options) {
  const ConformanceOptions options = raw_options.ResolvedFor(estimator);
  const EstimatorInfo& info = registry.Info(estimator);
  for (const RunCase& run : internal::RunCases(info, options)) {
    SCOPED_TRACE(run.label);
    const std::uint64_t seed =
        MakeRng(options.seed, {internal::Id("seed"), internal::Id(run.label)})();
    auto e = registry.Create(estimator, run.model, options.params);
    const internal::RunHistory first = internal::Run(*e, run, seed, nullptr);
    const internal::RunHistory again = internal::Run(*e, run, seed, nullptr);
    auto fresh_estimator = registry.Create(estimator, run.model, options.params);
    const internal::RunHistory fresh = internal::Run(*fresh_estimator, run, seed, nullptr);
    const std::string same_instance = Describe(first, again);
    EXPECT_TRUE(same_instance.empty())
        << estimator << " on " << run.label
        << ": SetSeed + Reset + the same data twice on one instance are not bit-identical; "
        << same_instance;
    const std::string fresh_instance = Describe(first, fresh);
    EXPECT_TRUE(fresh_instance.empty())
        << estimator << " on " << run.label
        << ": a fresh instance with the same seed and data is not bit-identical; "
        << fresh_instance;
  }
}

void CheckShapes(const Registry& registry, std::string_view estimator,
                 const ConformanceOptions& raw_options) {
  const ConformanceOptions options = raw_options.ResolvedFor(estimator);
  const EstimatorInfo& info = registry.Info(estimator);
  std::int64_t steps = 0;
  for (const RunCase& run : internal::RunCases(info, options)) {
    SCOPED_TRACE(run.label);
    auto e = registry.Create(estimator, run.model, options.params);
    internal::StepAudit audit(info, run.model.state_dim());
    internal::Run(*e, run, options.seed, &audit);
    audit.Expect();
    steps += audit.steps();
  }
  internal::Record("steps", static_cast<double>(steps));
}

void CheckNoAllocation(const Registry& registry, std::string_view estimator,
                       const ConformanceOptions& raw_options) {
  const ConformanceOptions options = raw_options.ResolvedFor(estimator);
  const EstimatorInfo& info = registry.Info(estimator);
  const std::vector<RunCase> runs = internal::RunCases(info, options);
  if (!registry.Create(estimator, runs.front().model, options.params)->allocation_free()) {
    GTEST_SKIP() << estimator << " declares allocation_free() == false";
  }
  for (const RunCase& run : runs) {
    auto e = registry.Create(estimator, run.model, options.params);
    if (!e->allocation_free()) {
      std::cout << "[ conformance ] " << estimator << " on " << run.label
                << ": allocation_free() is false for this model, not counted\n";
      continue;
    }
    e->SetSeed(options.seed);
    e->Reset(run.model.initial_set());
    const Trajectory& traj = run.trajectory;
    std::int64_t allocations = 0;
    std::string first;
    // Counted from the end of one visit to the end of the next: exactly one estimator call.
    std::int64_t before = AllocationCount();
    const auto exception =
        internal::StepThroughCatching(*e, traj, [&](Phase phase, int t, StepStatus /*status*/) {
          const std::int64_t made = AllocationCount() - before;
          if (made > 0 && allocations == 0) {
            first = fmt::format("{} at t={}", phase == Phase::kUpdate ? "update" : "predict", t);
          }
          allocations += made;
          before = AllocationCount();
          return true;
        });
    ASSERT_FALSE(exception.has_value())
        << estimator << " on " << run.label << ": " << exception->message;
    EXPECT_EQ(allocations, 0) << estimator << " on " << run.label
                              << " declares allocation_free() but allocated per step; first in "
                              << first;
  }
}

}  // namespace bb::conformance
