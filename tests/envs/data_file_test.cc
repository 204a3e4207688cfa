#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "bb/core/error.h"
#include "bb/envs/model_file.h"
#include "support/file_error.h"
#include "support/temp_dir.h"

namespace bb {
namespace {

using ::bb::testing::TempDir;

// n = 2 states, m = 1 input, p = 2 observations (the reader only looks at the dimensions).
LinearModel TwoStateModel(int inputs = 1) {
  LinearModel model;
  model.A = Mat::Identity(2, 2);
  model.B = Mat::Ones(2, inputs);
  model.C = Mat::Identity(2, 2);
  model.process_noise = NoiseBound::MakeBox(Vec::Constant(2, 0.1));
  model.observation_noise = NoiseBound::MakeBox(Vec::Constant(2, 0.1));
  model.initial_set = Ellipsoid(Vec::Zero(2), Mat::Identity(2, 2));
  return model;
}

class DataFileTest : public ::testing::Test {
 protected:
  // The one-line message ReadDataFile throws for `contents`, with the file path removed.
  std::string ErrorFor(const std::string& contents, const LinearModel& model = TwoStateModel()) {
    return ::bb::testing::FileErrorFor(dir_, "data.csv", contents, [&](const std::string& path) {
      static_cast<void>(ReadDataFile(path, model));
    });
  }
  TempDir dir_;
};

TEST_F(DataFileTest, ReadsRowsAndMissingObservations) {
  const Trajectory traj = ReadDataFile(dir_.Write("data.csv",
                                                  "t,u0,y0,y1\n"
                                                  "0,0.5,1.0,2.0\n"
                                                  "1,-0.5,,\n"
                                                  "2.5,+1e-3,3,-4e-1\n"),
                                       TwoStateModel());
  ASSERT_EQ(traj.steps(), 3);
  EXPECT_FALSE(traj.has_truth());
  EXPECT_EQ(traj.times, (std::vector<double>{0, 1, 2.5}));
  EXPECT_EQ(traj.observed, (std::vector<std::uint8_t>{1, 0, 1}));
  EXPECT_TRUE(traj.inputs == (Mat(1, 3) << 0.5, -0.5, 1e-3).finished());
  EXPECT_EQ(traj.observations(0, 0), 1.0);
  EXPECT_EQ(traj.observations(1, 0), 2.0);
  EXPECT_EQ(traj.observations(0, 2), 3.0);
  EXPECT_EQ(traj.observations(1, 2), -0.4);
  EXPECT_TRUE(std::isnan(traj.observations(0, 1)));
}

TEST_F(DataFileTest, ReadsTruthCrlfBlanksAndNoInputs) {
  const Trajectory traj = ReadDataFile(dir_.Write("data.csv",
                                                  "t, y0, y1, x0, x1\r\n"
                                                  "0, 1, 2, 0.9, 2.1\r\n"
                                                  "\r\n"
                                                  "1, , , 1.1, 1.9\r\n"
                                                  "\n"),
                                       TwoStateModel(0));
  ASSERT_EQ(traj.steps(), 2);
  ASSERT_TRUE(traj.has_truth());
  EXPECT_EQ(traj.inputs.rows(), 0);
  EXPECT_TRUE(traj.states == (Mat(2, 2) << 0.9, 1.1, 2.1, 1.9).finished());
  EXPECT_EQ(traj.observed, (std::vector<std::uint8_t>{1, 0}));
}

// Spreadsheet programs write a UTF-8 byte-order mark before the header; it was rejected with a
// header that looked identical to the expected one.
TEST_F(DataFileTest, AcceptsAByteOrderMark) {
  const Trajectory traj = ReadDataFile(
      dir_.Write("data.csv", "\xEF\xBB\xBFt,u0,y0,y1\n0,1,2,3\n1,1,2,3\n"), TwoStateModel());
  EXPECT_EQ(traj.steps(), 2);
}

// The file line of each step, for later messages about a step ("d.csv:10"), blank lines counted.
TEST_F(DataFileTest, ReportsTheFileLineOfEachStep) {
  std::vector<int> lines;
  ReadDataFile(dir_.Write("data.csv", "t,u0,y0,y1\n\n0,1,2,3\n\n\n1,1,2,3\n"), TwoStateModel(),
               &lines);
  EXPECT_EQ(lines, (std::vector<int>{3, 6}));
}

// A 10 MB bad token or a 1 MB header is quoted as a short excerpt: one short line.
TEST_F(DataFileTest, LongBadTextGivesAShortMessage) {
  const std::string token(10'000'000, '9');
  EXPECT_LT(ErrorFor("t,u0,y0,y1\n0,1,2," + token + "x\n").size(), 150u);
  EXPECT_LT(ErrorFor(std::string(1'000'000, 'h') + "\n0,1,2,3\n").size(), 200u);
}

TEST_F(DataFileTest, MissingFile) {
  const std::string missing = dir_.Path("absent.csv");
  try {
    ReadDataFile(missing, TwoStateModel());
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), missing + ": no such file");
  }
}

