// The API contract of the Estimator interface, checked for every registered estimator.
#include <gtest/gtest.h>

#include "bb/core/random.h"
#include "bb/estimators/registry.h"
#include "support/alloc_counter.h"

namespace bb {
namespace {

// A stable 3-state model with 1 input, 2 outputs and either kind of bound.
LinearModel ContractModel(bool box_noise) {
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

class EstimatorContract : public ::testing::TestWithParam<std::tuple<std::string, bool>> {};

// Runs 50 steps with observations from a fixed stream; returns the final belief.
Belief RunFixedSteps(Estimator& estimator, const LinearModel& model) {
  Rng rng = MakeRng(5, {});
  estimator.Reset(model.initial_set);
  for (int t = 0; t < 50; ++t) {
    Vec y(2);
    y << Uniform(rng, -1, 1), Uniform(rng, -1, 1);
    if (t % 7 == 3) {
      estimator.UpdateMissing();
    } else {
      estimator.Update(y);
    }
    estimator.Predict(Vec::Constant(1, 0.1));
  }
  return estimator.belief();
}

TEST_P(EstimatorContract, DimensionsAreChecked) {
  const auto& [name, box] = GetParam();
  const LinearModel model = ContractModel(box);
  auto estimator = BuiltinRegistry().Create(name, model);
  EXPECT_EQ(estimator->state_dim(), 3);
  EXPECT_EQ(estimator->input_dim(), 1);
  EXPECT_EQ(estimator->obs_dim(), 2);
  EXPECT_THROW(estimator->Reset(Ellipsoid(2)), std::invalid_argument);
  estimator->Reset(model.initial_set);
  EXPECT_THROW(estimator->Predict(Vec::Zero(2)), std::invalid_argument);
  EXPECT_THROW(estimator->Update(Vec::Zero(3)), std::invalid_argument);
  Vec nan_y = Vec::Zero(2);
  nan_y(1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(estimator->Update(nan_y), std::invalid_argument);
}

TEST_P(EstimatorContract, ResetStartsOverAndRunsAreDeterministic) {
  const auto& [name, box] = GetParam();
  const LinearModel model = ContractModel(box);
  auto estimator = BuiltinRegistry().Create(name, model);
  const Belief first = RunFixedSteps(*estimator, model);
  const Belief second = RunFixedSteps(*estimator, model);
  EXPECT_EQ(first.set.center(), second.set.center());
  EXPECT_EQ(first.set.shape(), second.set.shape());
  estimator->Reset(model.initial_set);
  EXPECT_TRUE(estimator->belief().set.center().isApprox(model.initial_set.center()));
}

TEST_P(EstimatorContract, MissingObservationLeavesThePrediction) {
  const auto& [name, box] = GetParam();
  const LinearModel model = ContractModel(box);
  auto estimator = BuiltinRegistry().Create(name, model);
  estimator->Reset(model.initial_set);
  estimator->Predict(Vec::Constant(1, 0.3));
  const Belief predicted = estimator->belief();
  EXPECT_EQ(estimator->UpdateMissing(), StepStatus::kOk);
  EXPECT_EQ(estimator->belief().set.center(), predicted.set.center());
  EXPECT_EQ(estimator->belief().set.shape(), predicted.set.shape());
}

TEST_P(EstimatorContract, ShapeStaysSymmetricPsd) {
  const auto& [name, box] = GetParam();
  const LinearModel model = ContractModel(box);
  auto estimator = BuiltinRegistry().Create(name, model);
  const Belief belief = RunFixedSteps(*estimator, model);
  EXPECT_TRUE(IsSymmetricPsd(belief.set.shape()));
  EXPECT_TRUE(belief.set.center().allFinite());
  EXPECT_EQ(belief.guarantee, BuiltinRegistry().Info(name).guarantee);
}

TEST_P(EstimatorContract, StepsDoNotAllocate) {
  const auto& [name, box] = GetParam();
  const LinearModel model = ContractModel(box);
  auto estimator = BuiltinRegistry().Create(name, model);
  if (!estimator->allocation_free()) GTEST_SKIP() << name << " does not declare allocation_free";
  estimator->Reset(model.initial_set);
  const Vec y = Vec::Constant(2, 0.05);
  const Vec u = Vec::Constant(1, 0.1);
  testing::AllocationScope scope;
  for (int t = 0; t < 200; ++t) {
    if (t % 5 == 0) {
      estimator->UpdateMissing();
    } else {
      estimator->Update(y);
    }
    estimator->Predict(u);
  }
  EXPECT_EQ(scope.count(), 0) << name;
}

INSTANTIATE_TEST_SUITE_P(
    Builtins, EstimatorContract,
    ::testing::Combine(::testing::ValuesIn(BuiltinRegistry().names()), ::testing::Bool()),
    [](const ::testing::TestParamInfo<EstimatorContract::ParamType>& param_info) {
      std::string name = std::get<0>(param_info.param);
      for (char& c : name) {
        if (c == '-') c = '_';
      }
      return name + (std::get<1>(param_info.param) ? "_box" : "_ellipsoid");
    });

}  // namespace
}  // namespace bb
