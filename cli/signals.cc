#include "signals.h"

#include <unistd.h>

#include <atomic>
#include <csignal>

namespace bb::cli {
namespace {

// Lock-free atomics are async-signal-safe (std::atomic<int> is on every supported platform).
std::atomic<int> g_signal{0};
std::atomic<bool> g_exit_at_once{false};
static_assert(std::atomic<int>::is_always_lock_free && std::atomic<bool>::is_always_lock_free);

void OnStopSignal(int signal) {
  g_signal.store(signal);
  if (g_exit_at_once.load()) {
    // Only async-signal-safe calls here: write(2) and _exit(2).
    constexpr char kMessage[] = "beliefbench: interrupted; nothing written\n";
    [[maybe_unused]] const ssize_t ignored = ::write(STDERR_FILENO, kMessage, sizeof kMessage - 1);
    ::_exit(ExitStatusForSignal(signal));
  }
}

}  // namespace

void InstallStopHandlers() {
  struct sigaction action {};
  action.sa_handler = OnStopSignal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESTART;  // a blocking read or write resumes; the work loop polls the flag
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

bool StopRequested() { return g_signal.load() != 0; }
int StopSignal() { return g_signal.load(); }

int ExitStatusForSignal(int signal) { return 128 + signal; }

const char* SignalName(int signal) {
  switch (signal) {
    case SIGINT:
      return "SIGINT";
    case SIGTERM:
      return "SIGTERM";
    default:
      return "a signal";
  }
}

ExitAtOnceOnStop::ExitAtOnceOnStop() {
  g_exit_at_once.store(true);
  // A signal that came just before still ends the process now.
  if (StopRequested()) OnStopSignal(StopSignal());
}

ExitAtOnceOnStop::~ExitAtOnceOnStop() { g_exit_at_once.store(false); }

}  // namespace bb::cli
