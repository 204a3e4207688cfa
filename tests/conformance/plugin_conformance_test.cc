// The conformance suite as a plugin author uses it: an estimator written outside the built-ins,
// registered in the author's own Registry, checked by one BB_INSTANTIATE_ESTIMATOR_CONFORMANCE
// line. Then the suite's teeth: the same estimator with one deliberate defect at a time (and a
// Kalman filter that misstates its level) must fail the check aimed at that defect. Those checks
// run under a fake result reporter, so the failures are inspected instead of turning ctest red.
#include <gtest/gtest-spi.h>
#include <gtest/gtest.h>

#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "bb/conformance/estimator_conformance.h"
#include "bb/core/intersection.h"
#include "bb/core/minkowski.h"
#include "bb/envs/scenario.h"
#include "bb/estimators/registry.h"

namespace toy {

// What is wrong with a ToySetFilter (kNone: nothing).
enum class Defect {
  kNone,
  kShrink,            // scales the sound set by 0.9 after every step: misses the truth
  kAllocate,          // computes A P with an allocating temporary in Predict
  kNondeterministic,  // a step counter that Reset does not clear nudges the centre
  kMislabelled,       // claims level 0.95 for a guaranteed set
  kForgetsMissing,    // UpdateMissing inflates the set by 1 %
  kThrows,            // throws on data that contradict the bounds instead of a status
};

// A small set-membership filter for linear models, built from core's allocation-free set
// operations: the prediction is the minimum-trace outer bound of A E (+) W (a box W enters as its
// axis segments), the update the minimum-trace outer bound of the intersection with the
// measurement set (one strip per row for box noise, else the ellipsoidal set). Guaranteed.
class ToySetFilter final : public bb::Estimator {
 public:
  ToySetFilter(const bb::SystemModel& model, Defect defect)
      : bb::Estimator(model.state_dim(), model.input_dim(), model.obs_dim()),
        model_(model.linear),
        ct_(model.linear.C.transpose()),
        defect_(defect),
        sum_(model.state_dim(), /*max_shapes=*/2, /*max_segments=*/model.state_dim()),
        strip_(model.state_dim()),
        ellipsoidal_(model.state_dim(), model.obs_dim()),
        next_(model.state_dim()),
        ap_(model.state_dim(), model.state_dim()),
        apa_(model.state_dim(), model.state_dim()),
        saved_center_(model.state_dim()),
        saved_shape_(model.state_dim(), model.state_dim()) {}

 private:
  void DoReset(const bb::Ellipsoid& initial_set) override {
    belief_.set = initial_set;
    belief_.guarantee = bb::Guarantee::kGuaranteed;
    belief_.level = defect_ == Defect::kMislabelled ? 0.95 : 1.0;
  }

  bb::StepStatus DoPredict(const bb::VecRef& u) override {
    bb::Vec& c = belief_.set.mutable_center();
    bb::Mat& p = belief_.set.mutable_shape();
    next_.noalias() = model_.A * c;
    if (input_dim() > 0) next_.noalias() += model_.B * u;
    c = next_;
    if (defect_ == Defect::kAllocate) {
      const bb::Mat ap = model_.A * p;  // the defect: a heap-allocated temporary per step
      apa_.noalias() = ap * model_.A.transpose();
    } else {
      ap_.noalias() = model_.A * p;
      apa_.noalias() = ap_ * model_.A.transpose();
    }
    sum_.Clear();
    sum_.AddShape(apa_);
    const bb::NoiseBound& w = model_.process_noise;
    if (w.is_box()) {
      for (int i = 0; i < state_dim(); ++i) sum_.AddAxisSegment(i, w.half_widths()(i));
    } else {
      sum_.AddShape(w.ellipsoid_shape());
    }
    sum_.Finish(bb::SetCriterion::kMinTrace, p);
    if (defect_ == Defect::kNondeterministic) c(0) += 1e-12 * static_cast<double>(++calls_);
    if (defect_ == Defect::kShrink) p *= 0.9;
    return bb::StepStatus::kOk;
  }

