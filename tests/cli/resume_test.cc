// `beliefbench run --resume`: a run killed (SIGKILL) or stopped (SIGINT) part-way leaves a
// database with the cells it finished; --resume continues it into files that equal an
// uninterrupted run's (timings aside) without redoing a finished entry, and refuses a database
// it cannot continue with one line naming the file.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sqlite3.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "cli/run_figures.h"
#include "cli/small_suite.h"
#include "cli/sqlite_rows.h"
#include "support/cli_harness.h"

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

using bb::testing::CsvFields;
using bb::testing::CsvWithoutTimings;
using bb::testing::ExactRows;
using bb::testing::Lines;
using bb::testing::Query;
using bb::testing::Reals;
using bb::testing::Slurp;
using bb::testing::StoredFigures;
using bb::testing::WithoutTimings;
using bb::testing::WriteFile;

// 16 scenario entries x 2 estimators, long enough (a few seconds) to be stopped after a few
// entries; kf misses on the boundary noise of the first entry, so replays/ has a file.
std::string ResumeSuite() {
  std::string suite = R"(name: resume
seed: 11
trials: 200
steps: 200
record_steps: 2
scenarios:
  - type: scalar
    noise: boundary
)";
  for (int i = 0; i < 15; ++i) {
    suite += "  - {name: cv" + std::to_string(i) +
             ", type: constant-velocity, noise: uniform, missing_probability: 0.1}\n";
  }
  return suite + "estimators:\n  - type: sm-ellipsoid\n  - type: kf\n";
}

// cell_index -> id of the stored cells.
std::map<std::string, std::string> CellIds(const fs::path& db) {
  std::map<std::string, std::string> ids;
  for (const auto& row : Query(db, "SELECT cell_index, id FROM cell")) ids[row[0]] = row[1];
  return ids;
}

using Ended = bb::testing::BackgroundResult;

class ResumeTest : public bb::testing::CliFixture {
 protected:
  ResumeTest() : CliFixture("bb-resume") {}

  void SetUp() override { WriteFile(dir_ / "resume.yaml", ResumeSuite()); }

  // The staging folder of a run into `out` (empty when there is none).
  fs::path Staging(const std::string& out) const {
    for (const auto& e : fs::directory_iterator(dir_)) {
      if (e.path().filename().string().rfind("." + out + ".tmp-", 0) == 0) return e.path();
    }
    return {};
  }

