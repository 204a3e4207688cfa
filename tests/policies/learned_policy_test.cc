// The `file` policy: a policy file loaded through the registry acts with its actor's mean on the
// normalised input (checked against a loop-by-loop evaluation of the network written here), or
// samples around it when stochastic; Reset refuses a run it was not trained for; Act allocates
// nothing.
#include "bb/policies/learned_policy.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "bb/core/error.h"
#include "bb/policies/registry.h"
#include "policies/planar_models.h"
#include "policies/sample_policy.h"
#include "support/alloc_counter.h"
#include "support/temp_dir.h"

namespace bb {
namespace {

// The actor's output on `input`, evaluated entry by entry from the file's flat parameters
// (column-major W_l then b_l per layer, tanh between layers), after normalising as training did:
// clip((x - mean) / sqrt(var + 1e-8), -clip, clip).
Vec ReferenceMeanAction(const PolicyFile& f, const Vec& input) {
  std::vector<double> z(static_cast<std::size_t>(input.size()));
  for (Eigen::Index i = 0; i < input.size(); ++i) {
    const double v = (input(i) - f.normalizer.mean()(i)) / std::sqrt(f.normalizer.var()(i) + 1e-8);
    z[static_cast<std::size_t>(i)] = std::clamp(v, -f.normalizer.clip(), f.normalizer.clip());
  }
  std::vector<int> widths{f.input_dim};
  widths.insert(widths.end(), f.hidden.begin(), f.hidden.end());
  widths.push_back(f.action_dim);
  std::size_t offset = 0;  // the actor's block comes first
  for (std::size_t l = 0; l + 1 < widths.size(); ++l) {
    const Eigen::Index rows = widths[l + 1], cols = widths[l];
    std::vector<double> out(static_cast<std::size_t>(rows));
    for (Eigen::Index i = 0; i < rows; ++i) {
      double sum = f.params(static_cast<Eigen::Index>(offset) + rows * cols + i);
      for (Eigen::Index j = 0; j < cols; ++j) {
        sum += f.params(static_cast<Eigen::Index>(offset) + i + j * rows) *
               z[static_cast<std::size_t>(j)];
      }
      out[static_cast<std::size_t>(i)] = l + 2 < widths.size() ? std::tanh(sum) : sum;
    }
    z = out;
    offset += static_cast<std::size_t>(rows * cols + rows);
  }
  return Eigen::Map<const Vec>(z.data(), static_cast<Eigen::Index>(z.size()));
}

class LearnedPolicyTest : public ::testing::Test {
 protected:
  LearnedPolicyTest() : dir_("bb-learned-policy") {
    file_ = testing::SamplePolicyFile();
    path_ = dir_.Write("policy.json", PolicyFileText(file_));
    context_ = testing::KinematicContext(100);  // a radius that never clips the action
    context_.target << 3, -1;
    features_ = Vec(4);
    features_ << 0.5, 1.5, 0.2, 0.4;  // the set's centre (the position) and sqrt(diag P)
    belief_.set = Ellipsoid::Ball(features_.head(2), 0.3);
  }

  std::unique_ptr<Policy> Make(bool stochastic) const {
    return BuiltinPolicyRegistry().Create(
        "file", {{"path", path_}, {"stochastic", stochastic ? "true" : "false"}});
  }
  static PolicySources Sources(FeatureKind features, int feature_dim) {
    return {.state_dim = 2,
            .belief = true,
            .true_state = false,
            .features = features,
            .feature_dim = feature_dim};
  }
  PolicyInput Input() const {
    return {.context = &context_, .features = &features_, .belief = &belief_};
  }
  // The network's input for features_: the features, then the target relative to the centre.
  Vec ExpectedInput() const {
    Vec in(6);
    in << features_, context_.target - features_.head(2);
    return in;
  }