  bb::StepStatus DoUpdate(const bb::VecRef& y) override {
    bb::Vec& c = belief_.set.mutable_center();
    bb::Mat& p = belief_.set.mutable_shape();
    saved_center_ = c;
    saved_shape_ = p;
    bool empty = false, non_finite = false;
    const bb::NoiseBound& v = model_.observation_noise;
    if (v.is_box()) {
      for (int i = 0; i < obs_dim() && !empty && !non_finite; ++i) {
        const bb::IntersectionStatus s =
            strip_.Intersect(c, p, ct_.col(i), y(i), v.half_widths()(i)).status;
        empty = s == bb::IntersectionStatus::kEmpty;
        non_finite = s == bb::IntersectionStatus::kNonFinite;
      }
    } else {
      const bb::IntersectionStatus s =
          ellipsoidal_.Intersect(c, p, model_.C, y, v.ellipsoid_shape()).status;
      empty = s == bb::IntersectionStatus::kEmpty;
      non_finite = s == bb::IntersectionStatus::kNonFinite;
    }
    if (empty || non_finite) {
      if (empty && defect_ == Defect::kThrows) throw std::runtime_error("toy: inconsistent data");
      c = saved_center_;  // keep the prediction, as sm-ellipsoid does
      p = saved_shape_;
      return empty ? bb::StepStatus::kInconsistent : bb::StepStatus::kDegenerate;
    }
    if (defect_ == Defect::kShrink) p *= 0.9;
    return bb::StepStatus::kOk;
  }

  bb::StepStatus DoUpdateMissing() override {
    if (defect_ == Defect::kForgetsMissing) belief_.set.mutable_shape() *= 1.01;
    return bb::StepStatus::kOk;
  }

  bb::LinearModel model_;
  bb::Mat ct_;  // C^T: its columns are contiguous rows of C for the strip updates
  Defect defect_;
  bb::MinkowskiSumBuilder sum_;
  bb::StripIntersector strip_;
  bb::EllipsoidalIntersector ellipsoidal_;
  bb::Vec next_;
  bb::Mat ap_, apa_;
  bb::Vec saved_center_;
  bb::Mat saved_shape_;
  long calls_ = 0;
};

void RegisterToySetFilter(bb::Registry& registry, const std::string& name, Defect defect) {
  registry.Add({
      .name = name,
      .description = "toy set-membership filter (a plugin example)",
      .guarantee = bb::Guarantee::kGuaranteed,
      .params = {},
      .accepts_nonlinear = false,
      .factory =
          [defect](const bb::SystemModel& model, const bb::ParamValues&) {
            return std::make_unique<ToySetFilter>(model, defect);
          },
  });
}

// A confidence estimator that reports a different level than its set has: wraps another
// estimator and relabels its belief.
class Relabelled final : public bb::Estimator {
 public:
  Relabelled(std::unique_ptr<bb::Estimator> inner, double level)
      : bb::Estimator(inner->state_dim(), inner->input_dim(), inner->obs_dim()),
        inner_(std::move(inner)),
        level_(level) {
    Publish();
  }

 private:
  void Publish() {
    belief_ = inner_->belief();  // same sizes after the first copy: no allocation
    belief_.level = level_;
  }
  void DoReset(const bb::Ellipsoid& initial_set) override {
    inner_->Reset(initial_set);
    Publish();
  }
  bb::StepStatus DoPredict(const bb::VecRef& u) override {
    const bb::StepStatus s = inner_->Predict(u);
    Publish();
    return s;
  }
  bb::StepStatus DoUpdate(const bb::VecRef& y) override {
    const bb::StepStatus s = inner_->Update(y);
    Publish();
    return s;
  }
  bb::StepStatus DoUpdateMissing() override {
    const bb::StepStatus s = inner_->UpdateMissing();
    Publish();
    return s;
  }
  void DoSetSeed(std::uint64_t seed) override { inner_->SetSeed(seed); }

  std::unique_ptr<bb::Estimator> inner_;
  double level_;
};

}  // namespace toy

namespace {

using bb::conformance::ConformanceOptions;
using bb::conformance::ScenarioCase;

// The plugin author's registry: a function-local static, so it outlives the tests.
const bb::Registry& PluginRegistry() {
  static const bb::Registry registry = [] {
    bb::Registry r;
    toy::RegisterToySetFilter(r, "toy-set-filter", toy::Defect::kNone);
    return r;
  }();
  return registry;
}

}  // namespace

// The one line a plugin author adds.
BB_INSTANTIATE_ESTIMATOR_CONFORMANCE(Plugin, PluginRegistry());

