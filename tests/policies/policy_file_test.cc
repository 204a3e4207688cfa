// Policy files: written and read back bit for bit, and every kind of bad file refused with one
// line naming the file and the key.
#include "bb/policies/policy_file.h"

#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <functional>
#include <limits>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "bb/core/error.h"
#include "policies/sample_policy.h"
#include "support/temp_dir.h"

namespace bb {
namespace {

using Json = nlohmann::json;

// Entry by entry on the bits, so that -0.0 and 0.0 differ and nothing is compared with a
// tolerance.
void ExpectSameBits(const VecRef& a, const VecRef& b, const std::string& what) {
  ASSERT_EQ(a.size(), b.size()) << what;
  for (Eigen::Index i = 0; i < a.size(); ++i) {
    EXPECT_EQ(std::bit_cast<std::uint64_t>(a(i)), std::bit_cast<std::uint64_t>(b(i)))
        << what << "[" << i << "]: " << a(i) << " vs " << b(i);
  }
}

TEST(PolicyFileTest, RoundTripKeepsEveryFieldBitForBit) {
  PolicyFile f = testing::SamplePolicyFile();
  f.partial = true;
  f.features = FeatureKind::kGaussian;
  // Doubles whose shortest text is long, or that a careless writer loses: 0.1 + 0.2, 1/3, -0,
  // the smallest subnormal, a huge value.
  f.params(0) = 0.1 + 0.2;
  f.params(1) = 1.0 / 3;
  f.params(2) = -0.0;
  f.params(3) = std::numeric_limits<double>::denorm_min();
  f.params(4) = 1e308;
  const std::string text = PolicyFileText(f);
  ASSERT_EQ(text.back(), '\n');
  const PolicyFile g = ParsePolicyFile(text, "p.json");

  ExpectSameBits(g.params, f.params, "params");
  ExpectSameBits(g.normalizer.mean(), f.normalizer.mean(), "normalizer.mean");
  ExpectSameBits(g.normalizer.var(), f.normalizer.var(), "normalizer.var");
  EXPECT_EQ(g.normalizer.count(), f.normalizer.count());
  EXPECT_EQ(g.normalizer.clip(), f.normalizer.clip());
  EXPECT_EQ(g.partial, f.partial);
  EXPECT_EQ(g.hidden, f.hidden);
  EXPECT_EQ(g.input_dim, f.input_dim);
  EXPECT_EQ(g.action_dim, f.action_dim);
  EXPECT_EQ(g.features, f.features);
  EXPECT_EQ(g.feature_dim, f.feature_dim);
  EXPECT_EQ(g.estimator, f.estimator);
  EXPECT_EQ(g.estimator_params, f.estimator_params);
  EXPECT_EQ(g.task, f.task);
  EXPECT_EQ(g.task_params, f.task_params);
  EXPECT_EQ(g.noise, f.noise);
  EXPECT_EQ(g.noise_params, f.noise_params);
  EXPECT_EQ(g.seed, f.seed);
  EXPECT_EQ(g.steps, f.steps);
  EXPECT_EQ(g.updates, f.updates);
  EXPECT_EQ(g.wall_seconds, f.wall_seconds);
  EXPECT_EQ(g.ppo_params, f.ppo_params);
  EXPECT_EQ(g.beliefbench_version, f.beliefbench_version);
  EXPECT_EQ(g.git_commit, f.git_commit);
  // And written again, the same text.
  EXPECT_EQ(PolicyFileText(g), text);
}

TEST(PolicyFileTest, TheLayoutOfTheWeights) {
  // weights.actor[l].weight holds rows of out x in: entry [i][j] is W(i, j) of the column-major
  // block at the layer's offset.
  const PolicyFile f = testing::SamplePolicyFile();
  const Json doc = Json::parse(PolicyFileText(f));
  const ActorCritic agent = f.MakeAgent();
  const Json& first = doc["weights"]["actor"][0]["weight"];
  ASSERT_EQ(first.size(), 5u);     // hidden[0] rows
  ASSERT_EQ(first[0].size(), 6u);  // input_dim columns
  EXPECT_EQ(first[1][2].get<double>(), f.params(agent.actor_offset() + 1 + 2 * 5));
  EXPECT_EQ(doc["weights"]["actor"][0]["bias"][4].get<double>(), f.params(5 * 6 + 4));
  const Json& critic_last = doc["weights"]["critic"][2];
  EXPECT_EQ(critic_last["weight"].size(), 1u);
  EXPECT_EQ(critic_last["bias"][0].get<double>(), f.params(agent.log_std_offset() - 1));
  EXPECT_EQ(doc["weights"]["log_std"][1].get<double>(), 0.3);
  EXPECT_EQ(doc["format"], "beliefbench-policy");
  EXPECT_EQ(doc["version"], 1);
}

TEST(PolicyFileTest, WritingRefusesWhatCannotBeReadBack) {
  PolicyFile f = testing::SamplePolicyFile();
  f.params(3) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(PolicyFileText(f), std::invalid_argument);
  f = testing::SamplePolicyFile();
  f.params.conservativeResize(f.params.size() - 1);
  EXPECT_THROW(PolicyFileText(f), std::invalid_argument);
  f = testing::SamplePolicyFile();
  f.normalizer = RunningNormalizer(3, 5);
  EXPECT_THROW(PolicyFileText(f), std::invalid_argument);
}

// The message of ParsePolicyFile(text) without its "p.json: " (and a failure unless it is one
// line starting with it).
std::string ErrorOf(const std::string& text) {
  try {
    ParsePolicyFile(text, "p.json");
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    EXPECT_EQ(message.rfind("p.json: ", 0), 0u) << message;
    return message.substr(std::min<std::size_t>(message.size(), 8));
  }
  ADD_FAILURE() << "no InputError for:\n" << text.substr(0, 400);
  return "";
}

// The sample file's document edited by `edit`, as text.
std::string Edited(const std::function<void(Json&)>& edit) {
  Json doc = Json::parse(PolicyFileText(testing::SamplePolicyFile()));
  edit(doc);
  return doc.dump(1);
}

bool StartsWith(const std::string& text, const std::string& prefix) {
  return text.rfind(prefix, 0) == 0;
}

TEST(PolicyFileTest, InvalidOrTruncatedJson) {
  EXPECT_TRUE(StartsWith(ErrorOf("{not json"), "not a valid policy file (JSON: "));
  const std::string text = PolicyFileText(testing::SamplePolicyFile());
  // Cut at several points, down to nothing; the last one drops only the closing brace.
  for (const std::size_t keep : {std::size_t{0}, std::size_t{1}, text.size() / 4, text.size() / 2,
                                 text.size() * 9 / 10, text.size() - 2}) {
    const std::string message = ErrorOf(text.substr(0, keep));
    EXPECT_TRUE(StartsWith(message, "not a valid policy file (JSON: ")) << keep << ": " << message;
    EXPECT_NE(message.find("unexpected end of input"), std::string::npos) << keep << message;
  }
  EXPECT_EQ(ErrorOf("[1, 2]"), "(top level): expected a JSON object");
}

TEST(PolicyFileTest, AnotherFormatOrVersion) {
  EXPECT_EQ(ErrorOf(Edited([](Json& d) { d["format"] = "beliefbench-gain"; })),
            "format: expected \"beliefbench-policy\"");
  EXPECT_EQ(ErrorOf(Edited([](Json& d) { d["version"] = 2; })),
            "version: 2; this beliefbench reads version 1");
  EXPECT_EQ(ErrorOf(Edited([](Json& d) { d["version"] = "1"; })), "version: expected an integer");
  EXPECT_EQ(ErrorOf(Edited([](Json& d) { d.erase("format"); })), "format: missing");
}

TEST(PolicyFileTest, MissingOrMistypedKeysAreNamed) {
  EXPECT_EQ(ErrorOf(Edited([](Json& d) { d["weights"]["actor"][1].erase("bias"); })),
            "weights.actor[1].bias: missing");
  EXPECT_EQ(ErrorOf(Edited([](Json& d) { d["weights"].erase("log_std"); })),
            "weights.log_std: missing");
  EXPECT_EQ(ErrorOf(Edited([](Json& d) { d["normalizer"].erase("count"); })),
            "normalizer.count: missing");
  EXPECT_EQ(ErrorOf(Edited([](Json& d) { d["training"]["seed"] = -1; })),
            "training.seed: -1 is below 0");
  EXPECT_EQ(ErrorOf(Edited([](Json& d) { d["partial"] = "no"; })),
            "partial: expected true or false");
  EXPECT_EQ(ErrorOf(Edited([](Json& d) { d["task"]["params"]["horizon"] = 30; })),
            "task.params.horizon: expected a string");
  EXPECT_EQ(
      ErrorOf(Edited([](Json& d) { d["features"]["map"] = "sett"; })).rfind("features.map: ", 0),
      0u);
}

TEST(PolicyFileTest, WeightsOfTheWrongShapeOrNotNumbers) {
  EXPECT_EQ(ErrorOf(Edited([](Json& d) { d["weights"]["actor"][0]["weight"][0].push_back(0.5); })),
            "weights.actor[0].weight[0]: 7 entries, the architecture needs 6");
  EXPECT_EQ(ErrorOf(Edited([](Json& d) { d["weights"]["actor"][0]["weight"].erase(0); })),
            "weights.actor[0].weight: expected 5 rows of 6");
  EXPECT_EQ(ErrorOf(Edited([](Json& d) { d["weights"]["critic"][1]["bias"][2] = "x"; })),
            "weights.critic[1].bias[2]: expected a number");
  EXPECT_EQ(ErrorOf(Edited([](Json& d) { d["weights"]["critic"][0]["weight"][3][1] = nullptr; })),
            "weights.critic[0].weight[3][1]: expected a number");
  EXPECT_EQ(ErrorOf(Edited([](Json& d) { d["weights"]["actor"].erase(2); })),
            "weights.actor: expected 3 layers");
  EXPECT_EQ(ErrorOf(Edited([](Json& d) { d["weights"]["log_std"].push_back(0); })),
            "weights.log_std: 3 entries, the architecture needs 2");
  EXPECT_EQ(ErrorOf(Edited([](Json& d) { d["normalizer"]["var"][0] = -1; })),
            "normalizer.var: a variance is negative");
  EXPECT_EQ(ErrorOf(Edited([](Json& d) { d["normalizer"]["count"] = 0; })),
            "normalizer: count and clip must be > 0");
  // An out-of-range number in the text (JSON has no NaN or infinity; 1e999 overflows).
  std::string text = PolicyFileText(testing::SamplePolicyFile());
  const std::size_t at = text.find("\"clip\": ");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, text.find(',', at) - at, "\"clip\": 1e999");
  const std::string message = ErrorOf(text);
  EXPECT_TRUE(StartsWith(message, "not a valid policy file (JSON: ")) << message;
  EXPECT_NE(message.find("1e999"), std::string::npos) << message;
}

TEST(PolicyFileTest, AnArchitectureThatDoesNotHoldTogether) {
  EXPECT_EQ(ErrorOf(Edited([](Json& d) { d["architecture"]["hidden"][0] = 0; })),
            "architecture.hidden[0]: expected a width in [1, 4096]");
  EXPECT_EQ(ErrorOf(Edited([](Json& d) { d["architecture"]["hidden"] = 5; })),
            "architecture.hidden: expected an array of widths");
  EXPECT_EQ(ErrorOf(Edited([](Json& d) { d["features"]["dim"] = 5; })),
            "features.dim: 5 features do not make the input of 6 entries");
  EXPECT_EQ(ErrorOf(Edited([](Json& d) { d["architecture"]["activation"] = "relu"; })),
            "architecture.activation: expected \"tanh\"");
  EXPECT_EQ(ErrorOf(Edited([](Json& d) { d["architecture"]["action_dim"] = 0; })),
            "architecture.action_dim: 0 is below 1");
  // Sizes that would overflow the networks' int offsets or exhaust memory before the weights are
  // read (a corrupt or hostile file), refused before anything is built.
  EXPECT_EQ(ErrorOf(Edited([](Json& d) { d["architecture"]["action_dim"] = 2000000000; })),
            "architecture.action_dim: 2000000000 is above 65536");
  EXPECT_EQ(ErrorOf(Edited([](Json& d) { d["architecture"]["input_dim"] = 4294967302; })),
            "architecture.input_dim: 4294967302 is above 65536");
  EXPECT_EQ(ErrorOf(Edited([](Json& d) { d["architecture"]["hidden"][0] = 4294967301; })),
            "architecture.hidden[0]: expected a width in [1, 4096]");
  EXPECT_EQ(ErrorOf(Edited([](Json& d) {
              d["architecture"]["hidden"] = std::vector<int>(200, 4096);
            })).rfind("architecture: ", 0),
            0u);
  // A wider hidden layer than the weights hold: the weights are named.
  EXPECT_EQ(ErrorOf(Edited([](Json& d) { d["architecture"]["hidden"][1] = 4; })),
            "weights.actor[1].weight: expected 4 rows of 5");
}

// Found while writing fuzz/policy_file_fuzz: an architecture of two hidden layers of 4096 in a
// file of a few hundred bytes had the reader allocate its 33.6 million weights (269 MB) before
// finding that the file holds none of them. The weights' shapes are checked first now.
TEST(PolicyFileTest, TheWeightsShapesAreCheckedBeforeTheyAreAllocated) {
  EXPECT_EQ(ErrorOf(Edited([](Json& d) {
              d["architecture"]["hidden"] = {4096, 4096};
            })),
            "weights.actor[0].weight: expected 4096 rows of 6");
  // A bias or a critic layer of the wrong length is named before any weight is read.
  EXPECT_EQ(ErrorOf(Edited([](Json& d) {
              d["weights"]["actor"][0]["weight"][0][0] = "x";
              d["weights"]["critic"][2]["bias"].push_back(0);
            })),
            "weights.critic[2].bias: 2 entries, the architecture needs 1");
}

TEST(PolicyFileTest, ReadingAFileNamesItsPath) {
  const testing::TempDir dir("bb-policy-file");
  const std::string path = dir.Write("p.json", PolicyFileText(testing::SamplePolicyFile()));
  EXPECT_EQ(ReadPolicyFile(path).task, "mountain-hike");
  try {
    ReadPolicyFile(dir.Path("missing.json"));
    ADD_FAILURE() << "no error for a missing file";
  } catch (const InputError& e) {
    EXPECT_TRUE(StartsWith(e.what(), dir.Path("missing.json") + ": ")) << e.what();
  }
  const std::string half = dir.Write("half.json", testing::Slurp(path).substr(0, 100));
  try {
    ReadPolicyFile(half);
    ADD_FAILURE() << "no error for a truncated file";
  } catch (const InputError& e) {
    EXPECT_TRUE(StartsWith(e.what(), half + ": not a valid policy file")) << e.what();
  }
}

}  // namespace
}  // namespace bb
