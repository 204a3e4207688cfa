// Checks logged data with ground truth against the bounds a model declares: the initial state
// against the initial set, each process noise w_t = x_{t+1} - f(x_t, u_t) against the process
// bound and each observation noise v_t = y_t - h(x_t) against the observation bound. A guaranteed
// estimator is only promised to contain a truth that respects them, so `estimate` reports the rows
// that do not (docs/file-formats.md).
#pragma once

#include <string_view>
#include <vector>

#include "bb/core/system_model.h"
#include "bb/core/trajectory.h"

namespace bb {

enum class NoiseTerm { kInitialState, kProcess, kObservation };
std::string_view ToString(NoiseTerm term);

struct NoiseViolation {
  NoiseTerm term;
  int t;         // step: x_0 (t = 0), w_t (between rows t and t + 1) or v_t
  double gauge;  // of the residual in its bound (1 on the boundary; NoiseBound::Gauge)
};

// Relative round-off allowance of the residuals: each component of w_t (v_t, x_0 - c_0) may differ
// from the exact residual by kNoiseCheckRelTol times the magnitudes it was computed from
// (|x_{t+1,i}| + |f_i(x_t, u_t)|, |y_i| + |h_i(x_t)|, |x_0i| + |c_0i|). Evaluating f or h and the
// subtraction in double precision errs by a few eps of those magnitudes, and a file written with
// full precision (beliefbench writes 17 significant digits) rounds each value by half an eps:
// 1e-9 leaves a margin of ~10^6 over that, and still passes values written with 10 significant
// digits. A residual is a violation when it is outside the bound by more than that allowance plus
// kContainmentTol of the bound, in the bound's gauge. (Data with fewer digits, with noise on its
// bound, can show violations of the size of their last digit: the gauge says how large.)
inline constexpr double kNoiseCheckRelTol = 1e-9;

// Every violation, in the order x_0, then per step t: w_t, v_t (t = 0..T-1; w_t for t < T - 1,
// v_t where y_t is observed). Throws std::invalid_argument when the trajectory has no truth or its
// sizes do not fit the model. Non-finite residuals are violations (gauge +infinity).
std::vector<NoiseViolation> CheckNoiseAgainstBounds(const SystemModel& model,
                                                    const Trajectory& data);

}  // namespace bb
