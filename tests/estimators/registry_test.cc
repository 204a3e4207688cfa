#include "bb/estimators/registry.h"

#include <gtest/gtest.h>

#include "bb/core/error.h"

namespace bb {
namespace {

LinearModel TinyModel() {
  LinearModel model;
  model.A = Mat::Identity(2, 2);
  model.B = Mat::Zero(2, 0);
  model.C = Mat::Identity(1, 2);
  model.process_noise = NoiseBound::MakeBox(Vec::Constant(2, 0.1));
  model.observation_noise = NoiseBound::MakeBox(Vec::Constant(1, 0.2));
  model.initial_set = Ellipsoid(Vec::Zero(2), Mat::Identity(2, 2));
  return model;
}

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Registry, BuiltinsAreRegisteredSorted) {
  const std::vector<std::string> names = BuiltinRegistry().names();
  EXPECT_TRUE(std::is_sorted(names.begin(), names.end()));
  EXPECT_TRUE(BuiltinRegistry().Contains("sm-ellipsoid"));
  EXPECT_TRUE(BuiltinRegistry().Contains("kf"));
  EXPECT_EQ(BuiltinRegistry().Info("sm-ellipsoid").guarantee, Guarantee::kGuaranteed);
  EXPECT_EQ(BuiltinRegistry().Info("kf").guarantee, Guarantee::kConfidence);
}

TEST(Registry, EveryParameterIsDocumented) {
  for (const std::string& name : BuiltinRegistry().names()) {
    const EstimatorInfo& info = BuiltinRegistry().Info(name);
    EXPECT_FALSE(info.description.empty()) << name;
    for (const ParamSpec& spec : info.params) {
      EXPECT_FALSE(spec.help.empty()) << name << "." << spec.name;
      // The default must itself be a valid value.
      EXPECT_NO_THROW(ParamValues::Parse(info.params, {{spec.name, spec.default_value}}, name))
          << name << "." << spec.name;
    }
  }
}

TEST(Registry, UnknownEstimatorListsValidNames) {
  const std::string msg = ErrorOf([] { BuiltinRegistry().Create("sm-elipsoid", TinyModel()); });
  EXPECT_NE(msg.find("unknown estimator 'sm-elipsoid'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("kf"), std::string::npos) << msg;
  EXPECT_NE(msg.find("sm-ellipsoid"), std::string::npos) << msg;
}

TEST(Registry, UnknownParameterListsValidNames) {
  const std::string msg = ErrorOf([] {
    BuiltinRegistry().Create("kf", TinyModel(), {{"confidance", "0.9"}});
  });
  EXPECT_NE(msg.find("confidance"), std::string::npos) << msg;
  EXPECT_NE(msg.find("confidence"), std::string::npos) << msg;
}

TEST(Registry, InvalidModelIsAnInputError) {
  LinearModel model = TinyModel();
  model.C = Mat::Identity(1, 3);
  EXPECT_NE(ErrorOf([&] { BuiltinRegistry().Create("kf", model); }).find("C"), std::string::npos);
}

TEST(Registry, DuplicateNamesAreRejected) {
  Registry registry;
  RegisterBuiltinEstimators(registry);
  EstimatorInfo again = registry.Info("kf");
  EXPECT_THROW(registry.Add(again), std::invalid_argument);
}

}  // namespace
}  // namespace bb
