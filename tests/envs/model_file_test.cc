#include "bb/envs/model_file.h"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cctype>
#include <string>
#include <vector>

#include "bb/core/box.h"
#include "bb/core/error.h"
#include "support/file_error.h"
#include "support/temp_dir.h"

namespace bb {
namespace {

using ::bb::testing::TempDir;

constexpr const char* kGoodModel = R"(# a 2-state model
A: [[1, 0.1], [0, 1]]
B: [[0], [0.1]]
C: [[1, 0]]
process_noise: {box: [0.01, 0.02]}
observation_noise:
  ellipsoid: [[0.04]]
initial_set: {center: [0, 1], shape: [[1, 0], [0, 2]]}
)";

// The good model with one line replaced: `key` is the line's leading text up to ':'.
std::string WithLine(const std::string& key, const std::string& replacement) {
  std::string text = kGoodModel;
  const std::size_t start = text.find("\n" + key + ":");
  EXPECT_NE(start, std::string::npos) << key;
  std::size_t end = text.find('\n', start + 1);
  // A block mapping continues on indented lines.
  while (end + 1 < text.size() && text[end + 1] == ' ') end = text.find('\n', end + 1);
  return text.substr(0, start + 1) + replacement + text.substr(end);
}

class ModelFileTest : public ::testing::Test {
 protected:
  // The one-line message ReadModelFile throws for `contents`, with the file path removed.
  std::string ErrorFor(const std::string& contents) {
    return ::bb::testing::FileErrorFor(dir_, "model.yaml", contents, [](const std::string& path) {
      static_cast<void>(ReadModelFile(path));
    });
  }
  TempDir dir_;
};

TEST_F(ModelFileTest, ReadsAGoodModel) {
  const LinearModel model = ReadModelFile(dir_.Write("model.yaml", kGoodModel));
  EXPECT_TRUE(model.A == (Mat(2, 2) << 1, 0.1, 0, 1).finished());
  EXPECT_TRUE(model.B == (Mat(2, 1) << 0, 0.1).finished());
  EXPECT_TRUE(model.C == (Mat(1, 2) << 1, 0).finished());
  ASSERT_TRUE(model.process_noise.is_box());
  EXPECT_TRUE(model.process_noise.half_widths() == (Vec(2) << 0.01, 0.02).finished());
  ASSERT_FALSE(model.observation_noise.is_box());
  EXPECT_EQ(model.observation_noise.ellipsoid_shape()(0, 0), 0.04);
  EXPECT_TRUE(model.initial_set.center() == (Vec(2) << 0, 1).finished());
  EXPECT_TRUE(model.initial_set.shape() == (Mat(2, 2) << 1, 0, 0, 2).finished());
}

TEST_F(ModelFileTest, BIsOptional) {
  const LinearModel model = ReadModelFile(dir_.Write("model.yaml", WithLine("B", "# no input")));
  EXPECT_EQ(model.input_dim(), 0);
  EXPECT_EQ(model.B.rows(), 2);
}

TEST_F(ModelFileTest, BoxInitialSetBecomesItsMinimumTraceEnclosingEllipsoid) {
  const LinearModel model = ReadModelFile(dir_.Write(
      "model.yaml", WithLine("initial_set", "initial_set: {center: [1, 2], box: [0.5, 2]}")));
  const Ellipsoid expected =
      Box::Centered((Vec(2) << 1, 2).finished(), (Vec(2) << 0.5, 2).finished())
          .MinTraceEnclosingEllipsoid();
  EXPECT_TRUE(model.initial_set.center() == expected.center());
  EXPECT_TRUE(model.initial_set.shape().isApprox(expected.shape(), 1e-15));
  // derivations.md §1: P = (sum_i q_i) diag(q_i) = 2.5 diag(0.5, 2).
  EXPECT_NEAR(model.initial_set.shape()(0, 0), 1.25, 1e-15);
  EXPECT_NEAR(model.initial_set.shape()(1, 1), 5.0, 1e-15);
}

TEST_F(ModelFileTest, MissingFileAndDirectory) {
  const std::string missing = dir_.Path("nope.yaml");
  try {
    ReadModelFile(missing);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), missing + ": no such file");
  }
  try {
    ReadModelFile(dir_.Path(""));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("is a directory"), std::string::npos) << e.what();
  }
}

