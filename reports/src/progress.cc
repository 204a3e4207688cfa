#include "bb/reports/progress.h"

#include <fmt/format.h>

#include <chrono>
#include <cmath>

namespace bb {
namespace {

double SteadySeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// Three significant digits below 100 ("35.2", "0.0985"), whole numbers above ("2117"): what a
// reader takes in at a glance, never in exponent notation.
std::string Rate(double per_second) {
  return per_second >= 100 ? fmt::format("{:.0f}", per_second) : fmt::format("{:.3g}", per_second);
}

}  // namespace

ProgressReporter::ProgressReporter(std::string label, std::string unit, std::int64_t total,
                                   std::ostream& out, ProgressOptions options)
    : label_(std::move(label)),
      unit_(std::move(unit)),
      total_(total),
      out_(out),
      options_(std::move(options)) {
  start_ = Now();
  last_print_ = start_;
  last_done_ = latest_done_ = options_.already_done;
}

ProgressReporter::~ProgressReporter() { Finish(); }

double ProgressReporter::Now() const { return options_.clock ? options_.clock() : SteadySeconds(); }

std::string ProgressReporter::FormatDuration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "?";
  if (seconds < 10) return fmt::format("{:.1f} s", seconds);
  const auto whole = static_cast<std::int64_t>(std::llround(seconds));
  if (whole < 60) return fmt::format("{} s", whole);
  if (whole < 3600) return fmt::format("{} min {:02} s", whole / 60, whole % 60);
  return fmt::format("{} h {:02} min", whole / 3600, (whole % 3600) / 60);
}

std::string ProgressReporter::FormatLine(const std::string& label, const std::string& unit,
                                         std::int64_t done, std::int64_t total,
                                         double elapsed_seconds, const std::string& detail,
                                         std::int64_t already_done) {
  // Whole percent, rounded down, so 100 % means finished.
  const std::int64_t percent = total > 0 ? done * 100 / total : 100;
  std::string line = fmt::format("{}: {} / {} {} ({} %)", label, done, total, unit, percent);
  if (elapsed_seconds > 0 && done > already_done) {
    const double rate = static_cast<double>(done - already_done) / elapsed_seconds;
    line += fmt::format(", {} {}/s, ETA {}", Rate(rate), unit,
                        FormatDuration(static_cast<double>(total - done) / rate));
  } else {
    line += ", ETA ?";
  }
  if (!detail.empty()) line += ", " + detail;
  return line;
}

void ProgressReporter::Update(std::int64_t done) {
  if (!options_.enabled) return;
  const std::lock_guard<std::mutex> lock(mutex_);
  if (finished_) return;
  latest_done_ = done;
  const double now = Now();
  const double interval = options_.terminal ? options_.terminal_interval : options_.plain_interval;
  if (now - last_print_ < interval) return;
  PrintLocked(done, now);
}

void ProgressReporter::Update(std::int64_t done, const std::string& detail) {
  if (!options_.enabled) return;
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    detail_ = detail;
  }
  Update(done);
}

void ProgressReporter::PrintLocked(std::int64_t done, double now) {
  const std::string line =
      FormatLine(label_, unit_, done, total_, now - start_, detail_, options_.already_done);
  if (options_.terminal) {
    out_ << '\r' << line << "\x1b[K" << std::flush;  // ESC [ K: erase the rest of the line
  } else {
    out_ << line << '\n' << std::flush;
  }
  last_print_ = now;
  last_done_ = done;
  printed_ = true;
}

void ProgressReporter::Finish() {
  if (!options_.enabled) return;
  const std::lock_guard<std::mutex> lock(mutex_);
  if (finished_) return;
  finished_ = true;
  if (!printed_) return;
  if (options_.terminal) {
    out_ << "\r\x1b[K" << std::flush;
  } else if (last_done_ != latest_done_) {
    PrintLocked(latest_done_, Now());
  }
}

}  // namespace bb
