// Factors of a symmetric positive semidefinite matrix: the principal semi-axes of E(0, P) (for
// sampling it and for mapping a whitened point onto it) and a covering factor G G^T >= P that is
// exact in floating point (for the solvers whose soundness depends on it).
#pragma once

#include "bb/core/linalg.h"

namespace bb {

// The principal semi-axes of E(0, P): an n x r matrix L whose columns are sqrt(l_i) v_i for the r
// eigenvalues l_i > kRankTol * l_max of P (ellipsoid.h's rank rule), largest first, so that
// L L^T = P on its range up to round-off and E(0, P) = {L z : |z| <= 1}, z in R^r. r = 0 when P is
// zero or has no positive eigenvalue; a NaN entry gives NaN axes. Only the symmetric part
// (P + P^T) / 2 is read, halved before it is summed so that entries near the largest double do not
// overflow. Allocates; meant for set-up, not for per-step use.
Mat PsdRangeFactor(const MatRef& shape);

// A square factor G with G G^T >= P in floating point, so {G r : |r| <= 1} contains E(0, P) even
// along directions thinner than the round-off of an eigendecomposition (valid for singular P).
// With P = V L V^T + R (R the residual of the computed decomposition) and V V^T = I + F,
// |F| <= n eps, adding delta to every eigenvalue gives G G^T - P >= (delta (1 - |F|) - |R|) I,
// which is >= 0 for delta = 2 |R|; |R| is bounded by its largest absolute row sum plus the
// round-off of computing R itself (4 n eps times P's largest absolute row sum).
Mat PsdCoveringFactor(const MatRef& shape);

}  // namespace bb