TEST_F(ModelFileTest, UnreadableFile) {
  if (::geteuid() == 0) GTEST_SKIP() << "root reads files whatever their mode";
  const std::string locked = dir_.Write("locked.yaml", kGoodModel);
  ::chmod(locked.c_str(), 0);
  try {
    ReadModelFile(locked);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), locked + ": cannot open file: Permission denied");
  }
}

TEST_F(ModelFileTest, YamlThatDoesNotParseNamesTheLine) {
  const std::string message = ErrorFor("A: [[1]]\nC: [[1]]\nB: ]\n");
  EXPECT_EQ(message.rfind(":3:", 0), 0u) << message;
  EXPECT_NE(message.find("not valid YAML"), std::string::npos) << message;
}

// ":<line>:<column>" removed from the front of `message` (what follows the path).
std::string WithoutPosition(const std::string& message) {
  std::size_t at = 0;
  for (int part = 0; part < 2; ++part) {
    if (at >= message.size() || message[at] != ':') return message;
    std::size_t digits = at + 1;
    while (digits < message.size() && std::isdigit(static_cast<unsigned char>(message[digits]))) {
      ++digits;
    }
    if (digits == at + 1) return message;
    at = digits;
  }
  return message.substr(at);
}

struct BadModel {
  std::string contents;
  std::string message;  // what follows "<path>: "
};

