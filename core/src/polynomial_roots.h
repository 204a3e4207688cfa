// Last sign changes of convex polynomials on t > 0, for the strip intersector's closed-form
// optimum (intersection.h). Internal to bb_core.
#pragma once

namespace bb::intersection_internal {

// Positive t where a cubic c3 t^3 + c2 t^2 + c1 t + c0 with c3, c2 >= 0 (convex on t >= 0) turns
// from negative to positive: the last stationary point of a function whose derivative has this
// sign, i.e. its local minimum in t > 0. Returns 0 when the cubic is >= 0 on t > 0 (no minimum in
// t > 0) and +infinity when it stays negative (the function decreases to its limit).
// With `shifted_depressed` the caller promises c2 = 3 c3 (up to rounding), as for the strip's
// trace cubic: then u = 1 + t solves a depressed cubic, and once a root is known to exist Newton
// starts at DepressedCubicLargestRoot's estimate of it, usually one step away. Any start gives
// the same root to the stopping tolerance.
double LastSignChange(double c3, double c2, double c1, double c0, bool shifted_depressed = false);

// An estimate, to ~1.4e-7 relative, of the largest real root of u^3 + p u + q when it has three
// real roots (4 p^3 + 27 q^2 <= 0, so p <= 0); 0 when it has one (the caller then has no guess).
double DepressedCubicLargestRoot(double p, double q);

// As LastSignChange for a convex quadratic a2 t^2 + a1 t + a0 (a2 >= 0).
double LastSignChangeQuadratic(double a2, double a1, double a0);

}  // namespace bb::intersection_internal
