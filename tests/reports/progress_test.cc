// The progress line: its format, the rate limit, terminal (in place) and plain (lines) modes.
#include "bb/reports/progress.h"

#include <gtest/gtest.h>

#include <sstream>

namespace bb {
namespace {

TEST(ProgressReporter, LineFormat) {
  EXPECT_EQ(ProgressReporter::FormatLine("run", "trials", 120, 500, 4.0),
            "run: 120 / 500 trials (24 %), 30 trials/s, ETA 13 s");
  EXPECT_EQ(ProgressReporter::FormatLine("run", "trials", 0, 500, 4.0),
            "run: 0 / 500 trials (0 %), ETA ?");
  EXPECT_EQ(ProgressReporter::FormatLine("estimate", "rows", 999, 1000, 0.5),
            "estimate: 999 / 1000 rows (99 %), 1998 rows/s, ETA 0.0 s");
  EXPECT_EQ(ProgressReporter::FormatLine("falsify", "evaluations", 5, 0, 1.0),
            "falsify: 5 / 0 evaluations (100 %), 5 evaluations/s, ETA ?");
}

TEST(ProgressReporter, Durations) {
  EXPECT_EQ(ProgressReporter::FormatDuration(0.42), "0.4 s");
  EXPECT_EQ(ProgressReporter::FormatDuration(42), "42 s");
  EXPECT_EQ(ProgressReporter::FormatDuration(185), "3 min 05 s");
  EXPECT_EQ(ProgressReporter::FormatDuration(7620), "2 h 07 min");
  EXPECT_EQ(ProgressReporter::FormatDuration(-1), "?");
}

// A clock the test moves by hand.
struct FakeClock {
  double now = 100;
  std::function<double()> Function() {
    return [this] { return now; };
  }
};

TEST(ProgressReporter, PlainLinesAtMostOncePerInterval) {
  FakeClock clock;
  std::ostringstream out;
  {
    ProgressReporter progress("run", "trials", 100, out,
                              {.terminal = false, .plain_interval = 10, .clock = clock.Function()});
    clock.now += 5;
    progress.Update(10);  // before the first interval: silent
    EXPECT_EQ(out.str(), "");
    clock.now += 5;
    progress.Update(20);  // 10 s in: a line
    clock.now += 3;
    progress.Update(30);  // 3 s after it: silent
    EXPECT_EQ(out.str(), "run: 20 / 100 trials (20 %), 2 trials/s, ETA 40 s\n");
    clock.now += 7;
    progress.Update(40);
    clock.now += 1;
    progress.Update(45);
  }  // the destructor finishes: a last line, as the count moved since the last one
  EXPECT_EQ(out.str(),
            "run: 20 / 100 trials (20 %), 2 trials/s, ETA 40 s\n"
            "run: 40 / 100 trials (40 %), 2 trials/s, ETA 30 s\n"
            "run: 45 / 100 trials (45 %), 2.14 trials/s, ETA 26 s\n");
}

// A resumed run: the work done before counts from the start, but not in the rate, so the ETA is
// that of what is left at this process's pace.
TEST(ProgressReporter, AlreadyDoneWorkIsLeftOutOfTheRate) {
  EXPECT_EQ(ProgressReporter::FormatLine("run", "trials", 70, 100, 10.0, "", 60),
            "run: 70 / 100 trials (70 %), 1 trials/s, ETA 30 s");
  EXPECT_EQ(ProgressReporter::FormatLine("run", "trials", 60, 100, 10.0, "", 60),
            "run: 60 / 100 trials (60 %), ETA ?");
  FakeClock clock;
  std::ostringstream out;
  {
    ProgressOptions options{.terminal = false, .plain_interval = 10, .clock = clock.Function()};
    options.already_done = 60;
    ProgressReporter progress("run", "trials", 100, out, options);
    clock.now += 10;
    progress.Update(80);
  }
  EXPECT_EQ(out.str(), "run: 80 / 100 trials (80 %), 2 trials/s, ETA 10 s\n");
}

TEST(ProgressReporter, ShortCommandsStaySilentInPlainMode) {
  FakeClock clock;
  std::ostringstream out;
  ProgressReporter progress("run", "trials", 3, out, {.clock = clock.Function()});
  for (int i = 1; i <= 3; ++i) {
    clock.now += 1;
    progress.Update(i);
  }
  progress.Finish();
  EXPECT_EQ(out.str(), "");
}

TEST(ProgressReporter, TerminalRewritesOneLineAndErasesItAtTheEnd) {
  FakeClock clock;
  std::ostringstream out;
  // Binary fractions, so that the clock's sums are exact.
  ProgressReporter progress(
      "estimate", "rows", 10, out,
      {.terminal = true, .terminal_interval = 0.25, .clock = clock.Function()});
  clock.now += 0.125;
  progress.Update(1);  // too soon
  clock.now += 0.125;
  progress.Update(2);
  clock.now += 0.25;
  progress.Update(5);
  progress.Finish();
  progress.Update(6);  // after Finish: nothing
  EXPECT_EQ(out.str(),
            "\restimate: 2 / 10 rows (20 %), 8 rows/s, ETA 1.0 s\x1b[K"
            "\restimate: 5 / 10 rows (50 %), 10 rows/s, ETA 0.5 s\x1b[K"
            "\r\x1b[K");
}

TEST(ProgressReporter, QuietPrintsNothing) {
  FakeClock clock;
  std::ostringstream out;
  ProgressReporter progress("run", "trials", 10, out,
                            {.enabled = false, .terminal = true, .clock = clock.Function()});
  clock.now += 100;
  progress.Update(5);
  progress.Finish();
  EXPECT_EQ(out.str(), "");
}

}  // namespace
}  // namespace bb