TEST_F(ModelFileTest, EveryBadInputNamesTheKey) {
  const std::vector<BadModel> cases = {
      {"",
       "empty model (expected keys A, C, process_noise, observation_noise, initial_set and "
       "optionally B)"},
      {"- 1\n- 2\n",
       "expected a mapping with keys A, B, C, process_noise, observation_noise, "
       "initial_set, got a list"},
      {std::string(kGoodModel) + "D: [[1]]\n",
       "D: unknown key (valid: A, B, C, process_noise, observation_noise, initial_set)"},
      {WithLine("C", ""), "C: missing (required)"},
      {WithLine("process_noise", ""), "process_noise: missing (required)"},
      {WithLine("initial_set", ""), "initial_set: missing (required)"},
      {std::string(kGoodModel) + "A: [[1]]\n", "A: duplicate key"},
      // Matrices.
      {WithLine("A", "A: 1"), "A: expected a matrix (a list of rows), got '1'"},
      {WithLine("A", "A: [1, 2]"), "A[0]: expected a row (a list of numbers), got '1'"},
      {WithLine("A", "A: []"), "A: expected a matrix (a list of rows), got an empty list"},
      {WithLine("A", "A: [[1, 0], []]"), "A[1]: empty row"},
      {WithLine("A", "A: [[1, 0, 0], [0, 1, 0]]"), "A: expected a square matrix, got 2 x 3"},
      {WithLine("A", "A: [[1, 0], [0]]"), "A[1]: ragged rows: expected 2 entries like A[0], got 1"},
      {WithLine("B", "B: [[1]]"), "B: expected 2 rows (the state dimension, from A), got 1"},
      {WithLine("C", "C: [[1, 0, 0]]"),
       "C: expected 2 columns (the state dimension, from A), got 3"},
      // Numbers.
      {WithLine("A", "A: [[1, .nan], [0, 1]]"), "A[0][1]: '.nan' is not a finite number"},
      {WithLine("A", "A: [[1, 0], [.inf, 1]]"), "A[1][0]: '.inf' is not a finite number"},
      {WithLine("C", "C: [[abc, 0]]"), "C[0][0]: 'abc' is not a number"},
      {WithLine("C", "C: [[1e400, 0]]"),
       "C[0][0]: '1e400' is too large for a double (above 1.798e+308)"},
      {WithLine("C", "C: [[true, 0]]"), "C[0][0]: 'true' is not a number"},
      {WithLine("C", "C: [[~, 0]]"), "C[0][0]: expected a number, got nothing"},
      // Noise bounds.
      {WithLine("process_noise", "process_noise: {box: [0.01, -0.1]}"),
       "process_noise.box[1]: negative half-width -0.1"},
      {WithLine("process_noise", "process_noise: {box: [0.01, -.Inf]}"),
       "process_noise.box[1]: '-.Inf' is not a finite number"},
      {WithLine("process_noise", "process_noise: {box: [0.01, 0.02, 0.03]}"),
       "process_noise.box: expected 2 entries (the state dimension), got 3"},
      {WithLine("process_noise", "process_noise: {ball: [1, 1]}"),
       "process_noise.ball: unknown key (valid: box, ellipsoid)"},
      {WithLine("process_noise", "process_noise: {}"),
       "process_noise: expected one of box, ellipsoid"},
      {WithLine("process_noise", "process_noise: [0.01, 0.02]"),
       "process_noise: expected a mapping with keys box, ellipsoid, got a list"},
      {WithLine("process_noise", "process_noise: {box: [1, 1], ellipsoid: [[1, 0], [0, 1]]}"),
       "process_noise: expected exactly one of box, ellipsoid, got both"},
      {WithLine("process_noise", "process_noise: {ellipsoid: [[1, 2], [2, 1]]}"),
       "process_noise.ellipsoid: not positive semidefinite (smallest eigenvalue -1)"},
      {WithLine("process_noise", "process_noise: {ellipsoid: [[1, 0.5], [0, 1]]}"),
       "process_noise.ellipsoid: not symmetric (largest |P - P^T| entry 0.5)"},
      {WithLine("observation_noise", "observation_noise: {ellipsoid: [[1, 0], [0, 1]]}"),
       "observation_noise.ellipsoid: expected 1 x 1 (the observation dimension), got 2 x 2"},
      {WithLine("observation_noise", "observation_noise: {box: [0.1, 0.1]}"),
       "observation_noise.box: expected 1 entries (the observation dimension), got 2"},
      // Initial set.
      {WithLine("initial_set", "initial_set: {shape: [[1, 0], [0, 1]]}"),
       "initial_set.center: missing (required)"},
      {WithLine("initial_set", "initial_set: {center: [0, 0]}"),
       "initial_set: expected one of shape, box"},
      {WithLine("initial_set",
                "initial_set: {center: [0, 0], shape: [[1, 0], [0, 1]], box: [1, 1]}"),
       "initial_set: expected exactly one of shape, box, got both"},
      {WithLine("initial_set", "initial_set: {center: [0, 0], radius: 1}"),
       "initial_set.radius: unknown key (valid: center, shape, box)"},
      {WithLine("initial_set", "initial_set: {center: [0], box: [1, 1]}"),
       "initial_set.center: expected 2 entries (the state dimension), got 1"},
      {WithLine("initial_set", "initial_set: {center: [.inf, 0], box: [1, 1]}"),
       "initial_set.center[0]: '.inf' is not a finite number"},
      {WithLine("initial_set", "initial_set: {center: [0, 0], box: [1, -2]}"),
       "initial_set.box[1]: negative half-width -2"},
      {WithLine("initial_set", "initial_set: {center: [0, 0], shape: [[1, 0], [1, 1]]}"),
       "initial_set.shape: not symmetric (largest |P - P^T| entry 1)"},
      {WithLine("initial_set", "initial_set: {center: [0, 0], shape: [[-1, 0], [0, 1]]}"),
       "initial_set.shape: not positive semidefinite (smallest eigenvalue -1)"},
      {WithLine("initial_set", "initial_set: {center: [0, 0], shape: [[1, 0, 0], [0, 1, 0]]}"),
       "initial_set.shape: expected 2 x 2 (the state dimension), got 2 x 3"},
  };
  for (const BadModel& c : cases) {
    EXPECT_EQ(WithoutPosition(ErrorFor(c.contents)), ": " + c.message) << c.contents;
  }
}

