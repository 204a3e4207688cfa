// The Monte Carlo runner's verdict per cell: the declared guarantee, and whether it held, for every
// kind of estimator (every built-in, a deliberately unsound one, a confidence set that is too
// small, and an estimator whose belief contradicts its declaration).
#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "bb/suites/runner.h"
#include "bb/suites/suite_file.h"
#include "bb/suites/validate.h"
#include "unsound_estimators.h"

namespace bb {
namespace {

Suite LoadSuite(const std::string& text, const Registry& registry) {
  Suite suite = ParseSuite(text, "guarantee-test.yaml");
  ValidateSuite(suite, registry);
  return suite;
}

std::string SuiteHead() {
  return R"(name: guarantee-test
seed: 5
trials: 2
steps: 12
scenarios:
  - {name: cv, type: constant-velocity, noise: vertex}
  - {name: cv, type: constant-velocity, noise: truncated-gaussian}
  - {name: scalar, type: scalar, noise: boundary}
estimators:
)";
}

// What CellAccumulator::Finish promises, recomputed from the cell's own counts.
bool ExpectedHeld(const CellSummary& s) {
  return s.guarantee == Guarantee::kGuaranteed
             ? s.misses == 0 && s.inconsistent_steps == 0 && s.unresolved_steps == 0 &&
                   s.diverged_steps == 0
             : s.level <= s.ci_high;
}

TEST(RunnerGuarantee, EveryBuiltinCellCarriesItsDeclaredGuaranteeAndVerdict) {
  const Registry& registry = BuiltinRegistry();
  std::string text = SuiteHead();
  for (const std::string& name : registry.names()) text += "  - type: " + name + "\n";
  const SuiteRun run = RunSuite(LoadSuite(text, registry), {.threads = 2});
  const std::vector<std::string> names = registry.names();
  ASSERT_EQ(run.cells.size(), 3 * names.size());
  for (const CellResult& cell : run.cells) {
    const CellSummary& s = cell.summary;
    const std::string label = s.scenario + "/" + s.noise + "/" + s.estimator;
    ASSERT_TRUE(cell.error.empty()) << label << ": " << cell.error;
    const EstimatorInfo& info = registry.Info(s.estimator);
    EXPECT_EQ(s.guarantee, info.guarantee) << label;
    EXPECT_EQ(s.guarantee_held, ExpectedHeld(s)) << label;
    if (info.guarantee == Guarantee::kGuaranteed) {
      EXPECT_EQ(s.level, 1.0) << label;
      EXPECT_TRUE(s.guarantee_held) << label << ": " << s.misses << " misses";
    } else {
      EXPECT_GT(s.level, 0.0) << label;
      EXPECT_LT(s.level, 1.0) << label;
    }
  }
}

TEST(RunnerGuarantee, UnsoundAndTooSmallSetsAreNotHeld) {
  Registry registry = BuiltinRegistry();
  RegisterUnsoundEstimators(registry);
  const std::string text = SuiteHead() + "  - type: unsound-shrunk\n  - type: kf\n";
  const SuiteRun run = RunSuite(LoadSuite(text, registry), {.threads = 2, .registry = &registry});
  ASSERT_EQ(run.cells.size(), 6u);
  // unsound-shrunk under vertex noise: x_0 on the initial boundary, v_0 at a corner, so the truth
  // is on the boundary of the sound set at t = 0 and outside the shrunk one.
  const CellSummary& shrunk = run.cells[0].summary;
  EXPECT_EQ(shrunk.guarantee, Guarantee::kGuaranteed);
  EXPECT_GT(shrunk.misses, 0);
  EXPECT_FALSE(shrunk.guarantee_held);
  // kf (99 %) under vertex noise misses far more than 1 % (README: about a third of the steps).
  const CellSummary& kf_vertex = run.cells[1].summary;
  EXPECT_EQ(kf_vertex.guarantee, Guarantee::kConfidence);
  EXPECT_LT(kf_vertex.ci_high, kf_vertex.level);
  EXPECT_FALSE(kf_vertex.guarantee_held);
  // kf under truncated-Gaussian noise (inside the moment-matched model's spread) keeps its level.
  const CellSummary& kf_gauss = run.cells[3].summary;
  EXPECT_TRUE(kf_gauss.guarantee_held) << kf_gauss.misses << " misses";
  for (const CellResult& cell : run.cells) {
    EXPECT_EQ(cell.summary.guarantee_held, ExpectedHeld(cell.summary));
  }
}

// Declares a guarantee in the registry, but its belief claims only a 50 % confidence set; the set
// is sm-ellipsoid's shrunk to a point, so it misses at every step.
class SelfExcusingEstimator final : public Estimator {
 public:
  explicit SelfExcusingEstimator(const SystemModel& model)
      : Estimator(model.state_dim(), model.input_dim(), model.obs_dim()),
        inner_(BuiltinRegistry().Create("sm-ellipsoid", model)) {}

 private:
  void DoReset(const Ellipsoid& initial_set) override {
    inner_->Reset(initial_set);
    Publish();
  }
  StepStatus DoPredict(const VecRef& u) override {
    const StepStatus s = inner_->Predict(u);
    Publish();
    return s;
  }
  StepStatus DoUpdate(const VecRef& y) override {
    const StepStatus s = inner_->Update(y);
    Publish();
    return s;
  }
  void Publish() {
    belief_.set = Ellipsoid(inner_->belief().set.center(), 1e-6 * inner_->belief().set.shape());
    belief_.guarantee = Guarantee::kConfidence;
    belief_.level = 0.5;
  }
  std::unique_ptr<Estimator> inner_;
};

TEST(RunnerGuarantee, TheDeclaredGuaranteeIsJudgedNotTheBeliefsClaim) {
  Registry registry = BuiltinRegistry();
  EstimatorInfo info;
  info.name = "self-excusing";
  info.description = "declares a guarantee, its belief claims 50 %";
  info.guarantee = Guarantee::kGuaranteed;
  info.factory = [](const SystemModel& model, const ParamValues&) -> std::unique_ptr<Estimator> {
    return std::make_unique<SelfExcusingEstimator>(model);
  };
  registry.Add(std::move(info));
  const SuiteRun run = RunSuite(LoadSuite(SuiteHead() + "  - type: self-excusing\n", registry),
                                {.threads = 1, .registry = &registry});
  for (const CellResult& cell : run.cells) {
    EXPECT_EQ(cell.summary.guarantee, Guarantee::kGuaranteed);
    EXPECT_EQ(cell.summary.level, 1.0);
    EXPECT_GT(cell.summary.misses, 0);
    EXPECT_FALSE(cell.summary.guarantee_held);
  }
}

}  // namespace
}  // namespace bb
