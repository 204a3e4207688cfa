// The policy registry: names, parameters, and the one-line errors for bad input.
#include "bb/policies/registry.h"

#include <gtest/gtest.h>

#include <string>

#include "bb/core/error.h"

namespace bb {
namespace {

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no InputError)";
}

TEST(PolicyRegistryTest, ListsTheBuiltInsWithTheirParameters) {
  const PolicyRegistry& registry = BuiltinPolicyRegistry();
  EXPECT_EQ(registry.names(), (std::vector<std::string>{"file", "greedy", "oracle", "random"}));
  EXPECT_TRUE(registry.Info("oracle").needs_true_state);
  EXPECT_FALSE(registry.Info("greedy").needs_true_state);
  EXPECT_TRUE(registry.Create("oracle")->needs_true_state());
  EXPECT_EQ(registry.Info("greedy").params.size(), 3u);
  EXPECT_TRUE(registry.Info("random").params.empty());
  EXPECT_EQ(registry.Info("file").params.size(), 2u);  // path, stochastic
  for (const std::string& name : registry.names()) {
    EXPECT_FALSE(registry.Info(name).description.empty()) << name;
    // `file` needs a policy file (learned_policy_test.cc makes one).
    if (name != "file") {
      EXPECT_EQ(registry.Create(name)->name(), name);
    }
  }
}

TEST(PolicyRegistryTest, BadInputGetsOneLineNamingIt) {
  const PolicyRegistry& registry = BuiltinPolicyRegistry();
  EXPECT_EQ(ErrorOf([&] { registry.Create("gredy"); }),
            "policy: unknown policy 'gredy' (valid: file, greedy, oracle, random)");
  const std::string unknown = ErrorOf([&] { registry.Create("greedy", {{"targte", "1,2"}}); });
  EXPECT_EQ(unknown.rfind("policy greedy", 0), 0u) << unknown;
  EXPECT_NE(unknown.find("targte"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("approach_steps"), std::string::npos) << "lists the valid names";
  const std::string range = ErrorOf([&] { registry.Create("greedy", {{"brake_fraction", "2"}}); });
  EXPECT_NE(range.find("brake_fraction"), std::string::npos) << range;
  EXPECT_EQ(ErrorOf([&] {
              registry.Create("oracle", {{"target", "1"}});
            }),
            "policy oracle: target: expected two numbers \"x,y\"");
  const std::string number = ErrorOf([&] { registry.Create("greedy", {{"target", "1,x"}}); });
  EXPECT_EQ(number.rfind("policy greedy: target", 0), 0u) << number;
  EXPECT_EQ(ErrorOf([&] {
              registry.Create("random", {{"seed", "1"}});
            }).rfind("policy random", 0),
            0u);
  for (const std::string& message : {unknown, range, number}) {
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  }
}

TEST(PolicyRegistryTest, RefusesDuplicatesAndMissingFactories) {
  PolicyRegistry registry;
  RegisterBuiltinPolicies(registry);
  EXPECT_THROW(registry.Add(registry.Info("random")), std::invalid_argument);
  PolicyInfo empty;
  empty.name = "empty";
  EXPECT_THROW(registry.Add(empty), std::invalid_argument);
}

}  // namespace
}  // namespace bb
