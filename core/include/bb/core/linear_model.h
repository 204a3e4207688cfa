// The linear UBB system model x+ = A x + B u + w, y = C x + v, w in W, v in V, x_0 in X_0.
#pragma once

#include <string>

#include "bb/core/ellipsoid.h"
#include "bb/core/linalg.h"
#include "bb/core/noise_bound.h"

namespace bb {

struct LinearModel {
  Mat A;                         // n x n
  Mat B;                         // n x m (m may be 0)
  Mat C;                         // p x n
  NoiseBound process_noise;      // bound on w, dimension n
  NoiseBound observation_noise;  // bound on v, dimension p
  Ellipsoid initial_set;         // contains x_0, dimension n

  int state_dim() const { return static_cast<int>(A.rows()); }
  int input_dim() const { return static_cast<int>(B.cols()); }
  int obs_dim() const { return static_cast<int>(C.rows()); }

  // Throws InputError(where + ": <field>", ...) on a dimension mismatch or a non-finite entry.
  void Validate(const std::string& where = "model") const;
};

}  // namespace bb
