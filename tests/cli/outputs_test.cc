// The outputs of the beliefbench executable under faults: interrupts (SIGINT, SIGTERM) at random
// moments, two runs into one folder, folders and files that cannot or must not be written, inputs
// that --out must not replace, symbolic links, "-", runs that cannot fit in memory, and the replay
// commands printed for a failed cell and by falsify (quoted for the shell).
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sqlite3.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "cli/small_suite.h"
#include "support/cli_harness.h"

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

using bb::testing::CsvFields;
using bb::testing::Lines;
using bb::testing::Slurp;
using bb::testing::WriteFile;

// Kills a started process that a failed assertion left running.
struct KillOnExit {
  pid_t pid;
  ~KillOnExit() {
    if (::kill(pid, 0) == 0 && ::waitpid(pid, nullptr, WNOHANG) == 0) {
      ::kill(pid, SIGKILL);
      ::waitpid(pid, nullptr, 0);
    }
  }
};

using Result = bb::testing::BackgroundResult;

using bb::testing::SmallSuite;

// Long enough (seconds) that a signal or a second run always comes while it works.
constexpr const char* kLongSuite = R"(name: long
seed: 1
trials: 100000
steps: 200
scenarios:
  - type: constant-velocity
    noise: uniform
estimators:
  - type: sm-ellipsoid
  - type: kf
)";

// A simulate run long enough that a signal always comes while it works.
const std::vector<std::string> kLongSimulate = {
    "simulate", "--task", "safe-nav", "--estimator", "sm-ellipsoid",
    "--policy", "greedy", "--shield", "--episodes",  "1000000",
    "--seed",   "1",      "--out",    "traj.csv"};

class OutputsTest : public bb::testing::CliFixture {
 protected:
  OutputsTest() : CliFixture("bb-outputs") {}
  void SetUp() override {
    WriteFile(dir_ / "small3.yaml", SmallSuite(3));
    WriteFile(dir_ / "small4.yaml", SmallSuite(4));
    WriteFile(dir_ / "long.yaml", kLongSuite);
  }

  Result Run(const std::vector<std::string>& args) const { return Wait(Start(args, "run"), "run"); }