namespace {

// The broken variants; never instantiated as a suite (that would fail), only checked below.
const bb::Registry& BrokenRegistry() {
  static const bb::Registry registry = [] {
    bb::Registry r;
    toy::RegisterToySetFilter(r, "toy-shrunk", toy::Defect::kShrink);
    toy::RegisterToySetFilter(r, "toy-allocating", toy::Defect::kAllocate);
    toy::RegisterToySetFilter(r, "toy-nondeterministic", toy::Defect::kNondeterministic);
    toy::RegisterToySetFilter(r, "toy-mislabelled", toy::Defect::kMislabelled);
    toy::RegisterToySetFilter(r, "toy-forgets-missing", toy::Defect::kForgetsMissing);
    toy::RegisterToySetFilter(r, "toy-throws", toy::Defect::kThrows);
    // kf's set is the chi-square ellipsoid at 0.99; this one claims 0.9 for the same set.
    const bb::EstimatorInfo& kf = bb::BuiltinRegistry().Info("kf");
    r.Add({
        .name = "kf-claims-0.9",
        .description = "kf whose belief states level 0.9 for its 0.99 set",
        .guarantee = bb::Guarantee::kConfidence,
        .params = kf.params,
        .accepts_nonlinear = false,
        .factory =
            [](const bb::SystemModel& model, const bb::ParamValues&) {
              return std::make_unique<toy::Relabelled>(
                  bb::BuiltinRegistry().Create("kf", model, {{"confidence", "0.99"}}), 0.9);
            },
    });
    return r;
  }();
  return registry;
}

ScenarioCase Case(const std::string& label) {
  for (const ScenarioCase& c : bb::conformance::ScenarioCases()) {
    if (c.label == label) return c;
  }
  throw std::invalid_argument("no scenario case " + label);
}

// The failure messages `check` reports, intercepted so they do not fail this test.
std::vector<std::string> FailuresOf(const std::function<void()>& check) {
  ::testing::TestPartResultArray results;
  {
    const ::testing::ScopedFakeTestPartResultReporter reporter(
        ::testing::ScopedFakeTestPartResultReporter::INTERCEPT_ONLY_CURRENT_THREAD, &results);
    check();
  }
  std::vector<std::string> failures;
  for (int i = 0; i < results.size(); ++i) {
    if (results.GetTestPartResult(i).failed()) {
      failures.push_back(results.GetTestPartResult(i).message());
    }
  }
  return failures;
}

// True when some failure message contains `text`; prints them all otherwise.
::testing::AssertionResult AnyFailureSays(const std::vector<std::string>& failures,
                                          const std::string& text) {
  for (const std::string& f : failures) {
    if (f.find(text) != std::string::npos) return ::testing::AssertionSuccess();
  }
  ::testing::AssertionResult result = ::testing::AssertionFailure();
  result << failures.size() << " failures, none says '" << text << "':";
  for (const std::string& f : failures) result << "\n  " << f;
  return result;
}

TEST(ConformanceTeeth, ShrunkSetMissesTheTruth) {
  for (const char* label : {"constant-velocity", "random-stable/ellipsoid"}) {
    const auto failures = FailuresOf(
        [&] { bb::conformance::CheckGuarantee(BrokenRegistry(), "toy-shrunk", Case(label)); });
    EXPECT_TRUE(AnyFailureSays(failures, "declares kGuaranteed but its updated set missed"))
        << label;
  }
  // The sound filter passes the same check (the suite over PluginRegistry() checks everything).
  EXPECT_TRUE(FailuresOf([] {
                bb::conformance::CheckGuarantee(PluginRegistry(), "toy-set-filter",
                                                Case("constant-velocity"));
              }).empty());
}

TEST(ConformanceTeeth, AllocationPerStepIsCounted) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "under AddressSanitizer only operator new is counted, and Eigen uses malloc";
#endif
  EXPECT_TRUE(AnyFailureSays(
      FailuresOf([] { bb::conformance::CheckNoAllocation(BrokenRegistry(), "toy-allocating"); }),
      "declares allocation_free() but allocated per step"));
}

TEST(ConformanceTeeth, StateThatResetKeepsIsNotDeterministic) {
  EXPECT_TRUE(AnyFailureSays(FailuresOf([] {
                               bb::conformance::CheckDeterminism(BrokenRegistry(),
                                                                 "toy-nondeterministic");
                             }),
                             "twice on one instance are not bit-identical"));
}

