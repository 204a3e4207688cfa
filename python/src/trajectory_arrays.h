// A trajectory from numpy arrays, checked as the data-file reader checks a file: the dict
// {"y": T x p, "u": T x m (optional when m = 0), "x": T x n (optional truth), "t": T (optional,
// strictly increasing)}; a row of y that is all NaN is a missing observation. Every failure is a
// ValueError naming the key and row ("data: y[3]: ...").
#pragma once

#include <pybind11/pybind11.h>

#include "bb/core/system_model.h"
#include "bb/core/trajectory.h"

namespace bb::python {

Trajectory TrajectoryFromArrays(const pybind11::dict& data, const SystemModel& model);

// The inverse, for results: {"t", "u", "y" (NaN rows where missing), "x" (with truth)}.
pybind11::dict TrajectoryToArrays(const Trajectory& trajectory);

}  // namespace bb::python
