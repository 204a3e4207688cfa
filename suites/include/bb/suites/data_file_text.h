// Writing a Trajectory in the data-file format that envs' ReadDataFile reads
// (docs/file-formats.md), e.g. a falsification counterexample that `beliefbench estimate` replays.
#pragma once

#include <string>

#include "bb/core/trajectory.h"

namespace bb {

// The CSV text: header t,u0..u{m-1},y0..y{p-1}[,x0..x{n-1}] (the x columns when the trajectory has
// the truth), one row per step, the y cells empty where !observed[t]. Numbers in the shortest form
// that reads back as the same double (FormatNumber), so ReadDataFile returns exactly this
// trajectory and a replay gives exactly the same beliefs. Throws std::invalid_argument for
// inconsistent sizes or a non-finite value (the format has none).
std::string DataFileText(const Trajectory& trajectory);

}  // namespace bb