  // Starts a run into `out`, waits until its database holds at least `cells` cells (polled with
  // the SQLite C API, as any reader would), then sends `signal`; returns how it ended.
  Ended StopAfterCells(const std::string& out, int cells, int signal) const {
    const pid_t pid = Start({"run", "resume.yaml", "--out", out, "--threads", "2"}, "stopped");
    const auto start = Clock::now();
    bool enough = false;
    while (!enough && Clock::now() - start < std::chrono::seconds(60)) {
      const fs::path staging = Staging(out);
      if (!staging.empty() && fs::exists(staging / "results.sqlite")) {
        sqlite3* db = nullptr;
        if (sqlite3_open_v2((staging / "results.sqlite").c_str(), &db, SQLITE_OPEN_READONLY,
                            nullptr) == SQLITE_OK) {
          sqlite3_stmt* stmt = nullptr;
          if (sqlite3_prepare_v2(db, "SELECT count(*) FROM cell", -1, &stmt, nullptr) ==
                  SQLITE_OK &&
              sqlite3_step(stmt) == SQLITE_ROW) {
            enough = sqlite3_column_int(stmt, 0) >= cells;
          }
          sqlite3_finalize(stmt);
        }
        sqlite3_close(db);
      }
      if (!enough) std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    ::kill(pid, signal);
    return Wait(pid, "stopped");
  }

  // `out` holds what the uninterrupted run into `reference` holds, timings aside.
  void ExpectSameAsReference(const std::string& out, const std::string& reference) const {
    const fs::path a = dir_ / reference;
    const fs::path b = dir_ / out;
    const nlohmann::json ja = nlohmann::json::parse(Slurp(a / "results.json"));
    const nlohmann::json jb = nlohmann::json::parse(Slurp(b / "results.json"));
    EXPECT_EQ(WithoutTimings(ja), WithoutTimings(jb));
    EXPECT_EQ(jb["cells"].size(), 32u);
    EXPECT_EQ(CsvWithoutTimings(a / "summary.csv"), CsvWithoutTimings(b / "summary.csv"));
    std::vector<std::string> replays;
    for (const auto& e : fs::directory_iterator(a / "replays")) {
      replays.push_back(e.path().filename().string());
      EXPECT_EQ(Slurp(e.path()), Slurp(b / "replays" / e.path().filename())) << e.path();
    }
    EXPECT_FALSE(replays.empty());
    EXPECT_EQ(std::distance(fs::directory_iterator(b / "replays"), fs::directory_iterator()),
              static_cast<std::ptrdiff_t>(replays.size()));
    EXPECT_EQ(StoredFigures(a / "results.sqlite"), StoredFigures(b / "results.sqlite"));
  }

  // The cell indices of the entries (pairs of cells) all of whose cells `db` holds.
  static std::vector<std::string> CompleteEntryCells(const fs::path& db) {
    const std::map<std::string, std::string> ids = CellIds(db);
    std::vector<std::string> cells;
    for (int s = 0; s < 16; ++s) {
      const std::string a = std::to_string(2 * s);
      const std::string b = std::to_string(2 * s + 1);
      if (ids.count(a) && ids.count(b)) cells.insert(cells.end(), {a, b});
    }
    return cells;
  }

  // Resumes the run into `out` whose staging database is `db` and checks it against
  // `reference`: the same files, the finished entries' cells not written again.
  void ResumeAndCompare(const fs::path& db, const std::string& out,
                        const std::string& reference) const {
    const std::vector<std::string> complete = CompleteEntryCells(db);
    const std::map<std::string, std::string> ids_before = CellIds(db);
    ASSERT_FALSE(complete.empty());
    ASSERT_LT(complete.size(), 32u) << "the run was not stopped part-way";
    const Ended r =
        Wait(Start({"run", "resume.yaml", "--out", out, "--threads", "2", "--resume"}, "resumed"),
             "resumed");
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_NE(r.out.find("resuming: " + std::to_string(complete.size()) +
                         " of 32 cells were finished by the interrupted run; " +
                         std::to_string(3200 - complete.size() / 2 * 200) + " of 3200 trials left"),
              std::string::npos)
        << r.out;
    ExpectSameAsReference(out, reference);
    const fs::path stored = dir_ / out / "results.sqlite";
    // The finished entries' cells are the rows the interrupted run wrote (same ids): not redone.
    const std::map<std::string, std::string> ids_after = CellIds(stored);
    for (const std::string& cell : complete) EXPECT_EQ(ids_after.at(cell), ids_before.at(cell));
    EXPECT_EQ(Query(stored, "SELECT status, resumed_count, count(*) FROM experiment"),
              (std::vector<std::vector<std::string>>{{"finished", "1", "1"}}));
    EXPECT_TRUE(Staging(out).empty());
  }
};

// SIGKILL part-way: the database opens and holds every cell finished before the kill, each as the
// complete run has it; --resume then completes the run as if it never stopped.
TEST_F(ResumeTest, AKilledRunKeepsItsCellsAndResumesToTheSameResults) {
  ASSERT_EQ(Run({"run", "resume.yaml", "--out", "ref", "--threads", "2", "--quiet"}).status, 0);
  const Ended killed = StopAfterCells("out", 3, SIGKILL);
  ASSERT_EQ(killed.signal, SIGKILL) << killed.err;
  const fs::path db = Staging("out") / "results.sqlite";
  ASSERT_TRUE(fs::exists(db));
  EXPECT_FALSE(fs::exists(dir_ / "out"));
  EXPECT_EQ(Query(db, "SELECT status FROM experiment"),
            (std::vector<std::vector<std::string>>{{"running"}}));
  // Every stored cell equals the complete run's cell of the same index, with its trials and steps.
  const auto stored = StoredFigures(db);
  const auto complete = StoredFigures(dir_ / "ref" / "results.sqlite");
  ASSERT_GE(stored[0].size(), 3u);
  for (std::size_t table = 0; table < stored.size(); ++table) {
    std::set<std::string> cells;
    for (const auto& row : stored[0]) cells.insert(row[0]);
    std::vector<std::vector<std::string>> expected;
    for (const auto& row : complete[table]) {
      if (cells.count(row[0])) expected.push_back(row);
    }
    EXPECT_EQ(stored[table], expected) << "table " << table;
  }
  ResumeAndCompare(db, "out", "ref");
}

// SIGINT part-way: exit 130, the database kept (status interrupted) with a line saying how to go
// on; --resume completes the run as if it never stopped.
TEST_F(ResumeTest, AnInterruptedRunResumesToTheSameResults) {
  ASSERT_EQ(Run({"run", "resume.yaml", "--out", "ref", "--threads", "2", "--quiet"}).status, 0);
  const Ended stopped = StopAfterCells("out", 3, SIGINT);
  ASSERT_EQ(stopped.status, 130) << stopped.err;
  EXPECT_NE(stopped.err.find("interrupted by SIGINT; the finished cells are kept in "),
            std::string::npos)
      << stopped.err;
  EXPECT_NE(stopped.err.find("continue with beliefbench run resume.yaml --out out --resume"),
            std::string::npos)
      << stopped.err;
  const fs::path staging = Staging("out");
  ASSERT_FALSE(staging.empty());
  // Only the database, closed (no -wal or -shm), marked interrupted.
  EXPECT_EQ(std::distance(fs::directory_iterator(staging), fs::directory_iterator()), 1);
  const fs::path db = staging / "results.sqlite";
  EXPECT_EQ(Query(db, "SELECT status, resumed_count FROM experiment"),
            (std::vector<std::vector<std::string>>{{"interrupted", "0"}}));
  const std::vector<double> first_part = Reals(db, "SELECT wall_seconds FROM experiment");
  ASSERT_EQ(first_part.size(), 1u);
  EXPECT_GT(first_part[0], 0.0);
  ResumeAndCompare(db, "out", "ref");
  // The experiment's wall time covers both parts.
  const std::vector<double> total =
      Reals(dir_ / "out" / "results.sqlite", "SELECT wall_seconds FROM experiment");
  ASSERT_EQ(total.size(), 1u);
  EXPECT_GT(total[0], first_part[0]);
}

// A leftover database that holds every cell: --resume runs nothing and writes the same files.
TEST_F(ResumeTest, ResumingACompleteDatabaseRunsNothing) {
  WriteFile(dir_ / "small.yaml", bb::testing::SmallSuite(3));
  ASSERT_EQ(Run({"run", "small.yaml", "--out", "ref", "--quiet"}).status, 0);
  fs::create_directory(dir_ / ".out.tmp-abc123");
  fs::copy_file(dir_ / "ref" / "results.sqlite", dir_ / ".out.tmp-abc123" / "results.sqlite");
  const bb::testing::CliResult r = Run({"run", "small.yaml", "--out", "out", "--resume"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("resuming: 4 of 4 cells were finished by the interrupted run; 0 of 6 "
                       "trials left"),
            std::string::npos)
      << r.out;
  EXPECT_EQ(WithoutTimings(nlohmann::json::parse(Slurp(dir_ / "ref" / "results.json"))),
            WithoutTimings(nlohmann::json::parse(Slurp(dir_ / "out" / "results.json"))));
  EXPECT_EQ(Slurp(dir_ / "ref" / "summary.csv"), Slurp(dir_ / "out" / "summary.csv"));
  EXPECT_FALSE(fs::exists(dir_ / ".out.tmp-abc123"));
}

// Closed loop, from a database whose first task entry lost a cell (as a kill between two cells of
// an entry leaves it): that entry runs again, its other stored cells are replaced, the second
// entry's cells are kept, and the files equal the complete run's, timings aside.
TEST_F(ResumeTest, AClosedLoopRunResumesFromAPartialEntry) {
  WriteFile(dir_ / "loop.yaml", R"(name: loop
seed: 7
trials: 3
record_steps: 1
tasks:
  - {name: nav, type: safe-nav, params: {horizon: 40}, noise: boundary}
  - {name: hike, type: mountain-hike, params: {horizon: 12, distractors: 4}, noise: uniform}
estimators:
  - type: kf
  - type: none
policies:
  - type: greedy
  - {type: greedy, shield: {grid: 9}, estimators: [kf]}
)");
  ASSERT_EQ(Run({"run", "loop.yaml", "--out", "ref", "--quiet"}).status, 0);
  fs::create_directory(dir_ / ".out.tmp-abc123");
  const fs::path db = dir_ / ".out.tmp-abc123" / "results.sqlite";
  fs::copy_file(dir_ / "ref" / "results.sqlite", db);
  sqlite3* handle = nullptr;
  ASSERT_EQ(sqlite3_open(db.c_str(), &handle), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(handle, R"sql(
DELETE FROM step WHERE cell_id IN (SELECT id FROM cell WHERE cell_index = 1);
DELETE FROM trial WHERE cell_id IN (SELECT id FROM cell WHERE cell_index = 1);
DELETE FROM cell_summary WHERE cell_id IN (SELECT id FROM cell WHERE cell_index = 1);
DELETE FROM closed_loop_summary WHERE cell_id IN (SELECT id FROM cell WHERE cell_index = 1);
DELETE FROM cell WHERE cell_index = 1;
UPDATE experiment SET status = 'interrupted';)sql",
                         nullptr, nullptr, nullptr),
            SQLITE_OK);
  sqlite3_close(handle);
  const std::map<std::string, std::string> before = CellIds(db);
  const bb::testing::CliResult r = Run({"run", "loop.yaml", "--out", "out", "--resume"});
  ASSERT_EQ(r.status, 0) << r.err;
  // Cells 0-2 are nav's (kf x 2 policies, none x 1), 3-5 hike's.
  EXPECT_NE(r.out.find("resuming: 3 of 6 cells were finished by the interrupted run; 3 of 6 "
                       "episodes left"),
            std::string::npos)
      << r.out;
  const fs::path stored = dir_ / "out" / "results.sqlite";
  const std::map<std::string, std::string> after = CellIds(stored);
  for (const std::string cell : {"3", "4", "5"}) EXPECT_EQ(after.at(cell), before.at(cell));
  EXPECT_NE(after.at("0"), before.at("0"));  // run again
  EXPECT_EQ(WithoutTimings(nlohmann::json::parse(Slurp(dir_ / "ref" / "results.json"))),
            WithoutTimings(nlohmann::json::parse(Slurp(dir_ / "out" / "results.json"))));
  EXPECT_EQ(CsvWithoutTimings(dir_ / "ref" / "summary.csv"),
            CsvWithoutTimings(dir_ / "out" / "summary.csv"));
  const std::string rows =
      "SELECT c.cell_index, t.trial, t.steps, t.misses, t.return, t.cost, t.violation_steps, "
      "(SELECT count(*) FROM step s WHERE s.cell_id = c.id) FROM trial t JOIN cell c ON c.id = "
      "t.cell_id ORDER BY c.cell_index, t.trial";
  EXPECT_EQ(ExactRows(dir_ / "ref" / "results.sqlite", rows), ExactRows(stored, rows));
  EXPECT_EQ(ExactRows(stored, rows).size(), 18u);
}

// Bad input: one line naming the file, exit 2, nothing changed (the leftover included).
TEST_F(ResumeTest, RefusesWithoutALeftoverDatabase) {
  ExpectBadInput({"run", "resume.yaml", "--out", "out", "--resume"},
                 "--resume: no interrupted run of suite 'resume' in out");
  // Nor does it create the folders above a DIR that cannot hold a leftover.
  ExpectBadInput({"run", "resume.yaml", "--out", "a/b/out", "--resume"},
                 "--resume: no interrupted run of suite 'resume' in a/b/out");
}

TEST_F(ResumeTest, RefusesADatabaseOfAnotherSuiteText) {
  WriteFile(dir_ / "small.yaml", bb::testing::SmallSuite(3));
  ASSERT_EQ(Run({"run", "small.yaml", "--out", "ref", "--quiet"}).status, 0);
  fs::create_directory(dir_ / ".out.tmp-abc123");
  const fs::path db = dir_ / ".out.tmp-abc123" / "results.sqlite";
  fs::copy_file(dir_ / "ref" / "results.sqlite", db);
  WriteFile(dir_ / "small.yaml", bb::testing::SmallSuite(4));
  const std::string before = Slurp(db);
  ExpectBadInput({"run", "small.yaml", "--out", "out", "--resume"},
                 ".out.tmp-abc123/results.sqlite: --resume: the suite file small.yaml has changed");
  EXPECT_EQ(Slurp(db), before);
}

// The same commit built for another instruction set may differ in the last bits: its cells must
// not be mixed with this build's.
TEST_F(ResumeTest, RefusesADatabaseOfAnotherInstructionSet) {
  WriteFile(dir_ / "small.yaml", bb::testing::SmallSuite(3));
  ASSERT_EQ(Run({"run", "small.yaml", "--out", "ref", "--quiet"}).status, 0);
  fs::create_directory(dir_ / ".out.tmp-abc123");
  const fs::path db = dir_ / ".out.tmp-abc123" / "results.sqlite";
  fs::copy_file(dir_ / "ref" / "results.sqlite", db);
  sqlite3* handle = nullptr;
  ASSERT_EQ(sqlite3_open(db.c_str(), &handle), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(handle,
                         "UPDATE experiment SET instruction_set = 'elsewhere (x86-64-v1: mmx)', "
                         "status = 'interrupted'",
                         nullptr, nullptr, nullptr),
            SQLITE_OK);
  sqlite3_close(handle);
  const std::string before = Slurp(db);
  ExpectBadInput(
      {"run", "small.yaml", "--out", "out", "--resume"},
      std::string(".out.tmp-abc123/results.sqlite: --resume: the interrupted run was "
                  "built for instruction set elsewhere (x86-64-v1: mmx), this build is ") +
          BB_INSTRUCTION_SET + "; run without --resume");
  EXPECT_EQ(Slurp(db), before);
  EXPECT_FALSE(fs::exists(dir_ / "out"));

  // The build's own instruction set is accepted: the same leftover resumes once it says so.
  ASSERT_EQ(sqlite3_open(db.c_str(), &handle), SQLITE_OK);
  const std::string own =
      std::string("UPDATE experiment SET instruction_set = '") + BB_INSTRUCTION_SET + "'";
  ASSERT_EQ(sqlite3_exec(handle, own.c_str(), nullptr, nullptr, nullptr), SQLITE_OK);
  sqlite3_close(handle);
  const bb::testing::CliResult r = Run({"run", "small.yaml", "--out", "out", "--resume"});
  EXPECT_EQ(r.status, 0) << r.err;
}

TEST_F(ResumeTest, RefusesACorruptDatabase) {
  fs::create_directory(dir_ / ".out.tmp-abc123");
  const fs::path db = dir_ / ".out.tmp-abc123" / "results.sqlite";
  std::string garbage;
  for (int i = 0; i < 400; ++i) garbage += "not a database, just bytes ";
  WriteFile(db, garbage);
  ExpectBadInput({"run", "resume.yaml", "--out", "out", "--resume"},
                 ".out.tmp-abc123/results.sqlite: results database: file is not a database");
  EXPECT_EQ(Slurp(db), garbage);
}

// A run killed before its database had a schema leaves an empty file.
TEST_F(ResumeTest, RefusesAnEmptyDatabase) {
  fs::create_directory(dir_ / ".out.tmp-abc123");
  const fs::path db = dir_ / ".out.tmp-abc123" / "results.sqlite";
  WriteFile(db, "");
  ExpectBadInput({"run", "resume.yaml", "--out", "out", "--resume"},
                 ".out.tmp-abc123/results.sqlite: results database: holds no results");
  EXPECT_TRUE(fs::exists(db));
}

TEST_F(ResumeTest, RefusesADatabaseOfSchemaVersionOne) {
  fs::create_directory(dir_ / ".out.tmp-abc123");
  const fs::path db = dir_ / ".out.tmp-abc123" / "results.sqlite";
  sqlite3* handle = nullptr;
  ASSERT_EQ(sqlite3_open(db.c_str(), &handle), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(handle, "CREATE TABLE experiment (id INTEGER); PRAGMA user_version = 1;",
                         nullptr, nullptr, nullptr),
            SQLITE_OK);
  sqlite3_close(handle);
  const std::string before = Slurp(db);
  ExpectBadInput({"run", "resume.yaml", "--out", "out", "--resume"},
                 ".out.tmp-abc123/results.sqlite: results database: schema version 1");
  EXPECT_EQ(Slurp(db), before);
}

}  // namespace
