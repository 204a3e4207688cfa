// `beliefbench report` end to end on good and bad input: the files it writes and where, the
// comparison of two runs, and the one-line errors that leave everything as it was.
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <filesystem>
#include <string>

#include "cli/report_suites.h"
#include "support/cli_harness.h"
#include "support/results_fixture.h"

namespace {

namespace fs = std::filesystem;

using bb::testing::Slurp;
using bb::testing::WriteFile;

bool Has(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

class ReportCliTest : public bb::testing::CliFixture {
 protected:
  ReportCliTest() : CliFixture("bb-report-cli") {}

  // Runs the open-loop report suite with `seed` into dir_/`out`.
  void RunSuite(const std::string& out, int seed) {
    WriteFile(dir_ / (out + ".yaml"), bb::testing::ReportOpenLoopSuite(seed));
    const auto r = Run({"run", out + ".yaml", "--out", out, "--quiet"});
    ASSERT_EQ(r.status, 0) << r.err;
  }
};

TEST_F(ReportCliTest, WritesPageAndSummaryIntoTheResultsFolder) {
  RunSuite("a", 1);
  const auto r = Run({"report", "a"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.out, "a/report.html\n");
  EXPECT_EQ(r.err, "");
  const std::string page = Slurp(dir_ / "a" / "report.html");
  EXPECT_TRUE(Has(page, "<script type=\"application/json\" id=\"report-data\">"));
  EXPECT_TRUE(Has(page, "Chart.js v3"));  // inlined, not linked
  EXPECT_FALSE(Has(page, "<script src="));
  const std::string md = Slurp(dir_ / "a" / "report.md");
  EXPECT_TRUE(Has(md, "# beliefbench report: report-open")) << md;
  EXPECT_TRUE(Has(md, "(schema version 3)")) << md;
  // The build's instruction set, as --version prints it.
  EXPECT_TRUE(Has(md, std::string(", instruction set ") + BB_INSTRUCTION_SET + "\n")) << md;
  EXPECT_TRUE(Has(md, "| scalar | boundary | - | sm-ellipsoid | guaranteed | yes |")) << md;
  EXPECT_FALSE(Has(md, "## Closed loop")) << md;

  // The report lives in the results folder, and a new run into it still replaces the folder.
  const auto again = Run({"run", "a.yaml", "--out", "a", "--quiet"});
  EXPECT_EQ(again.status, 0) << again.err;
  EXPECT_FALSE(fs::exists(dir_ / "a" / "report.html"));
}

TEST_F(ReportCliTest, ComparesASecondRunAndWritesWhereToldFromADatabaseFile) {
  RunSuite("a", 1);
  RunSuite("b", 2);
  const auto r = Run({"report", "a/results.sqlite", "b", "--out", "cmp/new"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.out, "cmp/new/report.html\n");
  const std::string md = Slurp(dir_ / "cmp" / "new" / "report.md");
  EXPECT_TRUE(Has(md, "## Comparison: B = `b/results.sqlite` against A = `a/results.sqlite`"))
      << md;
  EXPECT_TRUE(Has(md, "4 cells matched")) << md;
  EXPECT_TRUE(Has(md, "0 only in A, 0 only in B")) << md;
  // Guaranteed sets on both sides: containment ratio 1. Open loop: no policy or return columns.
  EXPECT_TRUE(Has(md, "| scalar | boundary | sm-ellipsoid | 1.0000 [")) << md;
  EXPECT_TRUE(Has(md, "] | 1.000x | ")) << md;
  EXPECT_FALSE(Has(md, "return A")) << md;
  EXPECT_FALSE(fs::exists(dir_ / "a" / "report.html"));

  // A report from a .sqlite file alone goes beside it.
  const auto beside = Run({"report", "b/results.sqlite"});
  ASSERT_EQ(beside.status, 0) << beside.err;
  EXPECT_EQ(beside.out, "b/report.html\n");
}

TEST_F(ReportCliTest, ClosedLoopSummary) {
  WriteFile(dir_ / "c.yaml",
            bb::testing::ReportClosedLoopSuite(bb::testing::CommittedHikePolicy()));
  ASSERT_EQ(Run({"run", "c.yaml", "--out", "c", "--quiet"}).status, 0);
  const auto r = Run({"report", "c"});
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string md = Slurp(dir_ / "c" / "report.md");
  EXPECT_TRUE(Has(md, "## Closed loop")) << md;
  EXPECT_TRUE(Has(md, "| safe-nav | uniform | greedy | observation | ")) << md;
  EXPECT_TRUE(Has(md, "3 episodes")) << md;
  EXPECT_TRUE(Has(md, "| hike | uniform | ppo | sm-ellipsoid | ")) << md;
  // The PPO policy's learning curve, read from beside the policy file, is in the page's data.
  const std::string page = Slurp(dir_ / "c" / "report.html");
  EXPECT_TRUE(Has(page, "\"learning_curves\":[{\"estimator\":\"sm-ellipsoid\""));
  EXPECT_TRUE(Has(page, "sm-ellipsoid-seed1.curve.csv"));
}

TEST_F(ReportCliTest, ReadsAVersion1Database) {
  bb::testing::WriteFixtureDatabase(dir_ / "v1.sqlite", 1);
  const auto r = Run({"report", "v1.sqlite", "--out", "v1"});
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string md = Slurp(dir_ / "v1" / "report.md");
  EXPECT_TRUE(Has(md, "(schema version 1)")) << md;
  EXPECT_TRUE(Has(md, "| scalar | boundary | - | pf | - | failed | pf: exploded |")) << md;
}

// Version 2 has no instruction set: the metadata line ends at the compiler.
TEST_F(ReportCliTest, ReadsAVersion2Database) {
  bb::testing::WriteFixtureDatabase(dir_ / "v2.sqlite", 2);
  const auto r = Run({"report", "v2.sqlite", "--out", "v2"});
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string md = Slurp(dir_ / "v2" / "report.md");
  EXPECT_TRUE(Has(md, "(schema version 2)")) << md;
  EXPECT_TRUE(Has(md, "- beliefbench 0.1.0 (commit abc123), build Release, compiler GCC 12\n"))
      << md;
  EXPECT_FALSE(Has(md, "instruction set")) << md;
  EXPECT_TRUE(Has(md, "| scalar | uniform | - | kf | conf 0.99 | **no** |")) << md;
}

TEST_F(ReportCliTest, ReadsTheInstructionSetOfAVersion3Database) {
  bb::testing::WriteFixtureDatabase(dir_ / "v3.sqlite", 3);
  const auto r = Run({"report", "v3.sqlite", "--out", "v3"});
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string md = Slurp(dir_ / "v3" / "report.md");
  EXPECT_TRUE(Has(md, "(schema version 3)")) << md;
  EXPECT_TRUE(Has(md, std::string("compiler GCC 12, instruction set ") +
                          bb::testing::kFixtureInstructionSet + "\n"))
      << md;
  // The page lists every column of the experiment row.
  EXPECT_TRUE(Has(Slurp(dir_ / "v3" / "report.html"), "\"instruction_set\""));
}

TEST_F(ReportCliTest, FalsificationSearch) {
  const auto search = Run({"falsify", "--scenario", "scalar", "--estimator", "kf", "--budget",
                           "100", "--results", "f", "--quiet"});
  ASSERT_EQ(search.status, 0) << search.err;
  const auto r = Run({"report", "f"});
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string md = Slurp(dir_ / "f" / "report.md");
  EXPECT_TRUE(Has(md, "falsification search")) << md;
  EXPECT_TRUE(Has(md, "## Falsification")) << md;
  EXPECT_TRUE(Has(md, "| estimator | kf |")) << md;
  EXPECT_TRUE(Has(md, "| budget | 100 |")) << md;
  EXPECT_TRUE(Has(md, "lines of CSV (in report.html)")) << md;
  EXPECT_FALSE(Has(md, "## Containment")) << md;
  EXPECT_TRUE(Has(Slurp(dir_ / "f" / "report.html"), "\"falsification\":[[\"experiment_id\""));
  // A new search into the folder replaces it, the report included.
  const auto again = Run({"falsify", "--scenario", "scalar", "--estimator", "kf", "--budget", "100",
                          "--results", "f", "--quiet"});
  EXPECT_EQ(again.status, 0) << again.err;
  EXPECT_FALSE(fs::exists(dir_ / "f" / "report.html"));
}

TEST_F(ReportCliTest, BadInputIsOneLineAndWritesNothing) {
  RunSuite("a", 1);
  fs::create_directory(dir_ / "empty");
  ExpectBadInput({"report", "empty"}, "empty: holds no results.sqlite");
  ExpectBadInput({"report", "missing"}, "missing: no such file or folder");
  ExpectBadInput({"report"}, "missing RESULTS");

  WriteFile(dir_ / "text.sqlite", "not a database at all, just some words in a file\n");
  ExpectBadInput({"report", "text.sqlite"},
                 "text.sqlite: results database: file is not a database");

  fs::copy_file(dir_ / "a" / "results.sqlite", dir_ / "future.sqlite");
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open((dir_ / "future.sqlite").c_str(), &db), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(db, "PRAGMA user_version = 7", nullptr, nullptr, nullptr), SQLITE_OK);
  sqlite3_close(db);
  ExpectBadInput({"report", "future.sqlite"}, "future.sqlite: results database: schema version 7");
  // One bad input among good ones still writes nothing.
  ExpectBadInput({"report", "a", "future.sqlite"}, "future.sqlite");

  ExpectBadInput({"report", "a", "--out", "/proc"}, "--out /proc/report.html");
  WriteFile(dir_ / "file", "x");
  ExpectBadInput({"report", "a", "--out", "file"}, "--out file: is not a folder");
  ExpectBadInput({"report", "a", "--chart-js", "nochart.js"}, "nochart.js: cannot read Chart.js");
  ExpectBadInput({"report", "a", "--bogus"}, "--bogus");
}

TEST_F(ReportCliTest, ChartJsFromTheEnvironment) {
  RunSuite("a", 1);
  ::setenv("BB_CHART_JS", (dir_ / "gone.js").c_str(), 1);
  ExpectBadInput({"report", "a"}, "gone.js: cannot read Chart.js");
  ::unsetenv("BB_CHART_JS");
}

TEST_F(ReportCliTest, HelpAndUsage) {
  const auto help = Run({"report", "--help"});
  EXPECT_EQ(help.status, 0);
  EXPECT_TRUE(Has(help.out, "usage: beliefbench report RESULTS..."));
  const auto top = Run({"--help"});
  EXPECT_TRUE(Has(top.out, "  report    write report.html"));
}

}  // namespace