  // Waits (up to 20 s) until dir_ holds an entry whose name starts with `prefix`: a command's
  // staging folder or temporary file, which it creates after its signal handlers are installed,
  // so a signal sent afterwards meets the command at work even on a slow (sanitized, loaded)
  // machine.
  bool WaitForEntry(const std::string& prefix) const {
    const auto start = Clock::now();
    while (Clock::now() - start < std::chrono::seconds(20)) {
      for (const auto& e : fs::directory_iterator(dir_)) {
        if (e.path().filename().string().rfind(prefix, 0) == 0) return true;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return false;
  }

  // Waits (up to 60 s) until the started process `pid` has installed its SIGINT handler and used
  // `cpu_seconds` of processor time: a command that writes nothing before it ends (train) shows
  // no entry to wait for, and CPU time, unlike a sleep, measures work done on a loaded or
  // sanitized machine. False when the process ended first.
  static bool WaitForWork(pid_t pid, double cpu_seconds) {
    const std::string proc = "/proc/" + std::to_string(pid);
    const double ticks_per_second = static_cast<double>(::sysconf(_SC_CLK_TCK));
    const auto start = Clock::now();
    while (Clock::now() - start < std::chrono::seconds(60)) {
      // SigCgt: the caught signals, a hexadecimal mask with bit (signal - 1).
      bool handler = false;
      for (const std::string& line : Lines(Slurp(proc + "/status"))) {
        if (line.rfind("SigCgt:", 0) == 0) {
          handler = (std::stoull(line.substr(7), nullptr, 16) >> (SIGINT - 1) & 1) != 0;
        }
      }
      // /proc/<pid>/stat: "pid (comm) state ... utime stime ...", fields 14 and 15 in clock
      // ticks; the command name may hold spaces, so count from the closing parenthesis.
      const std::string stat = Slurp(proc + "/stat");
      const std::size_t close = stat.rfind(')');
      if (close == std::string::npos) return false;  // gone
      std::istringstream fields(stat.substr(close + 2));
      std::string state;
      fields >> state;
      if (state == "Z" || state == "X") return false;  // ended, not yet reaped
      std::string skip;
      for (int f = 4; f < 14; ++f) fields >> skip;
      long long utime = 0, stime = 0;
      fields >> utime >> stime;
      if (handler && static_cast<double>(utime + stime) / ticks_per_second >= cpu_seconds) {
        return true;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return false;
  }

  // Temporary folders or files, and lock files, left beside or inside the results.
  std::vector<std::string> Leftovers() const {
    std::vector<std::string> out;
    for (const std::string& e : Entries()) {
      const std::string name = fs::path(e).filename().string();
      if (name.find(".tmp-") != std::string::npos || name.find(".old-") != std::string::npos ||
          name.find(".lock") != std::string::npos) {
        out.push_back(e);
      }
    }
    return out;
  }

  // The leftovers apart from what an interrupted `run` keeps for --resume: at most one staging
  // folder holding results.sqlite alone (its entry and the database's are left out).
  std::vector<std::string> LeftoversBesidesAResumableRun() const {
    std::vector<std::string> out;
    int kept = 0;
    for (const std::string& e : Leftovers()) {
      const fs::path path = dir_ / e;
      const bool resumable =
          fs::is_directory(path) && fs::exists(path / "results.sqlite") &&
          std::distance(fs::directory_iterator(path), fs::directory_iterator()) == 1;
      if (resumable && ++kept == 1) continue;
      out.push_back(e);
    }
    return out;
  }

  // Checks that `folder` holds a complete set from one run, or does not exist; returns the
  // trials of that run (0 for none).
  int CheckOneRun(const fs::path& folder) const {
    if (!fs::exists(folder)) return 0;
    const nlohmann::json doc = nlohmann::json::parse(Slurp(folder / "results.json"));
    const auto csv = Lines(Slurp(folder / "summary.csv"));
    EXPECT_EQ(csv.size(), 5u);
    if (csv.size() != 5u) return -1;
    const auto header = CsvFields(csv[0]);
    const auto column = std::find(header.begin(), header.end(), "trials") - header.begin();
    const int trials = doc["cells"][0]["trials"].get<int>();
    for (std::size_t i = 1; i < csv.size(); ++i) {
      EXPECT_EQ(CsvFields(csv[i]).at(static_cast<std::size_t>(column)), std::to_string(trials))
          << "results.json and summary.csv come from different runs";
    }
    return trials;
  }

  // The bad-input contract, and refused before the work: every command here would run for
  // minutes.
  void ExpectBadInput(const std::vector<std::string>& args, const std::string& names) const {
    const auto start = Clock::now();
    CliFixture::ExpectBadInput(args, names);
    EXPECT_LT(std::chrono::duration<double>(Clock::now() - start).count(), 20) << args.at(0);
  }
};

// SIGINT at a random moment of a small run, many times: the run either completes or leaves the
// folder as it was; never a temporary file, never a results.json of one run beside a summary.csv
// of another. Before the result folder, 47 of 195 such runs left temporaries and 41 mixed pairs.
TEST_F(OutputsTest, InterruptAtRandomMomentsNeverLeavesAMix) {
  // Delays from 0 (before main() installs its handlers) to a whole run, measured here so that
  // the spread holds on a loaded machine too. The start-up (exec, the dynamic loader, static
  // initialisers: up to most of a small run under the sanitizers) is measured on its own, with
  // --version, and one try in four lands inside it; the others land between it and the end of
  // the run, where the handlers are installed and the run either completes or is interrupted.
  const auto Elapsed = [](Clock::time_point since) {
    return std::chrono::duration_cast<std::chrono::microseconds>(Clock::now() - since).count();
  };
  std::int64_t startup_us = 0;
  for (int i = 0; i < 3; ++i) {
    const auto reference = Clock::now();
    ASSERT_EQ(Run({"--version"}).status, 0);
    startup_us = std::max(startup_us, Elapsed(reference));
  }
  const auto reference = Clock::now();
  ASSERT_EQ(Run({"run", "small3.yaml", "--out", "ref", "--threads", "2"}).status, 0);
  const std::int64_t run_us = std::max(Elapsed(reference), startup_us + 1);
  fs::remove_all(dir_ / "ref");
  std::mt19937 rng(20240501);
  std::uniform_int_distribution<std::int64_t> early_us(0, startup_us);
  std::uniform_int_distribution<std::int64_t> late_us(startup_us, run_us);
  int completed = 0;
  int interrupted = 0;
  const auto start = Clock::now();
  for (int i = 0; i < 60 && Clock::now() - start < std::chrono::seconds(60); ++i) {
    const std::string suite = i % 2 == 0 ? "small3.yaml" : "small4.yaml";
    const pid_t pid = Start({"run", suite, "--out", "res", "--threads", "2"}, "sig");
    std::this_thread::sleep_for(
        std::chrono::microseconds(i % 4 == 0 ? early_us(rng) : late_us(rng)));
    ::kill(pid, SIGINT);
    const Result r = Wait(pid, "sig");
    if (r.status == 0) {
      ++completed;
    } else if (r.signal == SIGINT) {
      // Before main() installed its handler (while exec loads the program): ended by default.
    } else {
      ASSERT_EQ(r.status, 130) << r.err;
      ++interrupted;
    }
    // An interrupted run keeps its database for --resume (the next run deletes it), nothing else.
    EXPECT_EQ(LeftoversBesidesAResumableRun(), std::vector<std::string>{}) << "after try " << i;
    const int trials = CheckOneRun(dir_ / "res");
    if (r.status == 0) {
      EXPECT_EQ(trials, i % 2 == 0 ? 3 : 4);
    }
  }
  EXPECT_GT(completed + interrupted, 10);
  RecordProperty("startup_us", static_cast<int>(startup_us));
  RecordProperty("completed", completed);
  RecordProperty("interrupted", interrupted);
}

TEST_F(OutputsTest, SigintAndSigtermStopALongRunCleanly) {
  ASSERT_EQ(Run({"run", "small3.yaml", "--out", "res", "--quiet"}).status, 0);
  const std::string before = Slurp(dir_ / "res" / "results.json");
  for (const int signal : {SIGINT, SIGTERM}) {
    const pid_t pid = Start({"run", "long.yaml", "--out", "res", "--threads", "2"}, "long");
    const KillOnExit guard{pid};
    // Not the staging folder's appearance: the first signal's run leaves its folder (for
    // --resume), which the second would find before it has even installed its handlers.
    ASSERT_TRUE(WaitForWork(pid, 0.3)) << Slurp(io_ / "long.err");
    const auto sent = Clock::now();
    ::kill(pid, signal);
    const Result r = Wait(pid, "long");
    const double seconds = std::chrono::duration<double>(Clock::now() - sent).count();
    EXPECT_EQ(r.status, 128 + signal) << r.err;
    EXPECT_LT(seconds, 5) << "the workers did not stop";
    EXPECT_NE(r.err.find(signal == SIGINT ? "interrupted by SIGINT; the finished cells are kept"
                                          : "interrupted by SIGTERM; the finished cells are kept"),
              std::string::npos)
        << r.err;
    EXPECT_NE(r.err.find("continue with beliefbench run long.yaml --out res --resume"),
              std::string::npos)
        << r.err;
    EXPECT_EQ(Slurp(dir_ / "res" / "results.json"), before);  // the earlier run's, untouched
    EXPECT_EQ(LeftoversBesidesAResumableRun(), std::vector<std::string>{});
  }
}

// simulate under SIGINT and SIGTERM: the workers stop, the temporary goes, an earlier file stays.
TEST_F(OutputsTest, SimulateStopsCleanlyOnSignals) {
  WriteFile(dir_ / "traj.csv", "precious\n");
  for (const int signal : {SIGINT, SIGTERM}) {
    const pid_t pid = Start(kLongSimulate, "sim");
    const KillOnExit guard{pid};
    ASSERT_TRUE(WaitForEntry(".traj.csv.tmp-"));
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    const auto sent = Clock::now();
    ::kill(pid, signal);
    const Result r = Wait(pid, "sim");
    const double seconds = std::chrono::duration<double>(Clock::now() - sent).count();
    EXPECT_EQ(r.status, 128 + signal) << r.err;
    EXPECT_LT(seconds, 5) << "the workers did not stop";
    EXPECT_NE(r.err.find(std::string("beliefbench: interrupted by ") +
                         (signal == SIGINT ? "SIGINT" : "SIGTERM") + " with "),
              std::string::npos)
        << r.err;
    EXPECT_NE(r.err.find(" of 1000000 episodes done; nothing written\n"), std::string::npos)
        << r.err;
    EXPECT_EQ(Lines(r.err).size(), 1u) << r.err;
    EXPECT_EQ(r.out, "");
    EXPECT_EQ(Slurp(dir_ / "traj.csv"), "precious\n");
    EXPECT_EQ(Leftovers(), std::vector<std::string>{});
  }
}

// SIGINT during a long training: it stops after the update under way and writes the policy so
// far, marked partial, with its curve (the command polls between updates); exit 130.
TEST_F(OutputsTest, InterruptedTrainWritesThePartialPolicy) {
  const pid_t pid = Start(
      {"train", "--task", "mountain-hike", "--estimator", "sm-ellipsoid", "--seed", "1", "--steps",
       "2000000", "--ppo-param", "num_steps=256", "--ppo-param", "num_minibatches=4", "--ppo-param",
       "update_epochs=1", "--ppo-param", "hidden_units=8", "--out", "policy.json"},
      "train");
  const KillOnExit guard{pid};
  // A fraction of a second of work: many updates of this size, and far from the whole run
  // (seconds in Release, more under the sanitizers).
  ASSERT_TRUE(WaitForWork(pid, 0.3)) << Slurp(io_ / "train.err");
  const auto sent = Clock::now();
  ::kill(pid, SIGINT);
  const Result r = Wait(pid, "train");
  EXPECT_LT(std::chrono::duration<double>(Clock::now() - sent).count(), 5);
  EXPECT_EQ(r.status, 130) << r.err;
  EXPECT_EQ(Lines(r.err).size(), 1u) << r.err;
  EXPECT_EQ(r.err.rfind("beliefbench: interrupted by SIGINT after ", 0), 0u) << r.err;
  EXPECT_NE(r.err.find(" of 1999872 steps; wrote the policy so far (partial)\n"),
            std::string::npos)
      << r.err;  // 2e6 rounded down to whole rollouts of 256
  EXPECT_NE(r.out.find("wrote policy.json (partial) and policy.curve.csv"), std::string::npos)
      << r.out;

  const nlohmann::json policy = nlohmann::json::parse(Slurp(dir_ / "policy.json"));
  EXPECT_EQ(policy["partial"], true);
  const auto updates = policy["training"]["updates"].get<std::int64_t>();
  EXPECT_GE(updates, 1);
  EXPECT_LT(updates, 1999872 / 256);
  EXPECT_EQ(policy["training"]["steps"].get<std::int64_t>(), 256 * updates);
  const std::vector<std::string> curve = Lines(Slurp(dir_ / "policy.curve.csv"));
  ASSERT_EQ(curve.size(), static_cast<std::size_t>(updates) + 1);  // the header, one row each
  for (std::size_t row = 1; row < curve.size(); ++row) {
    EXPECT_EQ(CsvFields(curve[row]).at(0), std::to_string(256 * row));
  }
  EXPECT_EQ(Leftovers(), std::vector<std::string>{});
  // The partial policy is a policy: eval runs it.
  const Result eval = Run({"eval", "--policy", "policy.json", "--episodes", "2", "--seed", "1"});
  EXPECT_EQ(eval.status, 0) << eval.err;
}

// Two runs into one folder at once: the second is refused at once, the first completes.
// The first column of the first row of `sql` on the database at `path` as text ("" when the
// database or the row is not there yet), through a read-only connection.
std::string QueryOne(const fs::path& path, const std::string& sql) {
  sqlite3* db = nullptr;
  std::string value;
  if (sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr) == SQLITE_OK) {
    sqlite3_busy_timeout(db, 1000);
    sqlite3_stmt* stmt = nullptr;
    if (sqlite3_prepare_v2(db, sql.c_str(), -1, &stmt, nullptr) == SQLITE_OK &&
        sqlite3_step(stmt) == SQLITE_ROW && sqlite3_column_text(stmt, 0) != nullptr) {
      value = reinterpret_cast<const char*>(sqlite3_column_text(stmt, 0));
    }
    sqlite3_finalize(stmt);
  }
  sqlite3_close(db);
  return value;
}

// SIGKILL in the middle of a run: the staging folder's results.sqlite holds every cell finished
// before the kill, whole (settings and summary), with the experiment still "running"; the result
// folder itself is not created.
TEST_F(OutputsTest, AKilledRunLeavesItsFinishedCellsReadable) {
  // 400 scenario entries of about 0.1 s each: the kill always comes long before the end.
  std::string suite = "name: many\nseed: 1\ntrials: 300\nsteps: 200\nscenarios:\n";
  for (int i = 0; i < 400; ++i) {
    suite += "  - {name: cv" + std::to_string(i) + ", type: constant-velocity, noise: uniform}\n";
  }
  suite += "estimators:\n  - type: sm-ellipsoid\n  - type: kf\n";
  WriteFile(dir_ / "many.yaml", suite);
  const pid_t pid = Start({"run", "many.yaml", "--out", "out", "--quiet"}, "killed");
  KillOnExit guard{pid};
  ASSERT_TRUE(WaitForEntry(".out.tmp-"));
  fs::path db;
  for (const auto& e : fs::directory_iterator(dir_)) {
    if (e.path().filename().string().rfind(".out.tmp-", 0) == 0) db = e.path() / "results.sqlite";
  }
  const auto stored_cells = [&] {
    const std::string count = QueryOne(db, "SELECT count(*) FROM cell");
    return count.empty() ? 0 : std::stoi(count);
  };
  const auto start = Clock::now();
  while (stored_cells() < 4 && Clock::now() - start < std::chrono::seconds(60)) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ASSERT_EQ(::kill(pid, SIGKILL), 0);
  const Result r = Wait(pid, "killed");
  ASSERT_EQ(r.signal, SIGKILL) << r.err;

  EXPECT_FALSE(fs::exists(dir_ / "out"));
  const int cells = stored_cells();
  EXPECT_GE(cells, 4);
  EXPECT_LT(cells, 800);
  EXPECT_EQ(QueryOne(db,
                     "SELECT count(*) FROM cell c JOIN cell_summary s ON s.cell_id = c.id "
                     "WHERE s.trials = 300 AND s.total_steps = 60000"),
            std::to_string(cells));
  EXPECT_EQ(QueryOne(db, "SELECT status FROM experiment"), "running");
  EXPECT_EQ(QueryOne(db, "SELECT max(cell_index) + 1 FROM cell"), std::to_string(cells));
  // The next run into the folder deletes the leftovers, as for any interrupted run.
  ASSERT_EQ(Run({"run", "small3.yaml", "--out", "out", "--quiet"}).status, 0);
  EXPECT_TRUE(Leftovers().empty());
}

TEST_F(OutputsTest, ASecondRunIntoAFolderInUseIsRefused) {
  const pid_t first = Start({"run", "long.yaml", "--out", "res", "--threads", "1"}, "first");
  const KillOnExit guard{first};
  // Wait until the first run holds the folder (its staging folder exists).
  ASSERT_TRUE(WaitForEntry(".res.tmp-"));
  const Result second = Run({"run", "small3.yaml", "--out", "res"});
  EXPECT_EQ(second.status, 2) << second.err;
  EXPECT_NE(second.err.find("--out res: is in use by another beliefbench run"), std::string::npos)
      << second.err;
  EXPECT_EQ(Lines(second.err).size(), 1u) << second.err;
  // The first one is stopped here to keep the test short; it was unaffected until then.
  ::kill(first, SIGINT);
  EXPECT_EQ(Wait(first, "first").status, 130);
  EXPECT_FALSE(fs::exists(dir_ / "res"));
  EXPECT_EQ(LeftoversBesidesAResumableRun(), std::vector<std::string>{});
}

// Small runs started together, many times: each ends with a complete set of one of them, and a
// refused run exits 2 with the lock message. Before the lock, 14 of 200 tries mixed the pair.
TEST_F(OutputsTest, ConcurrentSmallRunsNeverMix) {
  for (int i = 0; i < 20; ++i) {
    const pid_t a = Start({"run", "small3.yaml", "--out", "res"}, "a");
    const pid_t b = Start({"run", "small4.yaml", "--out", "res"}, "b");
    const Result ra = Wait(a, "a");
    const Result rb = Wait(b, "b");
    for (const Result* r : {&ra, &rb}) {
      EXPECT_TRUE(r->status == 0 || r->status == 2) << r->err;
      if (r->status == 2) {
        EXPECT_NE(r->err.find("is in use by another"), std::string::npos);
      }
    }
    EXPECT_TRUE(ra.status == 0 || rb.status == 0);
    const int trials = CheckOneRun(dir_ / "res");
    EXPECT_TRUE(trials == 3 || trials == 4);
    EXPECT_EQ(Leftovers(), std::vector<std::string>{});
  }
}

// A result folder holding something a run did not write is refused before the work, with nothing
// replaced (before: results.json was replaced, then the second rename failed).
TEST_F(OutputsTest, AFolderWhereAResultFileShouldBeReplacesNothing) {
  fs::create_directories(dir_ / "D" / "summary.csv" / "x");
  WriteFile(dir_ / "D" / "results.json", "precious");
  ExpectBadInput({"run", "long.yaml", "--out", "D"},
                 "--out D: holds 'summary.csv', which is not a result file of a run");
  EXPECT_EQ(Slurp(dir_ / "D" / "results.json"), "precious");
}

// Output paths are checked before any work (each of these would otherwise compute for minutes).
TEST_F(OutputsTest, UnwritableOutputsFailAtOnce) {
  ExpectBadInput({"run", "long.yaml", "--out", "/proc/x"}, "--out /proc/x");
  ExpectBadInput({"falsify", "--scenario", "constant-velocity", "--estimator", "sm-ellipsoid",
                  "--budget", "10000000", "--out", "/proc/ce.csv"},
                 "--out /proc/ce.csv: cannot create a file there");
  ExpectBadInput({"fit-gain", "--scenario", "constant-velocity", "--trials", "100000", "--steps",
                  "100000", "--out", "/proc/g.yaml"},
                 "--out /proc/g.yaml: cannot create a file there");
  fs::copy_file(fs::path(BB_SOURCE_DIR) / "examples" / "constant_velocity" / "model.yaml",
                dir_ / "model.yaml");
  fs::copy_file(fs::path(BB_SOURCE_DIR) / "examples" / "constant_velocity" / "data.csv",
                dir_ / "data.csv");
  ExpectBadInput({"estimate", "--model", "model.yaml", "--data", "data.csv", "--estimator", "kf",
                  "--out", "/proc/e.csv"},
                 "--out /proc/e.csv: cannot create a file there");
  std::vector<std::string> simulate = kLongSimulate;
  simulate.back() = "/proc/traj.csv";
  ExpectBadInput(simulate, "--out /proc/traj.csv: cannot create a file there");
}

// --out never replaces a file the command reads, wherever it was named.
TEST_F(OutputsTest, OutNeverOverwritesAnInput) {
  fs::copy_file(fs::path(BB_SOURCE_DIR) / "examples" / "constant_velocity" / "model.yaml",
                dir_ / "model.yaml");
  fs::copy_file(fs::path(BB_SOURCE_DIR) / "examples" / "constant_velocity" / "data.csv",
                dir_ / "data.csv");
  WriteFile(dir_ / "G.yaml", "gain: [[0.5], [0.1]]\neta: optimal\n");
  const std::vector<std::string> sbm = {"--estimator", "sbm",     "--param",
                                        "gain=fixed",  "--param", "gain_file=G.yaml"};
  std::vector<std::string> estimate = {"estimate", "--model", "model.yaml", "--data", "data.csv"};
  estimate.insert(estimate.end(), sbm.begin(), sbm.end());
  estimate.insert(estimate.end(), {"--out", "G.yaml"});
  ExpectBadInput(estimate, "--out G.yaml: is also an input file (G.yaml)");
  std::vector<std::string> falsify = {"falsify", "--scenario", "scalar"};
  falsify.insert(falsify.end(), sbm.begin(), sbm.end());
  falsify.insert(falsify.end(), {"--out", "./G.yaml"});
  ExpectBadInput(falsify, "--out ./G.yaml: is also an input file (G.yaml)");
  std::vector<std::string> simulate = {"simulate", "--task", "mountain-hike",
                                       "--policy", "greedy", "--episodes",
                                       "1",        "--seed", "1"};
  simulate.insert(simulate.end(), sbm.begin(), sbm.end());
  simulate.insert(simulate.end(), {"--out", "G.yaml"});
  ExpectBadInput(simulate, "--out G.yaml: is also an input file (G.yaml)");
  // A symbolic link to the model is the model.
  fs::create_symlink("model.yaml", dir_ / "link.yaml");
  ExpectBadInput({"estimate", "--model", "model.yaml", "--data", "data.csv", "--estimator", "kf",
                  "--out", "link.yaml"},
                 "is also an input file (model.yaml)");
  // The suite file inside --out, named like a result file.
  fs::create_directories(dir_ / "res");
  WriteFile(dir_ / "res" / "results.json", SmallSuite(3));
  ExpectBadInput({"run", "res/results.json", "--out", "res"},
                 "--out res: holds the input res/results.json");
  EXPECT_EQ(Slurp(dir_ / "res" / "results.json"), SmallSuite(3));
}

TEST_F(OutputsTest, DashIsNotAnOutput) {
  fs::copy_file(fs::path(BB_SOURCE_DIR) / "examples" / "constant_velocity" / "model.yaml",
                dir_ / "model.yaml");
  fs::copy_file(fs::path(BB_SOURCE_DIR) / "examples" / "constant_velocity" / "data.csv",
                dir_ / "data.csv");
  ExpectBadInput({"run", "small3.yaml", "--out", "-"}, "--out -: is not a folder name");
  ExpectBadInput({"estimate", "--model", "model.yaml", "--data", "data.csv", "--estimator", "kf",
                  "--out", "-"},
                 "--out -: standard output is not supported here");
  ExpectBadInput({"falsify", "--scenario", "scalar", "--estimator", "kf", "--out", "-"},
                 "--out -: standard output is not supported here");
  ExpectBadInput({"fit-gain", "--scenario", "scalar", "--out", "-"},
                 "--out -: standard output is not supported here");
  std::vector<std::string> simulate = kLongSimulate;
  simulate.back() = "-";
  ExpectBadInput(simulate, "--out -: standard output is not supported here");
}

// --out onto a symbolic link writes through it: the link stays, its target gets the output.
TEST_F(OutputsTest, SymbolicLinksAreWrittenThrough) {
  fs::copy_file(fs::path(BB_SOURCE_DIR) / "examples" / "constant_velocity" / "model.yaml",
                dir_ / "model.yaml");
  fs::copy_file(fs::path(BB_SOURCE_DIR) / "examples" / "constant_velocity" / "data.csv",
                dir_ / "data.csv");
  fs::create_directories(dir_ / "kept");
  WriteFile(dir_ / "kept" / "est.csv", "old\n");
  fs::create_symlink("kept/est.csv", dir_ / "est-link.csv");
  const Result r = Run({"estimate", "--model", "model.yaml", "--data", "data.csv", "--estimator",
                        "kf", "--out", "est-link.csv"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(fs::is_symlink(dir_ / "est-link.csv"));
  EXPECT_EQ(Slurp(dir_ / "kept" / "est.csv").rfind("t,status,", 0), 0u);

  WriteFile(dir_ / "kept" / "traj.csv", "old\n");
  fs::create_symlink("kept/traj.csv", dir_ / "traj-link.csv");
  const Result sim =
      Run({"simulate", "--task", "mountain-hike", "--task-param", "horizon=3", "--estimator", "kf",
           "--policy", "greedy", "--episodes", "1", "--seed", "1", "--out", "traj-link.csv"});
  ASSERT_EQ(sim.status, 0) << sim.err;
  EXPECT_TRUE(fs::is_symlink(dir_ / "traj-link.csv"));
  EXPECT_EQ(Lines(Slurp(dir_ / "kept" / "traj.csv")).size(), 4u);

  fs::create_directories(dir_ / "real-res");
  fs::create_directory_symlink("real-res", dir_ / "res-link");
  ASSERT_EQ(Run({"run", "small3.yaml", "--out", "res-link", "--quiet"}).status, 0);
  EXPECT_TRUE(fs::is_symlink(dir_ / "res-link"));
  EXPECT_EQ(CheckOneRun(dir_ / "real-res"), 3);
  EXPECT_EQ(Leftovers(), std::vector<std::string>{});
}

// A run that cannot fit in memory is refused up front with what it needs and what there is.
TEST_F(OutputsTest, ARunThatCannotFitIsRefusedUpFront) {
  WriteFile(dir_ / "huge.yaml", R"(name: huge
seed: 1
trials: 10000000
steps: 10000000
scenarios:
  - type: constant-velocity
    noise: uniform
estimators:
  - type: sm-ellipsoid
  - type: kf
)");
  ExpectBadInput({"run", "huge.yaml", "--threads", "1024"}, "run: needs about ");
  const Result r = Run({"run", "huge.yaml", "--threads", "1024"});
  EXPECT_NE(r.err.find(" is available; use fewer --threads"), std::string::npos) << r.err;
}

// A failed cell prints its first miss and a replay command; the command, run as printed, replays
// the trial the run wrote into the folder, and the miss is there at the step it names.
TEST_F(OutputsTest, AFailedCellPrintsAReplayThatReproducesTheMiss) {
  const Result r = Run({"run", "small3.yaml", "--out", "my res", "--quiet"});
  ASSERT_EQ(r.status, 0) << r.err;
  std::string line;
  for (const std::string& l : Lines(r.out)) {
    if (l.rfind("scalar / boundary / kf: first miss: trial ", 0) == 0) line = l;
  }
  ASSERT_FALSE(line.empty()) << r.out;
  EXPECT_EQ(r.out.find("sm-ellipsoid: first miss"), std::string::npos) << r.out;
  int trial = -1;
  int t = -1;
  double distance = 0;
  ASSERT_EQ(std::sscanf(line.c_str(),
                        "scalar / boundary / kf: first miss: trial %d, t = %d, distance %lf",
                        &trial, &t, &distance),
            3)
      << line;
  const std::string replay = line.substr(line.find("; replay: ") + 10);
  const std::string data = "'my res/replays/cell-1-trial-" + std::to_string(trial) + ".csv'";
  EXPECT_NE(replay.find("--data " + data), std::string::npos) << replay;
  ASSERT_EQ(Shell(replay), 0) << replay;
  const auto rows = Lines(Slurp(dir_ / "out.csv"));
  ASSERT_GT(rows.size(), static_cast<std::size_t>(t) + 1);
  const auto header = CsvFields(rows[0]);
  const auto contained = std::find(header.begin(), header.end(), "contained") - header.begin();
  const auto dist = std::find(header.begin(), header.end(), "distance") - header.begin();
  for (int k = 0; k <= t; ++k) {
    const auto fields = CsvFields(rows[static_cast<std::size_t>(k) + 1]);
    EXPECT_EQ(fields.at(static_cast<std::size_t>(contained)), k < t ? "true" : "false") << k;
  }
  const double replayed = std::stod(
      CsvFields(rows[static_cast<std::size_t>(t) + 1]).at(static_cast<std::size_t>(dist)));
  EXPECT_NEAR(replayed, distance, 1e-5 * distance);  // printed with 6 significant digits
}

// falsify's replay command is quoted: a data path with a space and a gain matrix with ';' run as
// printed (before, the shell split the path and ran the rest of the matrix as a command).
TEST_F(OutputsTest, FalsifyReplayCommandIsShellSafe) {
  const Result r = Run({"falsify", "--scenario", "constant-velocity", "--estimator", "sbm",
                        "--param", "gain=fixed", "--param", "gain_matrix=0.5,0;0,0.5;0.1,0;0,0.1",
                        "--horizon", "5", "--budget", "50", "--out", "my ce.csv", "--quiet"});
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string marker = "; replay: ";
  const std::size_t at = r.out.find(marker);
  ASSERT_NE(at, std::string::npos) << r.out;
  const std::string replay =
      r.out.substr(at + marker.size(), r.out.find('\n', at) - at - marker.size());
  EXPECT_NE(replay.find("--data 'my ce.csv'"), std::string::npos) << replay;
  EXPECT_NE(replay.find("'gain_matrix=0.5,0;0,0.5;0.1,0;0,0.1'"), std::string::npos) << replay;
  ASSERT_EQ(Shell(replay), 0) << replay;
  EXPECT_EQ(Lines(Slurp(dir_ / "out.csv")).size(), 6u);  // header + 5 steps
}

// SIGINT during a long search prints the best point so far and writes it to --out.
TEST_F(OutputsTest, InterruptedFalsifyWritesItsBestPointSoFar) {
  const pid_t pid = Start({"falsify", "--scenario", "constant-velocity", "--estimator", "kf",
                           "--budget", "10000000", "--out", "ce.csv"},
                          "falsify");
  const KillOnExit guard{pid};
  std::this_thread::sleep_for(std::chrono::milliseconds(700));
  ::kill(pid, SIGINT);
  const Result r = Wait(pid, "falsify");
  EXPECT_EQ(r.status, 130) << r.err;
  EXPECT_NE(r.err.find("beliefbench: interrupted by SIGINT after "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("largest normalised distance so far "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("wrote it to ce.csv"), std::string::npos) << r.err;
  EXPECT_EQ(Lines(Slurp(dir_ / "ce.csv")).size(), 21u);  // header + the default 20 steps
  EXPECT_EQ(Leftovers(), std::vector<std::string>{});
}

TEST_F(OutputsTest, QuietAndShortCommandsKeepStderrEmpty) {
  const Result r = Run({"run", "small3.yaml", "--out", "res", "--quiet"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.err, "");
  const Result plain = Run({"run", "small3.yaml", "--out", "res2"});
  EXPECT_EQ(plain.err, "");  // not a terminal, and done before the first line is due
  ExpectBadInput({"run", "small3.yaml", "--quiet=yes"}, "--quiet: takes no value");
}

}  // namespace
