// `beliefbench falsify --results DIR`: the search as an experiment of kind falsify in
// DIR/results.sqlite, with the figures the command prints, and the worst trajectory beside it.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "cli/sqlite_rows.h"
#include "support/cli_harness.h"

namespace {

namespace fs = std::filesystem;

using bb::testing::Query;
using bb::testing::Reals;
using bb::testing::Slurp;

class FalsifyResultsTest : public bb::testing::CliFixture {
 protected:
  FalsifyResultsTest() : CliFixture("bb-falsify-results") {}
};

const std::vector<std::string> kSearch = {"falsify",
                                          "--scenario",
                                          "constant-velocity",
                                          "--estimator",
                                          "kf",
                                          "--param",
                                          "confidence=0.9",
                                          "--budget",
                                          "300",
                                          "--horizon",
                                          "10",
                                          "--seed",
                                          "5"};

TEST_F(FalsifyResultsTest, WritesTheSearchAndItsCounterexample) {
  std::vector<std::string> args = kSearch;
  args.insert(args.end(), {"--out", "f.csv", "--results", "res", "--quiet"});
  const bb::testing::CliResult r = Run(args);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("wrote res/results.sqlite and res/counterexample.csv"), std::string::npos)
      << r.out;
  const fs::path db = dir_ / "res" / "results.sqlite";
  EXPECT_EQ(Query(db, "SELECT kind, suite_name, status, seed, trials, steps FROM experiment"),
            (std::vector<std::vector<std::string>>{
                {"falsify", "falsify", "finished", "5", "300", "10"}}));
  EXPECT_EQ(Query(db, "SELECT suite_text FROM experiment").at(0).at(0),
            "beliefbench falsify --scenario constant-velocity --estimator kf --param "
            "confidence=0.9 --budget 300 --horizon 10 --seed 5 --out f.csv --results res --quiet");
  EXPECT_EQ(Query(db,
                  "SELECT scenario, scenario_params, estimator, estimator_params, horizon, "
                  "budget, evaluations, guarantee, level, guarantee_broken FROM falsification"),
            (std::vector<std::vector<std::string>>{{"constant-velocity", "{}", "kf",
                                                    "{\"confidence\":\"0.9\"}", "10", "300", "300",
                                                    "confidence", "0.9", "0"}}));
  // The value and the step the command printed ("largest normalised distance V at step S").
  const std::string marker = "largest normalised distance ";
  const std::size_t at = r.out.find(marker);
  ASSERT_NE(at, std::string::npos) << r.out;
  const double printed = std::stod(r.out.substr(at + marker.size()));
  const std::vector<double> value = Reals(db, "SELECT value FROM falsification");
  ASSERT_EQ(value.size(), 1u);
  EXPECT_NEAR(value[0], printed, 1e-10 * printed);
  const std::size_t step_at = r.out.find(" at step ", at);
  EXPECT_EQ(Query(db, "SELECT step FROM falsification").at(0).at(0),
            std::to_string(std::stoi(r.out.substr(step_at + 9))));
  // The counterexample: the file beside the database, its text in the row, and --out's file.
  EXPECT_EQ(Slurp(dir_ / "res" / "counterexample.csv"), Slurp(dir_ / "f.csv"));
  EXPECT_EQ(Query(db, "SELECT counterexample FROM falsification").at(0).at(0),
            Slurp(dir_ / "f.csv"));
  EXPECT_EQ(Query(db, "SELECT count(*) FROM cell").at(0).at(0), "0");
}

TEST_F(FalsifyResultsTest, RefusesAResultsFolderItWouldSpoil) {
  bb::testing::WriteFile(dir_ / "file", "x");
  std::vector<std::string> onto_file = kSearch;
  onto_file.insert(onto_file.end(), {"--results", "file"});
  ExpectBadInput(onto_file, "--results file: exists and is not a folder");
  std::vector<std::string> out_inside = kSearch;
  out_inside.insert(out_inside.end(), {"--out", "res/f.csv", "--results", "res"});
  fs::create_directory(dir_ / "res");
  ExpectBadInput(out_inside, "--results res: holds the input");
}

}  // namespace
