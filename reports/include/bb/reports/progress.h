// Progress of a long command on stderr: "run: 120 / 500 trials (24 %), 35.2 trials/s, ETA 11 s".
// On a terminal the line is rewritten in place a few times a second; elsewhere (a log, a pipe)
// plain lines appear at a modest rate, and none at all for a command that ends before the first
// one is due, so short runs stay silent in scripts.
#pragma once

#include <cstdint>
#include <functional>
#include <mutex>
#include <ostream>
#include <string>

namespace bb {

struct ProgressOptions {
  bool enabled = true;    // false (--quiet): Update and Finish print nothing
  bool terminal = false;  // rewrite one line in place ("\r" ... erase to the end of the line)
  // Least time between two prints, and before the first one, in seconds. A terminal is cheap to
  // redraw and a person is watching it; a log file gets one line per interval.
  double terminal_interval = 0.2;
  double plain_interval = 10.0;
  // Seconds since an arbitrary fixed origin; steady_clock when empty (tests pass their own).
  std::function<double()> clock = nullptr;
  // Work finished before this process started (a resumed run): part of `done` from the start, but
  // left out of the rate, so the ETA covers only what this process does.
  std::int64_t already_done = 0;
};

// Thread-safe: workers may call Update concurrently.
class ProgressReporter {
 public:
  // `label` starts the line ("run"), `unit` names what is counted ("trials"); total >= 0.
  ProgressReporter(std::string label, std::string unit, std::int64_t total, std::ostream& out,
                   ProgressOptions options);
  ProgressReporter(const ProgressReporter&) = delete;
  ProgressReporter& operator=(const ProgressReporter&) = delete;
  ~ProgressReporter();  // Finish()

  // `done` of the total are complete; prints when the interval since the last print has passed.
  void Update(std::int64_t done);
  // The same, with `detail` appended to the line (", mean return -3.2"); it stays until replaced.
  void Update(std::int64_t done, const std::string& detail);
  // Terminal: erases the line, so the command's own output starts on a clean line. Plain: one last
  // line with the latest count, if an earlier line was printed and the count has moved since.
  // Idempotent; Update does nothing afterwards.
  void Finish();

  // The text of one line (no "\r", no newline). rate and ETA need elapsed_seconds > 0 and
  // done > already_done; the rate counts only what was done since the start (done - already_done).
  static std::string FormatLine(const std::string& label, const std::string& unit,
                                std::int64_t done, std::int64_t total, double elapsed_seconds,
                                const std::string& detail = "", std::int64_t already_done = 0);
  // "0.4 s", "42 s", "3 min 05 s", "2 h 07 min".
  static std::string FormatDuration(double seconds);

 private:
  double Now() const;
  void PrintLocked(std::int64_t done, double now);

  std::string label_;
  std::string unit_;
  std::int64_t total_;
  std::ostream& out_;
  ProgressOptions options_;
  std::mutex mutex_;
  std::string detail_;
  double start_ = 0;
  double last_print_ = 0;
  std::int64_t last_done_ = 0;    // the count on the last line printed
  std::int64_t latest_done_ = 0;  // the count of the last Update
  bool printed_ = false;
  bool finished_ = false;
};

}  // namespace bb
