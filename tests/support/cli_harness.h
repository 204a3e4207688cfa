// Running the built beliefbench executable from a test: a working folder, stdout and stderr
// captured outside it, and the bad-input contract (exit status 2, one "beliefbench: error: ..."
// line naming the culprit, nothing written). For the CLI test targets, which define BB_CLI_PATH
// and BB_SOURCE_DIR.
#pragma once

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "support/temp_dir.h"

namespace bb::testing {

struct CliResult {
  int status = -1;  // exit status; -1 when the process did not exit normally (a signal)
  std::string out;
  std::string err;
};

// `arg` in single quotes for /bin/sh.
inline std::string ShellQuote(const std::string& arg) {
  std::string out = "'";
  for (char c : arg) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

// A file of the README's worked example (examples/constant_velocity/).
inline std::filesystem::path ExampleFile(const std::string& name) {
  return std::filesystem::path(BB_SOURCE_DIR) / "examples" / "constant_velocity" / name;
}

// A working folder for the executable and a second one for its captured output, so that the
// captures never count as something the command wrote.
class CliFolders {
 public:
  explicit CliFolders(const std::string& prefix) : work_(prefix), io_(prefix + "-io") {}

  const std::filesystem::path& dir() const { return work_.path(); }
  const std::filesystem::path& io() const { return io_.path(); }

  // Runs beliefbench with `args` in dir().
  CliResult Run(const std::vector<std::string>& args) const { return RunUnder({}, args); }

  // Runs `launcher... beliefbench args...` in dir(): beliefbench started by another program
  // (mpiexec).
  CliResult RunUnder(const std::vector<std::string>& launcher,
                     const std::vector<std::string>& args) const {
    std::string command = "cd " + ShellQuote(dir().string()) + " &&";
    for (const auto& word : launcher) command += " " + ShellQuote(word);
    command += " " + ShellQuote(BB_CLI_PATH);
    for (const auto& a : args) command += " " + ShellQuote(a);
    command +=
        " >" + ShellQuote((io() / "out").string()) + " 2>" + ShellQuote((io() / "err").string());
    const int raw = std::system(command.c_str());
    CliResult r;
    r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
    r.out = Slurp(io() / "out");
    r.err = Slurp(io() / "err");
    return r;
  }

  // Runs the shell command line `line` in dir() (a replay command a run printed), with
  // `beliefbench` a shell function for the built executable; output discarded. The exit status,
  // -1 when the shell did not exit normally.
  int Shell(const std::string& line) const {
    const std::string command = "cd " + ShellQuote(dir().string()) + " && beliefbench() { " +
                                ShellQuote(BB_CLI_PATH) + " \"$@\"; } && " + line +
                                " >/dev/null 2>&1";
    const int raw = std::system(command.c_str());
    return WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  }

  // Everything below dir(), relative, sorted.
  std::vector<std::string> Entries() const { return work_.EntriesBelow(); }

  // Bad input: exit status 2, exactly one stderr line "beliefbench: error: ..." containing
  // `names`, and dir() exactly as before (no output, no temporary file).
  void ExpectBadInput(const std::vector<std::string>& args, const std::string& names) const {
    const std::vector<std::string> before = Entries();
    const CliResult r = Run(args);
    std::string joined;
    for (const auto& a : args) joined += a + " ";
    EXPECT_EQ(r.status, 2) << joined << "\nstderr: " << r.err;
    const auto lines = Lines(r.err);
    ASSERT_EQ(lines.size(), 1u) << joined << "\nstderr: " << r.err;
    EXPECT_EQ(lines[0].rfind("beliefbench: error: ", 0), 0u) << lines[0];
    EXPECT_NE(lines[0].find(names), std::string::npos)
        << "expected '" << names << "' in: " << lines[0];
    EXPECT_EQ(Entries(), before) << joined;
  }

 private:
  TempDir work_;
  TempDir io_;
};

// A test fixture over CliFolders: Run, Entries and ExpectBadInput in dir_.
// How a process started in the background ended.
struct BackgroundResult {
  int status = -1;  // exit status; -1 when ended by a signal
  int signal = 0;   // the signal that ended it, if one did
  std::string out;
  std::string err;
};

// Starts beliefbench with `args` in `dir`, stdout and stderr to `io`/<tag>.out and .err, without
// waiting for it (so a test can signal or kill it); WaitBackground collects it.
inline pid_t StartBackground(const std::filesystem::path& dir, const std::filesystem::path& io,
                             const std::vector<std::string>& args, const std::string& tag) {
  const std::string out = (io / (tag + ".out")).string();
  const std::string err = (io / (tag + ".err")).string();
  std::vector<std::string> argv_storage = {BB_CLI_PATH};
  argv_storage.insert(argv_storage.end(), args.begin(), args.end());
  const pid_t pid = ::fork();
  if (pid == 0) {
    if (::chdir(dir.c_str()) != 0) ::_exit(120);
    const int o = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int e = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (o < 0 || e < 0) ::_exit(121);
    ::dup2(o, STDOUT_FILENO);
    ::dup2(e, STDERR_FILENO);
    std::vector<char*> argv;
    argv.reserve(argv_storage.size() + 1);
    for (std::string& a : argv_storage) argv.push_back(a.data());
    argv.push_back(nullptr);
    ::execv(argv[0], argv.data());
    ::_exit(122);
  }
  return pid;
}

inline BackgroundResult WaitBackground(pid_t pid, const std::filesystem::path& io,
                                       const std::string& tag) {
  int raw = 0;
  ::waitpid(pid, &raw, 0);
  BackgroundResult r;
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  r.signal = WIFSIGNALED(raw) ? WTERMSIG(raw) : 0;
  r.out = Slurp(io / (tag + ".out"));
  r.err = Slurp(io / (tag + ".err"));
  return r;
}

class CliFixture : public ::testing::Test {
 protected:
  explicit CliFixture(const std::string& prefix) : folders_(prefix) {}

  CliResult Run(const std::vector<std::string>& args) const { return folders_.Run(args); }
  CliResult RunUnder(const std::vector<std::string>& launcher,
                     const std::vector<std::string>& args) const {
    return folders_.RunUnder(launcher, args);
  }
  int Shell(const std::string& line) const { return folders_.Shell(line); }
  std::vector<std::string> Entries() const { return folders_.Entries(); }
  void ExpectBadInput(const std::vector<std::string>& args, const std::string& names) const {
    folders_.ExpectBadInput(args, names);
  }
  // Copies the worked example's file `name` into dir_.
  void CopyExample(const std::string& name) const {
    std::filesystem::copy_file(ExampleFile(name), dir_ / name);
  }
  // Starts beliefbench in dir_ in the background, its output to io_/<tag>.out and .err.
  pid_t Start(const std::vector<std::string>& args, const std::string& tag) const {
    return StartBackground(dir_, io_, args, tag);
  }
  BackgroundResult Wait(pid_t pid, const std::string& tag) const {
    return WaitBackground(pid, io_, tag);
  }

  CliFolders folders_;
  const std::filesystem::path& dir_ = folders_.dir();
  const std::filesystem::path& io_ = folders_.io();
};

}  // namespace bb::testing
