// The machine a run happened on, recorded with its results.
#pragma once

#include <string>

#include "bb/reports/report.h"

namespace bb {

// Host name, operating system (uname), hardware threads, and the compiler and instruction set of
// this build.
HostInfo CurrentHost();

// The current time in UTC as ISO 8601 with seconds ("2024-05-01T12:00:00Z").
std::string UtcTimestamp();

}  // namespace bb
