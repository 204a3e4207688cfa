// Generalised advantage estimation (Schulman et al. 2016) over a rollout of T steps of E
// environments stored step-major (entry t E + e is environment e at step t).
//
//   delta_t = r_t + gamma V(s_{t+1}) (1 - end_t) - V(s_t)
//   A_t     = delta_t + gamma lambda (1 - end_t) A_{t+1},   returns R_t = A_t + V(s_t)
//
// end_t marks a transition that ended its episode (the next entry starts a new one); a truncated
// episode's bootstrap value gamma V(s_T) is already folded into its last reward by the caller.
// `next_values` (E entries) are V of the states after the rollout.
#pragma once

#include "bb/core/linalg.h"

namespace bb {

// rewards, values, ends: T E entries each (ends 0 or 1); advantages and returns are written
// (T E entries). Allocation-free.
void ComputeGae(const VecRef& rewards, const VecRef& values, const VecRef& ends,
                const VecRef& next_values, int envs, double gamma, double lambda,
                Eigen::Ref<Vec> advantages, Eigen::Ref<Vec> returns);

}  // namespace bb