struct BadData {
  std::string contents;
  std::string message;  // what follows "<path>"
};

TEST_F(DataFileTest, EveryBadInputNamesTheLine) {
  const std::string header = "t,u0,y0,y1\n";
  const std::vector<BadData> cases = {
      {"", ": empty file (expected the header t,u0,y0,y1)"},
      {header, ": no data rows after the header"},
      {"t,y0,y1\n0,1,2\n",
       ":1: expected the header t,u0,y0,y1 (optionally followed by x0,x1), got 't,y0,y1'"},
      {"t,u0,y0,y1,x0\n0,1,2,3,4\n",
       ":1: expected the header t,u0,y0,y1 (optionally followed by x0,x1), got 't,u0,y0,y1,x0'"},
      {"t,u0,y1,y0\n0,1,2,3\n",
       ":1: expected the header t,u0,y0,y1 (optionally followed by x0,x1), got 't,u0,y1,y0'"},
      {header + "0,1,2,3\n1,1,2\n", ":3: expected 4 cells, got 3"},
      {header + "0,1,2,3\n\n1,1,2,3,4\n", ":4: expected 4 cells, got 5"},
      {header + "0,1,2,3\n1,1,2,abc\n", ":3: y1: 'abc' is not a number"},
      {header + "0,1,2,\"3\"\n", ":2: y1: '\"3\"' is not a number"},
      {header + "0,1,2,3\x01\n", ":2: y1: '3\\x01' is not a number"},
      {header + "0,1,2,1.0.0\n", ":2: y1: '1.0.0' is not a number"},
      {header + "0,1,2,0x10\n", ":2: y1: '0x10' is not a number"},
      {header + "0,1,nan,3\n", ":2: y0: 'nan' is not a finite number"},
      {header + "0,inf,2,3\n", ":2: u0: 'inf' is not a finite number"},
      {header + "0,1,2,-Infinity\n", ":2: y1: '-Infinity' is not a finite number"},
      {header + "0,1,2,1e999\n", ":2: y1: '1e999' is too large for a double (above 1.798e+308)"},
      {header + "0,1,2,1e-999\n",
       ":2: y1: '1e-999' is too close to zero for a double (nonzero but below 4.9e-324, the "
       "smallest subnormal)"},
      {header + "0,1,2,3\n0,1,2,3\n",
       ":3: t: '0' does not follow 0 (line 2); t must increase strictly"},
      {header + "0,1,2,3\n\n2,1,2,3\n1.5,1,2,3\n",
       ":5: t: '1.5' does not follow 2 (line 4); t must increase strictly"},
      {"t,u0,y0,y1\r0,1,2,3\r1,1,2,3\r",
       ":1: a line break is a bare CR (lines that end in CR only); end lines with LF or CR LF"},
      {"t,u0,\xC2\xA0y0,y1\n0,1,2,3\n",
       ":1: expected the header t,u0,y0,y1 (optionally followed by x0,x1), got "
       "'t,u0,\\xc2\\xa0y0,y1'"},
      {header + "0,1,2,\n",
       ":2: y1: empty while other y cells are given (leave every y cell empty for a missing "
       "observation)"},
      {header + "0,,2,3\n", ":2: u0: empty cell (a number is required)"},
      {header + ",1,2,3\n", ":2: t: empty cell (a number is required)"},
      {"t,u0,y0,y1,x0,x1\n0,1,2,3,4,\n", ":2: x1: empty cell (a number is required)"},
  };
  for (const BadData& c : cases) EXPECT_EQ(ErrorFor(c.contents), c.message) << c.contents;
}

}  // namespace
}  // namespace bb