  testing::TempDir dir_;
  PolicyFile file_;
  std::string path_;
  ControlContext context_;
  Vec features_;
  Belief belief_;
};

TEST_F(LearnedPolicyTest, ActsWithTheActorsMeanOnTheNormalisedInput) {
  auto policy = Make(false);
  EXPECT_EQ(policy->name(), "file");
  policy->Reset(context_, Sources(FeatureKind::kSet, 4));
  Rng rng = MakeRng(1, {});
  Vec action(2);
  policy->Act(Input(), rng, action);
  const Vec expected = ReferenceMeanAction(file_, ExpectedInput());
  // The reference sums in another order than Eigen's products: a few ulps apart.
  EXPECT_LT((action - expected).cwiseAbs().maxCoeff(), 1e-12) << action.transpose();
  EXPECT_GT(expected.cwiseAbs().maxCoeff(), 0.05);  // not a trivially zero output

  // Deterministic: the stream does not matter, and the same input gives the same action.
  Rng other = MakeRng(99, {});
  Vec again(2);
  policy->Act(Input(), other, again);
  EXPECT_TRUE((again.array() == action.array()).all());

  // An input far outside the training statistics is clipped before the network.
  features_(0) = 1e6;
  policy->Act(Input(), rng, action);
  EXPECT_LT((action - ReferenceMeanAction(file_, ExpectedInput())).cwiseAbs().maxCoeff(), 1e-12);
}

// Stochastic: mean + exp(log_std) * N(0, 1) per component, log_std = (-0.7, 0.3). Over 4000
// draws of a fixed stream the sample mean lies within 4 standard errors of the deterministic
// action and the sample standard deviation within 5 % of exp(log_std) (its relative standard
// error is 1 / sqrt(2 * 4000) ~ 1.1 %); the stream is seeded, so the outcome is fixed.
TEST_F(LearnedPolicyTest, StochasticSamplesAroundTheMean) {
  auto deterministic = Make(false);
  auto stochastic = Make(true);
  deterministic->Reset(context_, Sources(FeatureKind::kSet, 4));
  stochastic->Reset(context_, Sources(FeatureKind::kSet, 4));
  Rng rng = MakeRng(5, {});
  Vec mean(2);
  deterministic->Act(Input(), rng, mean);
  const int draws = 4000;
  std::vector<std::vector<double>> samples(2);
  Vec action(2);
  for (int k = 0; k < draws; ++k) {
    stochastic->Act(Input(), rng, action);
    for (int i = 0; i < 2; ++i) samples[static_cast<std::size_t>(i)].push_back(action(i));
  }
  const double std_expected[2] = {std::exp(-0.7), std::exp(0.3)};
  for (int i = 0; i < 2; ++i) {
    const std::vector<double>& x = samples[static_cast<std::size_t>(i)];
    double sample_mean = 0, squares = 0;
    for (const double v : x) sample_mean += v / draws;
    for (const double v : x) squares += (v - sample_mean) * (v - sample_mean);
    const double sample_std = std::sqrt(squares / (draws - 1));
    EXPECT_NEAR(sample_mean, mean(i), 4 * std_expected[i] / std::sqrt(draws)) << i;
    EXPECT_NEAR(sample_std, std_expected[i], 0.05 * std_expected[i]) << i;
  }
  // The same stream gives the same samples.
  Rng a = MakeRng(6, {}), b = MakeRng(6, {});
  Vec first(2), second(2);
  stochastic->Act(Input(), a, first);
  stochastic->Act(Input(), b, second);
  EXPECT_TRUE((first.array() == second.array()).all());
}

TEST_F(LearnedPolicyTest, ResetRefusesARunItWasNotTrainedFor) {
  auto policy = Make(false);
  const auto error = [&](const ControlContext& context, const PolicySources& sources) {
    try {
      policy->Reset(context, sources);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("(no InputError)");
  };
  const std::string where = "policy " + path_ + ": ";
  EXPECT_EQ(error(context_, Sources(FeatureKind::kGaussian, 4)),
            where +
                "trained on set features of length 4 (task mountain-hike behind estimator "
                "sm-ellipsoid), this run "
                "gives gaussian features of length 4");
  EXPECT_EQ(error(context_, Sources(FeatureKind::kSet, 8)),
            where +
                "trained on set features of length 4 (task mountain-hike behind estimator "
                "sm-ellipsoid), this run "
                "gives set features of length 8");
  ControlContext three = context_;
  three.actions.dim = 3;
  EXPECT_EQ(error(three, Sources(FeatureKind::kSet, 4)),
            where + "trained on 2 action components (task mountain-hike), this task has 3");
  ControlContext no_target = context_;
  no_target.target = Vec::Zero(3);
  EXPECT_EQ(error(no_target, Sources(FeatureKind::kSet, 4)),
            where + "the task has no planar target, which the policy's input needs");
  EXPECT_EQ(error(context_, Sources(FeatureKind::kSet, 4)), "(no InputError)");
}

TEST_F(LearnedPolicyTest, TheRegistryNeedsAReadablePath) {
  const PolicyRegistry& registry = BuiltinPolicyRegistry();
  try {
    registry.Create("file");
    ADD_FAILURE() << "no error without a path";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "policy file: params.path is required");
  }
  try {
    registry.Create("file", {{"path", dir_.Path("missing.json")}});
    ADD_FAILURE() << "no error for a missing file";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(dir_.Path("missing.json") + ": ", 0), 0u) << e.what();
  }
  try {
    registry.Create("file", {{"path", path_}, {"stochastic", "maybe"}});
    ADD_FAILURE() << "no error for a bad flag";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("stochastic"), std::string::npos) << e.what();
  }
}

TEST_F(LearnedPolicyTest, ActingAllocatesNothing) {
  for (const bool stochastic : {false, true}) {
    auto policy = Make(stochastic);
    policy->Reset(context_, Sources(FeatureKind::kSet, 4));
    Rng rng = MakeRng(2, {});
    Vec action(2);
    policy->Act(Input(), rng, action);
    testing::AllocationScope scope;
    for (int k = 0; k < 100; ++k) {
      features_(0) = 0.01 * k;
      policy->Act(Input(), rng, action);
    }
    EXPECT_EQ(scope.count(), 0) << (stochastic ? "stochastic" : "deterministic");
  }
}

}  // namespace
}  // namespace bb
