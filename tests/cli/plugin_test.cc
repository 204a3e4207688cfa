// beliefbench --plugin end to end: the test plugins of tests/cli/plugins/ loaded into the
// commands that take an estimator or a policy, falsify's replay command carrying the option, and
// every way a plugin is refused (one line naming the file, exit 2, nothing written).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "support/cli_harness.h"

namespace {

namespace fs = std::filesystem;

using bb::testing::CliResult;
using bb::testing::Lines;
using bb::testing::Slurp;
using bb::testing::WriteFile;

const std::string kAlias = BB_TEST_ALIAS_PLUGIN;

class PluginTest : public bb::testing::CliFixture {
 protected:
  PluginTest() : CliFixture("bb-plugin") {}
};

TEST_F(PluginTest, ListShowsThePluginsEstimatorAndPolicy) {
  const CliResult r = Run({"--plugin", kAlias, "list"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("plugin-sm-ellipsoid (guaranteed)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("plugin-random"), std::string::npos) << r.out;
  // After the command name, and as --plugin=PATH, too.
  const CliResult after = Run({"list", "--plugin=" + kAlias});
  ASSERT_EQ(after.status, 0) << after.err;
  EXPECT_EQ(after.out, r.out);
  // Without the option the built-ins are all there is.
  const CliResult plain = Run({"list"});
  ASSERT_EQ(plain.status, 0) << plain.err;
  EXPECT_EQ(plain.out.find("plugin-"), std::string::npos);
}

// The plugin's estimator makes the host's sm-ellipsoid by name at run time: the same estimates.
TEST_F(PluginTest, EstimateThroughThePluginMatchesTheBuiltIn) {
  CopyExample("model.yaml");
  CopyExample("data.csv");
  const std::vector<std::string> common = {"--model", "model.yaml", "--data", "data.csv"};
  std::vector<std::string> builtin = {"estimate", "--estimator", "sm-ellipsoid", "--out", "a.csv"};
  builtin.insert(builtin.end(), common.begin(), common.end());
  std::vector<std::string> plugin = {
      "estimate", "--plugin", kAlias, "--estimator", "plugin-sm-ellipsoid", "--out", "b.csv"};
  plugin.insert(plugin.end(), common.begin(), common.end());
  ASSERT_EQ(Run(builtin).status, 0);
  const CliResult r = Run(plugin);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(Slurp(dir_ / "a.csv"), Slurp(dir_ / "b.csv"));
}

TEST_F(PluginTest, RunSimulateTrainAndEvalSeeThePlugin) {
  WriteFile(dir_ / "suite.yaml", R"(name: plugin
seed: 5
trials: 5
steps: 20
scenarios:
  - type: constant-velocity
    noise: boundary
estimators:
  - type: plugin-sm-ellipsoid
)");
  const CliResult run = Run({"--plugin", kAlias, "run", "suite.yaml", "--out", "res", "--quiet"});
  ASSERT_EQ(run.status, 0) << run.err;
  const nlohmann::json results = nlohmann::json::parse(Slurp(dir_ / "res" / "results.json"));
  EXPECT_NE(results.dump().find("plugin-sm-ellipsoid"), std::string::npos);
  ASSERT_NE(Run({"run", "suite.yaml", "--out", "res2", "--quiet"}).status, 0);  // unknown without

  const CliResult simulate =
      Run({"--plugin", kAlias, "simulate", "--task", "mountain-hike", "--estimator",
           "plugin-sm-ellipsoid", "--policy", "plugin-random", "--episodes", "2", "--seed", "3",
           "--out", "traj.csv", "--quiet"});
  ASSERT_EQ(simulate.status, 0) << simulate.err;
  EXPECT_GT(Lines(Slurp(dir_ / "traj.csv")).size(), 2u);

  // A tiny PPO run behind the plugin's estimator, and its policy evaluated with the plugin again.
  const CliResult train = Run({"--plugin",
                               kAlias,
                               "train",
                               "--task",
                               "mountain-hike",
                               "--estimator",
                               "plugin-sm-ellipsoid",
                               "--seed",
                               "1",
                               "--steps",
                               "128",
                               "--ppo-param",
                               "num_steps=64",
                               "--ppo-param",
                               "num_minibatches=4",
                               "--ppo-param",
                               "update_epochs=1",
                               "--ppo-param",
                               "hidden_units=8",
                               "--out",
                               "policy.json",
                               "--quiet"});
  ASSERT_EQ(train.status, 0) << train.err;
  const CliResult eval = Run({"--plugin", kAlias, "eval", "--policy", "policy.json", "--episodes",
                              "2", "--seed", "3", "--json", "--quiet"});
  ASSERT_EQ(eval.status, 0) << eval.err;
  EXPECT_NE(eval.out.find("plugin-sm-ellipsoid"), std::string::npos) << eval.out;
  EXPECT_EQ(Run({"eval", "--policy", "policy.json", "--episodes", "2", "--seed", "3"}).status, 2);
}

// falsify's printed replay repeats --plugin (as an absolute path), so it runs as printed, from
// another folder too.
TEST_F(PluginTest, FalsifyReplayCarriesThePlugin) {
  const CliResult r = Run({"--plugin", kAlias, "falsify", "--scenario", "constant-velocity",
                           "--estimator", "plugin-sm-ellipsoid", "--horizon", "5", "--budget", "30",
                           "--out", "ce.csv", "--quiet"});
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string marker = "; replay: ";
  const std::size_t at = r.out.find(marker);
  ASSERT_NE(at, std::string::npos) << r.out;
  const std::string replay =
      r.out.substr(at + marker.size(), r.out.find('\n', at) - at - marker.size());
  EXPECT_EQ(replay.rfind("beliefbench --plugin " + fs::absolute(kAlias).string() + " estimate", 0),
            0u)
      << replay;
  ASSERT_EQ(Shell(replay), 0) << replay;
  EXPECT_EQ(Lines(Slurp(dir_ / "out.csv")).size(), 6u);  // header + 5 steps
}

TEST_F(PluginTest, RefusesAPluginOfAnotherVersionNamingBoth) {
  const std::string path = BB_TEST_OTHER_VERSION_PLUGIN;
  ExpectBadInput({"--plugin", path, "list"}, "--plugin " + path + ": built for beliefbench 0.0.1");
  const CliResult r = Run({"--plugin", path, "list"});
  EXPECT_NE(r.err.find(std::string("but this is beliefbench ") + BB_VERSION), std::string::npos)
      << r.err;
}

// The same version from another compiler and standard library is refused too: the registry's
// layout is only known to agree when the whole toolchain does.
TEST_F(PluginTest, RefusesAPluginOfAnotherToolchain) {
  const std::string path = BB_TEST_OTHER_TOOLCHAIN_PLUGIN;
  ExpectBadInput({"--plugin", path, "list"},
                 std::string("--plugin ") + path + ": built for beliefbench " + BB_VERSION +
                     " (GCC 4.8.5, libstdc++ 20150623 cxx11-abi 0, C++ 201103L), but this is "
                     "beliefbench " +
                     BB_VERSION + " (");
}

TEST_F(PluginTest, RefusesALibraryWithoutTheEntryPoint) {
  const std::string path = BB_TEST_NO_ENTRY_POINT_PLUGIN;
  ExpectBadInput({"list", "--plugin", path},
                 "--plugin " + path + ": not a beliefbench plugin: no bb_plugin_abi_descriptor");
}

TEST_F(PluginTest, RefusesAMissingFileAndOneDlopenCannotLoad) {
  ExpectBadInput({"--plugin", "no-such-plugin.so", "list"},
                 "--plugin no-such-plugin.so: no such file");
  WriteFile(dir_ / "fake.so", "not a shared library\n");
  ExpectBadInput({"--plugin", "fake.so", "list"}, "--plugin fake.so: cannot load: ");
  ExpectBadInput({"list", "--plugin"}, "--plugin: needs a value");
}

TEST_F(PluginTest, RefusesAPluginThatRegistersATakenName) {
  const std::string path = BB_TEST_DUPLICATE_PLUGIN;
  ExpectBadInput({"--plugin", path, "list"},
                 "--plugin " + path +
                     ": registration failed: Registry::Add: 'kf' is already "
                     "registered");
  // The same plugin twice registers its names twice.
  ExpectBadInput({"--plugin", kAlias, "--plugin", kAlias, "list"},
                 "'plugin-sm-ellipsoid' is already registered");
}

// A bad run command with a plugin still writes nothing.
TEST_F(PluginTest, BadInputWithAPluginWritesNothing) {
  ExpectBadInput({"--plugin", kAlias, "estimate", "--estimator", "plugin-sm-ellipsoid", "--model",
                  "missing.yaml", "--data", "d.csv", "--out", "o.csv"},
                 "missing.yaml");
}

}  // namespace
