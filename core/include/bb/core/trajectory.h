// One trial's data: what an estimator sees (inputs, observations) and, when known, the truth.
//
// Indexing follows the data-file format: column t holds the observation y_t of x_t (if present)
// and the input u_t applied after it, x_{t+1} = A x_t + B u_t + w_t.
#pragma once

#include <cstdint>
#include <vector>

#include "bb/core/linalg.h"

namespace bb {

struct Trajectory {
  Mat inputs;                          // m x T
  Mat observations;                    // p x T; column t is meaningless where !observed[t]
  std::vector<std::uint8_t> observed;  // T entries, 1 where y_t is present
  Mat states;                          // n x T ground truth, or 0 x 0 when unknown
  std::vector<double> times;           // T entries: the `t` column (0, 1, ... when simulated)

  int steps() const { return static_cast<int>(observed.size()); }
  bool has_truth() const { return states.cols() > 0; }
};

}  // namespace bb
