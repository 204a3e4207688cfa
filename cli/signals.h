// SIGINT and SIGTERM as a request to stop: the handler only records the signal, and the commands
// poll StopRequested() between units of work, so they unwind normally (staged files removed, the
// lock released) and exit with 128 + the signal number (130 for SIGINT, 143 for SIGTERM).
#pragma once

namespace bb::cli {

// Installs the handlers (once, at start-up, before any thread is created).
void InstallStopHandlers();

// Whether SIGINT or SIGTERM has arrived, and which (0: none). Async-signal-safe reads.
bool StopRequested();
int StopSignal();

// 128 + the signal, the shell's convention for a process ended by a signal.
int ExitStatusForSignal(int signal);
// "SIGINT", "SIGTERM".
const char* SignalName(int signal);

// While one exists, a stop signal ends the process at once (_exit with the signal's status, after
// a one-line message), for work that cannot poll and has nothing to clean up (nothing staged, no
// temporary file): fit-gain's NLopt search. Not nestable.
class ExitAtOnceOnStop {
 public:
  ExitAtOnceOnStop();
  ~ExitAtOnceOnStop();
  ExitAtOnceOnStop(const ExitAtOnceOnStop&) = delete;
  ExitAtOnceOnStop& operator=(const ExitAtOnceOnStop&) = delete;
};

}  // namespace bb::cli