TEST(ConformanceTeeth, LevelInconsistentWithTheGuaranteeIsReported) {
  const auto failures =
      FailuresOf([] { bb::conformance::CheckShapes(BrokenRegistry(), "toy-mislabelled"); });
  EXPECT_TRUE(AnyFailureSays(failures, "a guaranteed belief must have level 1, has 0.95"));
}

TEST(ConformanceTeeth, UpdateMissingMustLeaveThePrediction) {
  EXPECT_TRUE(AnyFailureSays(FailuresOf([] {
                               bb::conformance::CheckMissingObservation(BrokenRegistry(),
                                                                        "toy-forgets-missing");
                             }),
                             "UpdateMissing changed the shape"));
}

TEST(ConformanceTeeth, ExceptionsForExpectedOutcomesAreReported) {
  // The contract run feeds observations that contradict the bounds.
  EXPECT_TRUE(AnyFailureSays(
      FailuresOf([] { bb::conformance::CheckApiContract(BrokenRegistry(), "toy-throws"); }),
      "threw 'toy: inconsistent data'"));
}

TEST(ConformanceTeeth, MisstatedLevelFailsAnees) {
  const auto failures = FailuresOf([] {
    bb::conformance::CheckAnees(BrokenRegistry(), "kf-claims-0.9", Case("constant-velocity"));
  });
  EXPECT_TRUE(AnyFailureSays(failures, "ANEES outside its chi-square band"));
  // The loose containment floor alone would not catch it: the set covers more than it claims.
  EXPECT_TRUE(FailuresOf([] {
                bb::conformance::CheckConfidenceRate(BrokenRegistry(), "kf-claims-0.9",
                                                     Case("constant-velocity"));
              }).empty());
}

TEST(ConformanceTeeth, OptionsAreValidated) {
  ConformanceOptions options;
  std::string error;
  EXPECT_TRUE(options.IsValid(&error)) << error;
  options.per_estimator["toy-set-filter"] = {.trials = 0};
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_NE(error.find("per_estimator[toy-set-filter]"), std::string::npos) << error;
  EXPECT_THROW(bb::conformance::ContractParams(PluginRegistry(), options), std::invalid_argument);
  options.per_estimator.clear();
  options.anees_alpha = 1.5;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_NE(error.find("anees_alpha"), std::string::npos) << error;
}

TEST(ConformanceTeeth, OverridesApplyToTheirEstimatorOnly) {
  ConformanceOptions options;
  options.per_estimator["toy-set-filter"] = {.params = {{"k", "v"}}, .trials = 3, .steps = 7};
  const ConformanceOptions toy = options.ResolvedFor("toy-set-filter");
  EXPECT_EQ(toy.trials, 3);
  EXPECT_EQ(toy.steps, 7);
  EXPECT_EQ(toy.params.at("k"), "v");
  EXPECT_TRUE(toy.per_estimator.empty());
  const ConformanceOptions other = options.ResolvedFor("other");
  EXPECT_EQ(other.trials, ConformanceOptions{}.trials);
  EXPECT_TRUE(other.params.empty());
}

TEST(ConformanceTeeth, ParametersCoverTheCatalogWithReadableNames) {
  const auto contract = bb::conformance::ContractParams(PluginRegistry());
  ASSERT_EQ(contract.size(), 1u);
  EXPECT_EQ(contract[0].name, "toy_set_filter");
  const auto guarantee = bb::conformance::GuaranteeParams(PluginRegistry());
  const auto cases = bb::conformance::ScenarioCases();
  ASSERT_EQ(guarantee.size(), cases.size());
  for (std::size_t i = 0; i < cases.size(); ++i) {
    EXPECT_EQ(guarantee[i].scenario->label, cases[i].label);
    EXPECT_EQ(guarantee[i].name.rfind("toy_set_filter_on_", 0), 0u) << guarantee[i].name;
  }
  EXPECT_TRUE(bb::conformance::ConfidenceParams(PluginRegistry()).empty());
  // Every scenario of the catalog is there, with both bound kinds where it offers them.
  bool has_ellipsoid = false;
  for (const ScenarioCase& c : cases) has_ellipsoid |= c.label == "random-stable/ellipsoid";
  EXPECT_TRUE(has_ellipsoid);
  EXPECT_GE(cases.size(), bb::Scenarios().size());
}

}  // namespace