// Every message has the shape of the other YAML readers (suite, gain file):
// "<file>:<line>:<column>: <key>: <what>", the position of the offending value.
TEST_F(ModelFileTest, MessagesGiveThePositionOfTheValue) {
  EXPECT_EQ(ErrorFor(WithLine("A", "A: [[1, 0],\n    [.inf, 1]]")),
            ":3:6: A[1][0]: '.inf' is not a finite number");
  EXPECT_EQ(ErrorFor(WithLine("C", "")), ":2:1: C: missing (required)");
  EXPECT_EQ(ErrorFor(std::string(kGoodModel) + "D: [[1]]\n"),
            ":9:1: D: unknown key (valid: A, B, C, process_noise, observation_noise, initial_set)");
}

// Found by fuzz/model_file_fuzz's invariants on a hand-made input (huge half-widths): a box
// initial set of half-widths 1e200 was accepted as an ellipsoid of infinite shape, (sum_j q_j) q_i
// overflowing; and a shape with entries near the largest double was refused with "smallest
// eigenvalue -nan".
TEST_F(ModelFileTest, SetsThatOverflowADoubleAreRefusedByName) {
  EXPECT_EQ(WithoutPosition(ErrorFor(
                WithLine("initial_set", "initial_set: {center: [0, 0], box: [1e200, 1e200]}"))),
            ": initial_set.box: half-widths too large: the enclosing ellipsoid's shape, "
            "(sum_j q_j) q_i on its diagonal, overflows a double");
  EXPECT_EQ(WithoutPosition(ErrorFor(WithLine(
                "initial_set",
                "initial_set: {center: [0, 0], shape: [[1e308, -1e308], [-1e308, 1e308]]}"))),
            ": initial_set.shape: entries too large: an eigenvalue overflows a double");
  // Large but representable: accepted as they are.
  const LinearModel model = ReadModelFile(dir_.Write(
      "model.yaml", WithLine("initial_set", "initial_set: {center: [0, 0], box: [1e150, 1e150]}")));
  EXPECT_DOUBLE_EQ(model.initial_set.shape()(0, 0), 2e300);
}

// Found by fuzzing (fuzz/gain_file_fuzz): YAML text is UTF-8, and a byte that is not is refused
// where it is (yaml-cpp passed it through into the values). Well-formed UTF-8, and UTF-16 with its
// byte-order mark (yaml-cpp decodes it), read as before.
TEST_F(ModelFileTest, TextThatIsNotUtf8IsRefusedWhereItIs) {
  EXPECT_EQ(ErrorFor(WithLine("C", "C: [[1, 0]]  # caf\xE9")),
            ":4:19: not valid YAML: byte 0xe9 is not UTF-8 (save the file as UTF-8)");
  EXPECT_EQ(ErrorFor("\xC0\xAF"),
            ":1:1: not valid YAML: byte 0xc0 is not UTF-8 (save the file as UTF-8)");
  EXPECT_EQ(ErrorFor("A: [[1]] # \xED\xA0\x80"),
            ":1:12: not valid YAML: byte 0xed is not UTF-8 (save the file as UTF-8)");
  EXPECT_EQ(ReadModelFile(dir_.Write("model.yaml", WithLine("C", "C: [[1, 0]]  # caf\xC3\xA9")))
                .obs_dim(),
            1);
  std::string utf16 = "\xFF\xFE";
  for (const char c : std::string(kGoodModel)) utf16 += std::string{c, '\0'};
  EXPECT_EQ(ReadModelFile(dir_.Write("model.yaml", utf16)).state_dim(), 2);
}

// yaml-cpp says only "bad file" when its recursion guard stops a deep nesting.
TEST_F(ModelFileTest, DeepNestingSaysSo) {
  const std::string message = ErrorFor("A: " + std::string(5000, '[') + std::string(5000, ']'));
  EXPECT_NE(message.find("not valid YAML: nested too deep"), std::string::npos) << message;
  EXPECT_EQ(message.find("bad file"), std::string::npos) << message;
}

// A key that holds a line break or control bytes is quoted, escaped: still one line.
TEST_F(ModelFileTest, StrangeKeysAreQuotedShort) {
  const std::string message =
      ErrorFor(std::string(kGoodModel) + "\"x\\ny\\0" + std::string(100, 'z') + "\": 1\n");
  EXPECT_NE(message.find(": 'x\\ny\\0zzz"), std::string::npos) << message;
  EXPECT_LT(message.size(), 200u) << message;
}

}  // namespace
}  // namespace bb
